#version 460
// @variant colour
// @variant textured: BASE_TEXTURE
// @variant textured_affine: BASE_TEXTURE AFFINE_UV
#include "frame.glsl"
#include "lighting.glsl"

layout(location = 0) in vec3 in_world_normal;
layout(location = 1) in vec2 in_uv;

#ifdef BASE_TEXTURE
layout(set = 0, binding = 1) uniform sampler2D base_texture;
#endif

layout(location = 0) out vec4 out_colour;

void main() {
    vec4 albedo = draw.base_colour;
#ifdef BASE_TEXTURE
#ifdef AFFINE_UV
    albedo *= texture(base_texture, in_uv * gl_FragCoord.w);
#else
    albedo *= texture(base_texture, in_uv);
#endif
#endif
    vec3 lit = lambert(albedo.rgb, normalize(in_world_normal), frame.light_direction.xyz,
                       frame.light_colour.rgb, frame.ambient.rgb);
    out_colour = vec4(lit, albedo.a);
}
