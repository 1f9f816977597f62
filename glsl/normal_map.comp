#version 460
// A normal map from a height map: intensity as height, central differences (not halved),
// n = (-dh/dx * S, -dh/dy * S, 1) normalised, packed as n * 0.5 + 0.5.
// Twin: reference::normal_map.
#include "colour.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D height_map;
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D normal_map;

layout(push_constant, std430) uniform Params {
    ivec2 size;
    float strength;
    int wrap;     // 1: the map tiles; 0: edge texels repeat
    int invert_y; // 1: flip the green channel
} params;

float height_at(ivec2 c) {
    c = params.wrap != 0 ? ((c % params.size) + params.size) % params.size : clamp(c, ivec2(0), params.size - 1);
    return intensity(texelFetch(height_map, c, 0).rgb);
}

void main() {
    ivec2 c = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(c, params.size))) {
        return;
    }
    // The chapter's differences: skip the centre texel, not halved; y runs up the image
    // (green up, as glTF expects), so y + 1 is the row above.
    float dh_dx = height_at(c + ivec2(1, 0)) - height_at(c - ivec2(1, 0));
    float dh_dy = height_at(c - ivec2(0, 1)) - height_at(c + ivec2(0, 1));
    vec3 n = normalize(vec3(-dh_dx * params.strength, -dh_dy * params.strength, 1.0));
    if (params.invert_y != 0) {
        n.y = -n.y;
    }
    imageStore(normal_map, c, vec4(n * 0.5 + 0.5, 1.0));
}
