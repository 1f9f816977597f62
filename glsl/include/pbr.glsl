// glTF's metallic-roughness BRDF (the specification's appendix B): GGX distribution, Smith
// height-correlated visibility, Schlick's Fresnel, Lambert diffuse; and image-based
// lighting by the split sum (a prefiltered specular cube with one roughness per mip, an
// irradiance cube, a BRDF lookup table) with Fdez-Aguera's multiple-scattering energy
// compensation. Twins in src/reference/pbr.rs.
#ifndef LIGHTSHOW_PBR_GLSL
#define LIGHTSHOW_PBR_GLSL

const float PI = 3.14159265358979;

// x^5 by multiplying, as the twins' powi(5) does: pow(x, 5.0) compiles to exp2(5 log2 x)
// on lavapipe, two polynomial approximations per call (3 ms of BoxTextured's 1080p frame).
float pow5(float x) {
    float x2 = x * x;
    return x2 * x2 * x;
}

// Trowbridge-Reitz (GGX) with alpha = roughness^2. Twin: reference::pbr::distribution_ggx.
float distribution_ggx(float n_dot_h, float alpha) {
    float a2 = alpha * alpha;
    float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

// Smith's height-correlated visibility V = G / (4 |n.l| |n.v|). Twin: reference::pbr::visibility.
float visibility_smith(float n_dot_l, float n_dot_v, float alpha) {
    float a2 = alpha * alpha;
    float ggx_v = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    float ggx_l = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    float sum = ggx_v + ggx_l;
    return sum > 0.0 ? 0.5 / sum : 0.0;
}

// Schlick's Fresnel from f0 at normal incidence to f90 at grazing incidence.
// Twin: reference::pbr::fresnel_to.
vec3 fresnel_schlick(vec3 f0, float f90, float v_dot_h) {
    return f0 + (vec3(f90) - f0) * pow5(clamp(1.0 - v_dot_h, 0.0, 1.0));
}

float max3(vec3 c) {
    return max(c.r, max(c.g, c.b));
}

// Radiance leaving towards v from light of `radiance` arriving along l, at a surface of
// base colour `base`, metalness and perceptual roughness: mix(dielectric, metal, metallic),
// the dielectric's Fresnel running from `dielectric_f0` to `dielectric_f90` and leaving
// 1 - max(F) to its diffuse layer (KHR_materials_specular), the metal's from the base colour
// to 1. Twin: reference::pbr::direct.
vec3 pbr_direct(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 base, float metallic, float roughness, vec3 dielectric_f0, float dielectric_f90) {
    float n_dot_l = clamp(dot(n, l), 0.0, 1.0);
    if (n_dot_l <= 0.0) {
        return vec3(0.0);
    }
    float alpha = roughness * roughness;
    vec3 h = normalize(l + v);
    float n_dot_v = clamp(dot(n, v), 0.0, 1.0);
    float v_dot_h = clamp(dot(v, h), 0.0, 1.0);
    vec3 f_dielectric = fresnel_schlick(dielectric_f0, dielectric_f90, v_dot_h);
    vec3 f_metal = fresnel_schlick(base, 1.0, v_dot_h);
    vec3 f = mix(f_dielectric, f_metal, metallic);
    vec3 c_diff = mix(base, vec3(0.0), metallic);
    vec3 diffuse = (1.0 - max3(f_dielectric)) * c_diff / PI;
    vec3 specular = f * visibility_smith(n_dot_l, n_dot_v, alpha) * distribution_ggx(clamp(dot(n, h), 0.0, 1.0), alpha);
    return (diffuse + specular) * radiance * n_dot_l;
}

// One lobe's split-sum energy, Fresnel from f0 to f90, with `ab` the BRDF table at
// (n.v, roughness): single-scattered FssEss and multiple-scattered FmsEms (Fdez-Aguera).
// Twin: reference::pbr::split_sum.
void pbr_split_sum(float n_dot_v, vec2 ab, float roughness, vec3 f0, float f90, out vec3 fss_ess, out vec3 fms_ems) {
    vec3 fr = max(vec3(f90 * (1.0 - roughness)), f0) - f0;
    vec3 k_s = f0 + fr * pow5(1.0 - n_dot_v);
    fss_ess = k_s * ab.x + f90 * ab.y;
    float ems = 1.0 - (ab.x + ab.y);
    vec3 f_avg = f0 + (vec3(f90) - f0) / 21.0;
    // A white metal channel (f_avg = 1) where the table holds no energy (ems = 1, e.g. the
    // black stand-in when there is no environment) would divide 0 by 0.
    fms_ems = ems * fss_ess * f_avg / max(1.0 - f_avg * ems, vec3(1e-4));
}

// The split-sum terms of image-based lighting: the specular weight applied to the
// prefiltered radiance and the diffuse weight applied to the irradiance. The lobes mix by
// metalness; the dielectric's diffuse layer keeps 1 - max(FssEss + FmsEms) of its light.
// Twin: reference::pbr::ibl_weights.
void pbr_ibl_weights(float n_dot_v, vec2 ab, vec3 base, float metallic, float roughness, vec3 dielectric_f0, float dielectric_f90, out vec3 specular, out vec3 diffuse) {
    vec3 fss_dielectric;
    vec3 fms_dielectric;
    pbr_split_sum(n_dot_v, ab, roughness, dielectric_f0, dielectric_f90, fss_dielectric, fms_dielectric);
    vec3 fss_metal;
    vec3 fms_metal;
    pbr_split_sum(n_dot_v, ab, roughness, base, 1.0, fss_metal, fms_metal);
    vec3 c_diff = mix(base, vec3(0.0), metallic);
    specular = mix(fss_dielectric, fss_metal, metallic);
    diffuse = mix(fms_dielectric, fms_metal, metallic) + c_diff * (1.0 - max3(fss_dielectric + fms_dielectric));
}

#endif
