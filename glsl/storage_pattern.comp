#version 460
// @variant fill: FILL
// @variant accumulate: ACCUMULATE
// @variant swizzle_copy: SWIZZLE_COPY
// Storage-image passes that read and write in the GENERAL layout, so the frame graph's
// same-layout barriers (write after write, read after write) are exercised under
// synchronization validation. Twin: conform::storage_cases::expected_pattern.
layout(local_size_x = 8, local_size_y = 8) in;

#if defined(SWIZZLE_COPY)
layout(set = 0, binding = 0, rgba8) uniform readonly image2D image; // the source: binding 0 is `image` in every variant
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D destination;
#elif defined(FILL)
layout(set = 0, binding = 0, rgba8) uniform writeonly image2D image;
#else
layout(set = 0, binding = 0, rgba8) uniform image2D image;
#endif

layout(push_constant, std430) uniform Pattern {
    ivec2 size;
    vec4 add; // what `accumulate` adds
} pattern;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, pattern.size))) {
        return;
    }
#if defined(FILL)
    imageStore(image, p, vec4(float(p.x * 8), float(p.y * 8), float((p.x ^ p.y) * 4), 255.0) / 255.0);
#elif defined(ACCUMULATE)
    imageStore(image, p, imageLoad(image, p) + pattern.add);
#else
    imageStore(destination, p, imageLoad(image, p).bgra);
#endif
}
