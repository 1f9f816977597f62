#version 460
// The split sum's BRDF table: for n.v across (x) and perceptual roughness down (y), the
// scale A and bias B of f0 in the GGX specular integral, by importance sampling.
// Twin: reference::pbr::brdf_table_entry.
#include "ibl.glsl"
#include "pbr.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform writeonly image2D table;
layout(push_constant, std430) uniform Table {
    uint size;
    uint samples;
} t;

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= t.size || id.y >= t.size) {
        return;
    }
    float n_dot_v = (float(id.x) + 0.5) / float(t.size);
    float roughness = (float(id.y) + 0.5) / float(t.size);
    float alpha = roughness * roughness;
    vec3 v = vec3(sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v);
    vec3 n = vec3(0.0, 0.0, 1.0);
    float a = 0.0;
    float b = 0.0;
    for (uint i = 0u; i < t.samples; ++i) {
        vec3 h = importance_sample_ggx(hammersley(i, t.samples), n, alpha);
        vec3 l = 2.0 * dot(v, h) * h - v;
        float n_dot_l = clamp(l.z, 0.0, 1.0);
        float n_dot_h = clamp(h.z, 0.0, 1.0);
        float v_dot_h = clamp(dot(v, h), 0.0, 1.0);
        if (n_dot_l > 0.0) {
            // pdf-weighted GGX: V * 4 (v.h) (n.l) / (n.h)
            float g = visibility_smith(n_dot_l, n_dot_v, alpha) * 4.0 * v_dot_h * n_dot_l / n_dot_h;
            float fc = pow(1.0 - v_dot_h, 5.0);
            a += (1.0 - fc) * g;
            b += fc * g;
        }
    }
    imageStore(table, ivec2(id), vec4(a / float(t.samples), b / float(t.samples), 0.0, 1.0));
}
