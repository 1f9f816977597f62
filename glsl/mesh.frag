#version 460
// @variant unlit_colour: SHADING_UNLIT
// @variant unlit_textured: SHADING_UNLIT BASE_TEXTURE
// @variant flat_colour: SHADING_FLAT
// @variant flat_textured: SHADING_FLAT BASE_TEXTURE
// @variant gouraud_colour: SHADING_GOURAUD
// @variant gouraud_textured: SHADING_GOURAUD BASE_TEXTURE
// @variant phong_colour: SHADING_PHONG
// @variant phong_textured: SHADING_PHONG BASE_TEXTURE
// @variant phong_textured_affine: SHADING_PHONG BASE_TEXTURE AFFINE_UV
// @variant blinn_colour: SHADING_PHONG BLINN
// @variant blinn_textured: SHADING_PHONG BLINN BASE_TEXTURE
#include "frame.glsl"
#include "lighting.glsl"

layout(location = 0) in vec3 in_world_normal;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec3 in_world_position;
layout(location = 3) in vec3 in_diffuse;
layout(location = 4) in vec3 in_specular;

#ifdef BASE_TEXTURE
layout(set = 0, binding = 2) uniform sampler2D base_texture;
#endif

layout(location = 0) out vec4 out_colour;

#ifdef BLINN
const bool BLINN_HIGHLIGHT = true;
#else
const bool BLINN_HIGHLIGHT = false;
#endif

void main() {
    vec4 albedo = draw.base_colour;
#ifdef BASE_TEXTURE
#ifdef AFFINE_UV
    albedo *= texture(base_texture, in_uv * gl_FragCoord.w);
#else
    albedo *= texture(base_texture, in_uv);
#endif
#endif
    vec3 diffuse;
    vec3 specular;
#if defined(SHADING_UNLIT)
    diffuse = vec3(1.0);
    specular = vec3(0.0);
#elif defined(SHADING_FLAT)
    // The face normal from the position's screen derivatives; no highlight.
    vec3 face = normalize(cross(dFdx(in_world_position), dFdy(in_world_position)));
    if (dot(face, in_world_normal) < 0.0) {
        face = -face;
    }
    light_surface(in_world_position, face, 1.0, false, diffuse, specular);
    specular = vec3(0.0);
#elif defined(SHADING_GOURAUD)
    diffuse = in_diffuse;
    specular = in_specular;
#else
    light_surface(in_world_position, normalize(in_world_normal), draw.specular.a, BLINN_HIGHLIGHT, diffuse, specular);
#endif
    out_colour = vec4(albedo.rgb * diffuse + draw.specular.rgb * specular, albedo.a);
}
