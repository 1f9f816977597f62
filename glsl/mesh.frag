#version 460
// @variant unlit: SHADING_UNLIT
// @variant flat: SHADING_FLAT
// @variant gouraud: SHADING_GOURAUD
// @variant phong: SHADING_PHONG
// @variant phong_affine: SHADING_PHONG AFFINE_UV
// @variant blinn: SHADING_PHONG BLINN
// Every material binds a base texture, three stage textures, a gloss map and an emission map
// (1x1 defaults where it has none), so the stages are data, not variants: the combine op and
// UV set of each stage come from push constants.
#include "frame.glsl"
#include "lighting.glsl"
#include "combine.glsl"

layout(location = 0) in vec3 in_world_normal;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec3 in_world_position;
#ifdef SHADING_FLAT
// Flat shading: the provoking vertex's lighting, one value per triangle.
#define LIGHT_INTERPOLATION flat
#else
#define LIGHT_INTERPOLATION
#endif
layout(location = 3) LIGHT_INTERPOLATION in vec3 in_diffuse;
layout(location = 4) LIGHT_INTERPOLATION in vec3 in_specular;
layout(location = 5) in vec2 in_uv1;
layout(location = 6) in vec4 in_world_tangent;

layout(set = 0, binding = 2) uniform sampler2D base_texture;
layout(set = 0, binding = 3) uniform sampler2D stage0;
layout(set = 0, binding = 4) uniform sampler2D stage1;
layout(set = 0, binding = 5) uniform sampler2D stage2;
layout(set = 0, binding = 6) uniform sampler2D gloss_map;
layout(set = 0, binding = 7) uniform sampler2D emission_map;
layout(set = 0, binding = 8) uniform sampler2D normal_map;

layout(location = 0) out vec4 out_colour;

#ifdef BLINN
const bool BLINN_HIGHLIGHT = true;
#else
const bool BLINN_HIGHLIGHT = false;
#endif

vec4 stage_texel(int index, vec2 uv) {
    if (index == 0) {
        return texture(stage0, uv);
    } else if (index == 1) {
        return texture(stage1, uv);
    }
    return texture(stage2, uv);
}

void main() {
#ifdef AFFINE_UV
    vec2 uv = in_uv * gl_FragCoord.w;
    vec2 uv1 = in_uv1 * gl_FragCoord.w;
#else
    vec2 uv = in_uv;
    vec2 uv1 = in_uv1;
#endif
    vec4 albedo = draw.base_colour * texture(base_texture, uv);
    int stage_count = draw.stages.x & 15;
    for (int i = 0; i < stage_count; ++i) {
        int packed = draw.stages[i + 1];
        albedo = combine(packed & 15, albedo, stage_texel(i, (packed >> 4) == 1 ? uv1 : uv));
    }
    vec3 diffuse;
    vec3 specular;
#if defined(SHADING_UNLIT)
    diffuse = vec3(1.0);
    specular = vec3(0.0);
#elif defined(SHADING_FLAT)
    // Lit once per triangle by the vertex shader, at its provoking vertex with the face normal
    // (the renderer draws flat materials from a faceted copy of the mesh); no highlight.
    diffuse = in_diffuse;
    specular = vec3(0.0);
#elif defined(SHADING_GOURAUD)
    diffuse = in_diffuse;
    specular = in_specular;
#else
    vec3 n = normalize(in_world_normal);
    if (draw.emission.a > 0.5) {
        // Dot3 bump mapping: the map's normal, from tangent space (t, n x t * w, n) to world.
        // Twin: reference::lighting::perturb_normal.
        vec3 t = normalize(in_world_tangent.xyz - n * dot(n, in_world_tangent.xyz));
        vec3 b = cross(n, t) * in_world_tangent.w;
        vec3 m = texture(normal_map, uv).xyz * 2.0 - 1.0;
        n = normalize(t * m.x + b * m.y + n * m.z);
    }
    light_surface(in_world_position, n, draw.specular.a, BLINN_HIGHLIGHT, diffuse, specular);
#endif
    // Maps a material lacks are not sampled at all (bits 8 and 9 of stages.x).
    float gloss = (draw.stages.x & 256) != 0 ? texture(gloss_map, uv).r : 1.0;
    vec3 emitted = (draw.stages.x & 512) != 0 ? draw.emission.rgb * texture(emission_map, uv).rgb : draw.emission.rgb;
    out_colour = vec4(albedo.rgb * diffuse + draw.specular.rgb * specular * gloss + emitted, albedo.a);
}
