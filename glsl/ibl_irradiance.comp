#version 460
// The irradiance cube: each texel's direction n holds (1/pi) times the integral of the
// environment's radiance times max(n.l, 0) over the sphere, by a (theta, phi) grid over
// the hemisphere around n weighted by cos(theta) sin(theta). Each grid cell reads the
// environment's mip whose texels cover the cell, so the grid does not alias a sharp sun.
// Twin: reference::pbr::irradiance.
#include "environment.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform samplerCube environment;
layout(set = 0, binding = 1, rgba16f) uniform writeonly imageCube irradiance;
layout(push_constant, std430) uniform Grid {
    uint side;
    uint theta_steps;
    uint phi_steps;
} grid;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= grid.side || id.y >= grid.side) {
        return;
    }
    vec3 n = cube_direction(id.z, (float(id.x) + 0.5) / float(grid.side), (float(id.y) + 0.5) / float(grid.side));
    vec3 up = abs(n.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 t = normalize(cross(up, n));
    vec3 b = cross(n, t);
    float source_side = float(textureSize(environment, 0).x);
    float texel_solid_angle = 4.0 * 3.14159265358979 / (6.0 * source_side * source_side);
    float max_lod = float(textureQueryLevels(environment) - 1);
    float cell = (1.57079632679 / float(grid.theta_steps)) * (6.28318530718 / float(grid.phi_steps));
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < grid.theta_steps; ++i) {
        float theta = (float(i) + 0.5) / float(grid.theta_steps) * 1.57079632679;
        float w = cos(theta) * sin(theta);
        float lod = clamp(0.5 * log2(cell * sin(theta) / texel_solid_angle) + 1.0, 0.0, max_lod);
        for (uint j = 0u; j < grid.phi_steps; ++j) {
            float phi = (float(j) + 0.5) / float(grid.phi_steps) * 6.28318530718;
            vec3 d = t * (sin(theta) * cos(phi)) + b * (sin(theta) * sin(phi)) + n * cos(theta);
            sum += textureLod(environment, d, lod).rgb * w;
            weight += w;
        }
    }
    imageStore(irradiance, ivec3(id), vec4(sum / weight, 1.0));
}
