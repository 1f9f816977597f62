#version 460
// @variant flat: STORE_FORMAT=rgba8
// @variant flat_rgba16: STORE_FORMAT=rgba16
// @variant flat_rgba32f: STORE_FORMAT=rgba32f
// @variant volume: VOLUME STORE_FORMAT=rgba8
// One mip level from the one above it: each destination texel is the mean of the source
// area (or volume) it covers, with partial texels weighted by coverage, so odd sizes average
// every texel (a 3x3 level becomes the mean of all 9). Stored in the image's own format
// (8-bit, 16-bit UNORM or 32-bit float), so no format needs the CPU. Twin: reference::mip.
// Two specialization constants compile out what a level does not need: lavapipe runs a
// uniform branch's both sides, and its per-lane loop bounds cost as much again.
#include "colour.glsl"

#ifdef VOLUME
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0) uniform sampler3D source;
layout(set = 0, binding = 1, STORE_FORMAT) uniform writeonly image3D destination;
#else
layout(local_size_x = 8, local_size_y = 8) in;
// Sampled views decode sRGB, so the mean is taken in linear space.
layout(set = 0, binding = 0) uniform sampler2D source;
layout(set = 0, binding = 1, STORE_FORMAT) uniform writeonly image2D destination;
#endif

// Each side is exactly twice the destination's (2D only): each texel is the mean of its 2x2
// source texels, fetched directly.
layout(constant_id = 0) const bool HALVES = false;
// The destination is an sRGB image seen through a UNORM view: encode before storing.
layout(constant_id = 1) const bool ENCODE_SRGB = false;

layout(push_constant, std430) uniform Sizes {
    ivec4 source_size;      // xyz (z = 1 for 2D)
    ivec4 destination_size; // xyz
} sizes;

// Coverage of source texel i by the destination interval [lo, hi).
float coverage(int i, float lo, float hi) {
    return min(hi, float(i + 1)) - max(lo, float(i));
}

// The coverage-weighted mean of the source area (or volume) destination texel `d` covers.
vec4 coverage_mean(ivec3 d) {
    vec3 scale = vec3(sizes.source_size.xyz) / vec3(sizes.destination_size.xyz);
    vec3 lo = vec3(d) * scale;
    vec3 hi = lo + scale;
    // Rounding can put `hi` a hair past the edge: never fetch beyond the last texel.
    ivec3 end = min(ivec3(ceil(hi)), sizes.source_size.xyz);
    vec4 sum = vec4(0.0);
#ifdef VOLUME
    for (int z = int(floor(lo.z)); z < end.z; ++z) {
        float wz = coverage(z, lo.z, hi.z);
#else
    {
        int z = 0;
        float wz = 1.0;
#endif
        for (int y = int(floor(lo.y)); y < end.y; ++y) {
            float wy = coverage(y, lo.y, hi.y);
            for (int x = int(floor(lo.x)); x < end.x; ++x) {
                float wx = coverage(x, lo.x, hi.x);
#ifdef VOLUME
                sum += wx * wy * wz * texelFetch(source, ivec3(x, y, z), 0);
#else
                sum += wx * wy * wz * texelFetch(source, ivec2(x, y), 0);
#endif
            }
        }
    }
#ifdef VOLUME
    return sum / (scale.x * scale.y * scale.z);
#else
    return sum / (scale.x * scale.y);
#endif
}

#ifndef VOLUME
// coverage_mean of an exact halving: the same sums in the same order, without the loops. Its
// weights are exactly 1 where the division 2n / n is exactly 2 (lavapipe's is), so there the
// results are the same bits; where the division is looser, this one is the exact box filter.
vec4 halved_mean(ivec2 d) {
    ivec2 s = 2 * d;
    vec4 sum = texelFetch(source, s, 0) + texelFetch(source, s + ivec2(1, 0), 0);
    sum += texelFetch(source, s + ivec2(0, 1), 0);
    sum += texelFetch(source, s + ivec2(1, 1), 0);
    return sum / 4.0;
}
#endif

void main() {
    ivec3 d = ivec3(gl_GlobalInvocationID.xyz);
    if (any(greaterThanEqual(d, sizes.destination_size.xyz))) {
        return;
    }
#ifdef VOLUME
    vec4 mean = coverage_mean(d);
#else
    vec4 mean;
    if (HALVES) {
        mean = halved_mean(d.xy);
    } else {
        mean = coverage_mean(d);
    }
#endif
    if (ENCODE_SRGB) {
        mean.rgb = srgb_encode(mean.rgb);
    }
#ifdef VOLUME
    imageStore(destination, d, mean);
#else
    imageStore(destination, d.xy, mean);
#endif
}
