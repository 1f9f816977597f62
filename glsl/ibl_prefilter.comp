#version 460
// One mip of the prefiltered specular cube: roughness = mip / (mips - 1); each texel's
// direction r (taken as n = v = r) holds the GGX-importance-sampled, n.l-weighted mean of
// the environment. Each sample reads the environment's mip whose texels cover the sample's
// share of the lobe (filtered importance sampling, GPU Gems 3 ch. 20), so a few hundred
// samples do not alias a sharp sun. Twin: reference::pbr::prefiltered.
#include "environment.glsl"
#include "ibl.glsl"
#include "pbr.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform samplerCube environment;
layout(set = 0, binding = 1, rgba16f) uniform writeonly imageCube prefiltered;
layout(push_constant, std430) uniform Level {
    uint side;
    uint samples;
    float roughness;
} level;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= level.side || id.y >= level.side) {
        return;
    }
    vec3 r = cube_direction(id.z, (float(id.x) + 0.5) / float(level.side), (float(id.y) + 0.5) / float(level.side));
    if (level.roughness <= 0.0) {
        imageStore(prefiltered, ivec3(id), vec4(textureLod(environment, r, 0.0).rgb, 1.0));
        return;
    }
    float alpha = level.roughness * level.roughness;
    float source_side = float(textureSize(environment, 0).x);
    float texel_solid_angle = 4.0 * PI / (6.0 * source_side * source_side);
    float max_lod = float(textureQueryLevels(environment) - 1);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < level.samples; ++i) {
        vec3 h = importance_sample_ggx(hammersley(i, level.samples), r, alpha);
        vec3 l = 2.0 * dot(r, h) * h - r;
        float n_dot_l = dot(r, l);
        if (n_dot_l > 0.0) {
            // With n = v the sampling pdf of l is D(n.h) / 4.
            float pdf = distribution_ggx(clamp(dot(r, h), 0.0, 1.0), alpha) * 0.25;
            float sample_solid_angle = 1.0 / (float(level.samples) * pdf + 1e-6);
            float lod = clamp(0.5 * log2(sample_solid_angle / texel_solid_angle) + 1.0, 0.0, max_lod);
            sum += textureLod(environment, l, lod).rgb * n_dot_l;
            weight += n_dot_l;
        }
    }
    imageStore(prefiltered, ivec3(id), vec4(sum / max(weight, 1e-6), 1.0));
}
