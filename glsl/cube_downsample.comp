#version 460
// One mip level of an environment cube from the level above, all six faces: each destination
// texel is the mean of the 2x2 source texels it covers, read as one bilinear lookup at their
// shared corner (what a linear 2:1 blit computes). A compute pass instead of blits because
// lavapipe builds its blit shaders on a process's first blits (70 ms measured for a 128-texel
// cube's chain). Sides are powers of two, so the corners fall on texel boundaries (to an ulp:
// the direction is normalised, and a bilinear weight of 0.5 +- 1e-7 changes nothing).
// Twin: reference::mip's box filter, through reference::environment::cube_direction.
#include "environment.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform samplerCube source;
layout(set = 0, binding = 1, rgba16f) uniform writeonly imageCube destination;

layout(push_constant, std430) uniform Size {
    uint side; // the destination's
} size;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= size.side || id.y >= size.side) {
        return;
    }
    float s = (float(id.x) + 0.5) / float(size.side);
    float t = (float(id.y) + 0.5) / float(size.side);
    imageStore(destination, ivec3(id), textureLod(source, cube_direction(id.z, s, t), 0.0));
}
