#version 460
// @axis shading: unlit flat gouraud phong blinn
// @axis mapping: perspective affine
// Mesh fragments in linear light, into the HDR target. The material is data (the material
// buffer, and its textures in descriptor set 1 with 1x1 stand-ins where it has none), so the
// only variants are the shading model and the mapping.
#include "frame.glsl"
#include "draw.glsl"
#include "lighting.glsl"
#include "combine.glsl"
#include "fog.glsl"
#include "environment.glsl"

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
layout(location = 7) in vec3 in_view_vector;
layout(location = 8) flat in float in_eta;
layout(location = 9) flat in mat3 in_view_rotation;

// Whether this pipeline fogs (render::scene_gpu::FOG_CONSTANT_ID).
layout(constant_id = 0) const bool FOG = false;

layout(set = 1, binding = 0) uniform sampler2D base_texture;
layout(set = 1, binding = 1) uniform sampler2D stage0;
layout(set = 1, binding = 2) uniform sampler2D stage1;
layout(set = 1, binding = 3) uniform sampler2D stage2;
layout(set = 1, binding = 4) uniform sampler2D gloss_map;
layout(set = 1, binding = 5) uniform sampler2D emission_map;
layout(set = 1, binding = 6) uniform sampler2D normal_map;

layout(location = 0) out vec4 out_colour;

#ifdef SHADING_BLINN
const bool BLINN_HIGHLIGHT = true;
#else
const bool BLINN_HIGHLIGHT = false;
#endif

// Lookups under a branch on a material field take explicit gradients: lavapipe runs helper
// invocations with storage-buffer reads masked to zero, so a branch on a material field can
// leave them out of an implicit-derivative lookup at triangle edges.
vec4 stage_texel(uint index, vec2 uv, vec2 dx, vec2 dy) {
    if (index == 0u) {
        return textureGrad(stage0, uv, dx, dy);
    } else if (index == 1u) {
        return textureGrad(stage1, uv, dx, dy);
    }
    return textureGrad(stage2, uv, dx, dy);
}

void main() {
    Material material = materials[draw.material];
#ifdef MAPPING_AFFINE
    vec2 uv = in_uv * gl_FragCoord.w;
    vec2 uv1 = in_uv1 * gl_FragCoord.w;
#else
    vec2 uv = in_uv;
    vec2 uv1 = in_uv1;
#endif
    vec2 uv_dx = dFdx(uv);
    vec2 uv_dy = dFdy(uv);
    vec2 uv1_dx = dFdx(uv1);
    vec2 uv1_dy = dFdy(uv1);
    vec4 albedo = material.base_colour * texture(base_texture, uv);
    for (uint i = 0u; i < material.stage_count; ++i) {
        bool second = material.stage_uv_set[i] == 1u;
        vec4 texel = second ? stage_texel(i, uv1, uv1_dx, uv1_dy) : stage_texel(i, uv, uv_dx, uv_dy);
        albedo = combine(int(material.stage_op[i]), albedo, texel);
    }
    vec3 diffuse;
    vec3 specular;
    vec3 surface_normal = normalize(in_world_normal);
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
    if (material.normal_mapped != 0u) {
        // Dot3 bump mapping: the map's normal, from tangent space (t, n x t * w, n) to world.
        // Twin: the analytic normals of conform::material_cases::normal_mapped_bump.
        vec3 t = normalize(in_world_tangent.xyz - n * dot(n, in_world_tangent.xyz));
        vec3 b = cross(n, t) * in_world_tangent.w;
        vec3 m = textureGrad(normal_map, uv, uv_dx, uv_dy).xyz * 2.0 - 1.0;
        n = normalize(t * m.x + b * m.y + n * m.z);
    }
    surface_normal = n;
    light_surface(views[draw.view].eye, in_world_position, n, material.shininess, BLINN_HIGHLIGHT, diffuse, specular);
#endif
    // Maps a material lacks are not sampled at all.
    float gloss = material.gloss_mapped != 0u ? textureGrad(gloss_map, uv, uv_dx, uv_dy).r : 1.0;
    vec3 emitted = material.emission;
    if (material.emission_mapped != 0u) {
        emitted *= textureGrad(emission_map, uv, uv_dx, uv_dy).rgb;
    }
    vec3 highlight = material.specular * specular * gloss;
    vec3 colour = albedo.rgb * diffuse + highlight + emitted;
    // The environment, reflected and refracted. Directions and their derivatives come from
    // varyings in uniform control flow; the lookups take explicit gradients (scaled by the
    // material's blur, 2^blur, for rougher reflections).
    vec3 incident = normalize(in_view_vector);
    vec3 reflected = reflect(incident, surface_normal);
    vec3 refracted = in_eta > 0.0 ? refract(incident, surface_normal, in_eta) : vec3(0.0);
    vec3 reflected_dx = dFdx(reflected);
    vec3 reflected_dy = dFdy(reflected);
    vec3 refracted_dx = dFdx(refracted);
    vec3 refracted_dy = dFdy(refracted);
    vec2 sphere_uv = sphere_map_uv(in_view_rotation * reflected);
    vec2 sphere_dx = dFdx(sphere_uv);
    vec2 sphere_dy = dFdy(sphere_uv);
    if (material.environment_lookup != ENVIRONMENT_NONE) {
        float blur = exp2(material.environment_blur);
        vec3 mirrored = material.environment_lookup == ENVIRONMENT_SPHERE
            ? textureGrad(sphere_map, sphere_uv, sphere_dx * blur, sphere_dy * blur).rgb
            : textureGrad(environment, reflected, reflected_dx * blur, reflected_dy * blur).rgb;
        if (material.ior > 0.0) {
            // Twin: reference::environment::refraction_split. Total internal reflection
            // (refract returns 0) falls back to the reflection.
            vec3 through = vec3(0.0);
            float fresnel = 1.0;
            if (refracted != vec3(0.0)) {
                float cos_theta = material.ior >= 1.0 ? -dot(surface_normal, incident) : -dot(surface_normal, refracted);
                fresnel = schlick(cos_theta, 1.0, material.ior);
                through = textureGrad(environment, refracted, refracted_dx * blur, refracted_dy * blur).rgb * albedo.rgb;
            }
            colour = mix(through, mirrored, fresnel) + highlight + emitted;
        } else {
            colour = mix(colour, mirrored, material.reflectivity);
        }
    }
    // Fog last, from the view's eye (a mirrored view's eye is the reflected one, so the
    // whole path counts). FOG is a specialization constant: a fogless pipeline compiles none
    // of this (CPU drivers would otherwise run it under a mask).
    if (FOG && fog.any != 0u && material.fogged != 0u) {
        View view = views[draw.view];
        float view_depth = -(view.view * vec4(in_world_position, 1.0)).z;
        colour = fog_apply(colour, fog_factor(view.eye, in_world_position, view_depth));
    }
    out_colour = vec4(colour, albedo.a);
}
