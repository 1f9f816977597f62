#version 460
// @variant ramp_1d: LOOKUP_1D
// @variant volume_3d: LOOKUP_3D
// @variant cube: LOOKUP_CUBE
// @variant array: LOOKUP_ARRAY
// Full-screen lookups of the other texture shapes at level 0, each pixel's coordinate a
// closed-form function of its position. Twins: conform::shape_cases (coordinates) and
// reference::texture (sampling).
#include "lookup_coords.glsl"

#if defined(LOOKUP_1D)
layout(set = 0, binding = 0) uniform sampler1D lookup_texture;
#elif defined(LOOKUP_3D)
layout(set = 0, binding = 0) uniform sampler3D lookup_texture;
#elif defined(LOOKUP_CUBE)
layout(set = 0, binding = 0) uniform samplerCube lookup_texture;
#elif defined(LOOKUP_ARRAY)
layout(set = 0, binding = 0) uniform sampler2DArray lookup_texture;
#endif

layout(push_constant, std430) uniform Lookup {
    vec4 a;
    vec4 b;
    vec4 c;
    vec4 size; // xy: target size in pixels
} lookup;

layout(location = 0) out vec4 out_colour;

void main() {
    vec2 f = gl_FragCoord.xy / lookup.size.xy;
#if defined(LOOKUP_1D)
    out_colour = textureLod(lookup_texture, f.x * lookup.a.x + lookup.a.y, 0.0);
#elif defined(LOOKUP_3D)
    out_colour = textureLod(lookup_texture, lookup.a.xyz + f.x * lookup.b.xyz + f.y * lookup.c.xyz, 0.0);
#elif defined(LOOKUP_CUBE)
    out_colour = textureLod(lookup_texture, cube_tile_direction(f), 0.0);
#elif defined(LOOKUP_ARRAY)
    float layers = lookup.a.x;
    float tile = floor(f.x * layers);
    vec2 uv = vec2(fract(f.x * layers), f.y);
    out_colour = textureLod(lookup_texture, vec3(uv, tile + lookup.a.y), 0.0);
#endif
}
