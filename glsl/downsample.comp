#version 460
// One mip level from the one above it: each destination texel is the mean of the source
// area it covers, with partial texels weighted by coverage, so odd sizes average every
// texel (a 3x3 level becomes the mean of all 9). Twin: reference::mip::downsample_box.
#include "colour.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
// Sampled views decode sRGB, so the mean is taken in linear space.
layout(set = 0, binding = 0) uniform sampler2D source;
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D destination;

layout(push_constant, std430) uniform Sizes {
    ivec2 source_size;
    ivec2 destination_size;
    // 1: the destination is an sRGB image seen through a UNORM view; encode before storing.
    int encode_srgb;
} sizes;

void main() {
    ivec2 d = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(d, sizes.destination_size))) {
        return;
    }
    vec2 scale = vec2(sizes.source_size) / vec2(sizes.destination_size);
    vec2 lo = vec2(d) * scale;
    vec2 hi = lo + scale;
    vec4 sum = vec4(0.0);
    // Rounding can put `hi` a hair past the edge: never fetch beyond the last texel.
    ivec2 end = min(ivec2(ceil(hi)), sizes.source_size);
    for (int y = int(floor(lo.y)); y < end.y; ++y) {
        float wy = min(hi.y, float(y + 1)) - max(lo.y, float(y));
        for (int x = int(floor(lo.x)); x < end.x; ++x) {
            float wx = min(hi.x, float(x + 1)) - max(lo.x, float(x));
            sum += wx * wy * texelFetch(source, ivec2(x, y), 0);
        }
    }
    vec4 mean = sum / (scale.x * scale.y);
    if (sizes.encode_srgb != 0) {
        mean.rgb = srgb_encode(mean.rgb);
    }
    imageStore(destination, d, mean);
}
