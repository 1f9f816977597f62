#version 460
// An equirectangular (2:1) image resampled into the six faces of a cube (level 0): each
// cube texel's direction at its centre, turned into the image's own frame (its +Y up),
// looked up bilinearly (wrapping in longitude).
// Twin: reference::environment::{cube_direction, equirect_uv}, UpAxis::to_environment.
#include "environment.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform sampler2D equirect;
layout(set = 0, binding = 1, rgba16f) uniform writeonly imageCube cube;

layout(push_constant, std430) uniform Resample {
    // World directions into the image's frame (UpAxis::to_environment).
    mat3 world_to_environment;
    uint side;
} size;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= size.side || id.y >= size.side) {
        return;
    }
    float s = (float(id.x) + 0.5) / float(size.side);
    float t = (float(id.y) + 0.5) / float(size.side);
    vec3 d = cube_direction(id.z, s, t);
    vec4 c = textureLod(equirect, equirect_uv(size.world_to_environment * d), 0.0);
    imageStore(cube, ivec3(id), vec4(c.rgb, 1.0));
}
