#version 460
// @variant grayscale: POST_GRAYSCALE
// @variant invert: POST_INVERT
// Post effects on linear HDR light, before the output transform, in place: each invocation
// reads and rewrites exactly its own texel, so the frame needs no second HDR image (the
// showcase's 1080p graph: 24 MiB of transients instead of 32). Twins: reference::post.
#include "post.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0, rgba16f) uniform image2D colour;

layout(push_constant, std430) uniform Size {
    uvec2 size;
} target;

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= target.size.x || id.y >= target.size.y) {
        return;
    }
    vec4 c = imageLoad(colour, ivec2(id));
#if defined(POST_GRAYSCALE)
    c = grayscale(c);
#elif defined(POST_INVERT)
    c = invert(c);
#endif
    imageStore(colour, ivec2(id), c);
}
