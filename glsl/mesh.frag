#version 460
// @axis shading: unlit flat gouraud phong blinn pbr
// @axis mapping: perspective affine
// Mesh fragments in linear light, into the HDR target. The material is data (the material
// buffer, and its textures in descriptor set 1 with 1x1 stand-ins where it has none); the
// variants are the shading model and the mapping, and specialization constants
// (features.glsl) leave out the code of features no material of the pipeline has.
#include "frame.glsl"
#include "features.glsl"
#include "draw.glsl"
#include "lighting.glsl"
#include "combine.glsl"
#include "fog.glsl"
#include "environment.glsl"
#include "pbr.glsl"
#include "clearcoat.glsl"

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
layout(location = 12) in vec4 in_map_uv0;
layout(location = 13) in vec4 in_map_uv1;
layout(location = 14) in vec2 in_map_uv2;
layout(location = 15) in vec4 in_colour;

// Whether this pipeline fogs (render::mesh_pipelines::FOG_CONSTANT_ID).
layout(constant_id = 0) const bool FOG = false;

layout(set = 1, binding = 0) uniform sampler2D base_texture;
layout(set = 1, binding = 1) uniform sampler2D stage0;
layout(set = 1, binding = 2) uniform sampler2D stage1;
layout(set = 1, binding = 3) uniform sampler2D stage2;
layout(set = 1, binding = 4) uniform sampler2D gloss_map;
layout(set = 1, binding = 5) uniform sampler2D emission_map;
layout(set = 1, binding = 6) uniform sampler2D normal_map;
layout(set = 1, binding = 7) uniform sampler2D metallic_roughness_map;
layout(set = 1, binding = 8) uniform sampler2D occlusion_map;
layout(set = 1, binding = 9) uniform sampler2D specular_map;
layout(set = 1, binding = 10) uniform sampler2D specular_colour_map;
layout(set = 1, binding = 11) uniform sampler2D clearcoat_map;
layout(set = 1, binding = 12) uniform sampler2D clearcoat_roughness_map;
layout(set = 1, binding = 13) uniform sampler2D clearcoat_normal_map;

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

// Dot3 bump mapping: `map`'s normal at `uv` (with its gradients), x and y times `scale`,
// from tangent space (t, n x t * w, n) about the normal n to world. Twin: the analytic
// normals of conform::material_cases::normal_mapped_bump.
vec3 mapped_normal(sampler2D map, vec2 map_uv, vec2 dx, vec2 dy, float scale, vec3 n, float facing) {
    vec3 t = normalize(in_world_tangent.xyz - n * dot(n, in_world_tangent.xyz));
    vec3 b = cross(n, t) * in_world_tangent.w * facing;
    vec3 m = textureGrad(map, map_uv, dx, dy).xyz * 2.0 - 1.0;
    m.xy *= scale;
    return normalize(t * m.x + b * m.y + n * m.z);
}

void main() {
    Material material = materials[draw.material];
#ifdef MAPPING_AFFINE
    float w = gl_FragCoord.w;
#else
    float w = 1.0;
#endif
    vec2 uv = in_uv * w;
    vec2 uv1 = in_uv1 * w;
    vec2 base_uv = in_map_uv0.xy * w;
    vec2 mr_uv = in_map_uv0.zw * w;
    vec2 normal_uv = in_map_uv1.xy * w;
    vec2 occlusion_uv = in_map_uv1.zw * w;
    vec2 emission_uv = in_map_uv2 * w;
    // Derivatives in uniform control flow, from varyings only.
    vec2 uv_dx = dFdx(uv);
    vec2 uv_dy = dFdy(uv);
    vec2 uv1_dx = dFdx(uv1);
    vec2 uv1_dy = dFdy(uv1);
    vec2 mr_dx = dFdx(mr_uv);
    vec2 mr_dy = dFdy(mr_uv);
    vec2 normal_dx = dFdx(normal_uv);
    vec2 normal_dy = dFdy(normal_uv);
    vec2 occlusion_dx = dFdx(occlusion_uv);
    vec2 occlusion_dy = dFdy(occlusion_uv);
    vec2 emission_dx = dFdx(emission_uv);
    vec2 emission_dy = dFdy(emission_uv);

    vec4 albedo = material.base_colour * in_colour;
    if (BASE_TEXTURE) {
        albedo *= texture(base_texture, base_uv);
    }
    uint stage_count = STAGES ? material.stage_count : 0u;
    for (uint i = 0u; i < stage_count; ++i) {
        bool second = material.stage_uv_set[i] == 1u;
        vec4 texel = second ? stage_texel(i, uv1, uv1_dx, uv1_dy) : stage_texel(i, uv, uv_dx, uv_dy);
        albedo = combine(int(material.stage_op[i]), albedo, texel);
    }
    // Without the test the pipeline has no discard, so depth can be tested early.
    if (ALPHA_TEST && material.alpha_mode == ALPHA_MASK && albedo.a < material.alpha_cutoff) {
        discard;
    }
    // Only BLEND keeps the alpha: glTF's MASK output is "either fully opaque or fully
    // transparent" (the test above decided which), and OPAQUE ignores it.
    float alpha = material.alpha_mode == ALPHA_BLEND ? albedo.a : 1.0;

    // A double-sided surface seen from behind is lit from its back.
    float facing = (material.double_sided != 0u && !gl_FrontFacing) ? -1.0 : 1.0;
    vec3 surface_normal = normalize(in_world_normal) * facing;
#if defined(SHADING_PHONG) || defined(SHADING_BLINN) || defined(SHADING_PBR)
    if (NORMAL_MAP && material.normal_mapped != 0u) {
        surface_normal = mapped_normal(normal_map, normal_uv, normal_dx, normal_dy, material.normal_scale, surface_normal, facing);
    }
#endif
    vec3 incident = normalize(in_view_vector);
    vec3 emitted = material.emission;
    if (EMISSION_MAP && material.emission_mapped != 0u) {
        emitted *= textureGrad(emission_map, emission_uv, emission_dx, emission_dy).rgb;
    }
    vec3 colour;
    vec3 highlight = vec3(0.0);
#if defined(SHADING_PBR)
    // glTF metallic-roughness: the punctual lights, then image-based lighting.
    float metallic = material.metallic;
    float roughness = material.roughness;
    if (METALLIC_ROUGHNESS_MAP && material.metallic_roughness_mapped != 0u) {
        vec4 mr = textureGrad(metallic_roughness_map, mr_uv, mr_dx, mr_dy);
        roughness *= mr.g;
        metallic *= mr.b;
    }
    roughness = clamp(roughness, 0.03, 1.0);
    metallic = clamp(metallic, 0.0, 1.0);
    float occlusion = 1.0;
    if (OCCLUSION_MAP && material.occlusion_mapped != 0u) {
        float ao = textureGrad(occlusion_map, occlusion_uv, occlusion_dx, occlusion_dy).r;
        occlusion = 1.0 + material.occlusion_strength * (ao - 1.0);
    }
    vec3 v = -incident;
    vec3 n = surface_normal;
    // KHR_materials_specular: the dielectric reflectance, tinted at normal incidence and
    // clamped before its weight scales it, each factor times its map (the weight by the
    // specular map's alpha, the tint by the colour map's RGB). The maps' transforms are
    // applied here, to uv or uv1 and their derivatives, which is exact: the transform is
    // affine. Twin: reference::pbr::Surface::dielectric_f0_colour.
    float lobe_weight = material.specular_weight;
    vec3 lobe_tint = material.specular_colour;
    if (SPECULAR_MAPS && material.specular_weight_mapped != 0u) {
        UvTransform t = material.specular_uv;
        lobe_weight *= textureGrad(specular_map, uv_transform_point(t, uv, uv1),
            uv_transform_vector(t, uv_dx, uv1_dx), uv_transform_vector(t, uv_dy, uv1_dy)).a;
    }
    if (SPECULAR_MAPS && material.specular_colour_mapped != 0u) {
        UvTransform t = material.specular_colour_uv;
        lobe_tint *= textureGrad(specular_colour_map, uv_transform_point(t, uv, uv1),
            uv_transform_vector(t, uv_dx, uv1_dx), uv_transform_vector(t, uv_dy, uv1_dy)).rgb;
    }
    vec3 dielectric_f0 = min(material.dielectric_f0 * lobe_tint, vec3(1.0)) * lobe_weight;
    float dielectric_f90 = lobe_weight;
    // KHR_materials_clearcoat: the coat's factor and roughness, each times its map, and its
    // normal: the geometry's (not the base's normal map), or its own map's. What it replaces
    // of the light under it, coat_weight, is its factor times its Fresnel.
    float coat_weight = 0.0;
    float coat_roughness = 0.03;
    vec3 coat_normal = n;
    vec3 coat_light = vec3(0.0);
    if (CLEARCOAT && material.clearcoat_factor > 0.0) {
        float coat_factor = material.clearcoat_factor;
        if (material.clearcoat_factor_mapped != 0u) {
            UvTransform t = material.clearcoat_uv;
            coat_factor *= textureGrad(clearcoat_map, uv_transform_point(t, uv, uv1),
                uv_transform_vector(t, uv_dx, uv1_dx), uv_transform_vector(t, uv_dy, uv1_dy)).r;
        }
        coat_roughness = material.clearcoat_roughness;
        if (material.clearcoat_roughness_mapped != 0u) {
            UvTransform t = material.clearcoat_roughness_uv;
            coat_roughness *= textureGrad(clearcoat_roughness_map, uv_transform_point(t, uv, uv1),
                uv_transform_vector(t, uv_dx, uv1_dx), uv_transform_vector(t, uv_dy, uv1_dy)).g;
        }
        coat_roughness = clamp(coat_roughness, 0.03, 1.0);
        coat_normal = normalize(in_world_normal) * facing;
        if (material.clearcoat_normal_mapped != 0u) {
            UvTransform t = material.clearcoat_normal_uv;
            coat_normal = mapped_normal(clearcoat_normal_map, uv_transform_point(t, uv, uv1),
                uv_transform_vector(t, uv_dx, uv1_dx), uv_transform_vector(t, uv_dy, uv1_dy),
                material.clearcoat_normal_scale, coat_normal, facing);
        }
        coat_weight = coat_factor * coat_fresnel(coat_normal, v);
    }
    colour = vec3(0.0);
    for (uint i = 0u; i < light_count; ++i) {
        vec3 l;
        vec3 radiance;
        if (light_arriving(lights[i], in_world_position, l, radiance)) {
            colour += pbr_direct(n, v, l, radiance, albedo.rgb, metallic, roughness, dielectric_f0, dielectric_f90);
            if (CLEARCOAT && coat_weight > 0.0) {
                coat_light += coat_direct(coat_normal, v, l, radiance, coat_roughness);
            }
        } else {
            // An ambient light: uniform irradiance on the diffuse lobe.
            colour += radiance * mix(albedo.rgb, vec3(0.0), metallic) * occlusion;
        }
    }
    float n_dot_v = clamp(dot(n, v), 0.0, 1.0);
    vec2 ab = textureLod(brdf_table, vec2(n_dot_v, roughness), 0.0).rg;
    vec3 specular_weight;
    vec3 diffuse_weight;
    pbr_ibl_weights(n_dot_v, ab, albedo.rgb, metallic, roughness, dielectric_f0, dielectric_f90, specular_weight, diffuse_weight);
    float levels = float(textureQueryLevels(prefiltered_map));
    vec3 prefiltered = textureLod(prefiltered_map, reflect(incident, n), roughness * (levels - 1.0)).rgb;
    vec3 irradiance = textureLod(irradiance_map, n, 0.0).rgb;
    colour += (prefiltered * specular_weight + irradiance * diffuse_weight) * occlusion;
    colour += emitted;
    if (CLEARCOAT && coat_weight > 0.0) {
        // The coat's lobe in the environment: its prefiltered radiance times its albedo
        // A + B (the split sum with F = 1). Twin: reference::clearcoat::coat_ibl_weight.
        vec2 coat_ab = textureLod(brdf_table, vec2(clamp(dot(coat_normal, v), 0.0, 1.0), coat_roughness), 0.0).rg;
        vec3 coat_prefiltered = textureLod(prefiltered_map, reflect(incident, coat_normal), coat_roughness * (levels - 1.0)).rgb;
        coat_light += coat_prefiltered * (coat_ab.x + coat_ab.y) * occlusion;
        // fresnel_coat: the coat replaces coat_weight of everything under it, emission too.
        // Twin: reference::clearcoat::coated.
        colour = mix(colour, coat_light, coat_weight);
    }
#else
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
    light_surface(views[draw.view].eye, in_world_position, surface_normal, material.shininess, BLINN_HIGHLIGHT, diffuse, specular);
#endif
    // Maps a material lacks are not sampled at all.
    float gloss = GLOSS_MAP && material.gloss_mapped != 0u ? textureGrad(gloss_map, uv, uv_dx, uv_dy).r : 1.0;
    highlight = material.specular * specular * gloss;
    colour = albedo.rgb * diffuse + highlight + emitted;
#endif
    // The environment, reflected and refracted. Directions and their derivatives come from
    // varyings in uniform control flow; the lookups take explicit gradients (scaled by the
    // material's blur, 2^blur, for rougher reflections).
    vec3 reflected = reflect(incident, surface_normal);
    vec3 refracted = REFRACTION && in_eta > 0.0 ? refract(incident, surface_normal, in_eta) : vec3(0.0);
    vec3 reflected_dx = dFdx(reflected);
    vec3 reflected_dy = dFdy(reflected);
    vec3 refracted_dx = dFdx(refracted);
    vec3 refracted_dy = dFdy(refracted);
    vec2 sphere_uv = sphere_map_uv(in_view_rotation * reflected);
    vec2 sphere_dx = dFdx(sphere_uv);
    vec2 sphere_dy = dFdy(sphere_uv);
    if (ENVIRONMENT && material.environment_lookup != ENVIRONMENT_NONE) {
        float blur = exp2(material.environment_blur);
        vec3 mirrored = material.environment_lookup == ENVIRONMENT_SPHERE
            ? textureGrad(sphere_map, sphere_uv, sphere_dx * blur, sphere_dy * blur).rgb
            : textureGrad(environment, reflected, reflected_dx * blur, reflected_dy * blur).rgb;
        if (REFRACTION && material.ior > 0.0) {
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
    out_colour = vec4(colour, alpha);
}
