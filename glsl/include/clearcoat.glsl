// A clear coat's layer (KHR_materials_clearcoat): a dielectric of index 1.5 whose GGX lobe
// (no Fresnel in it) replaces factor * F(N_c.V) of the light the material under it sends,
// emission included (the specification's fresnel_coat). Twins in src/reference/clearcoat.rs.
#ifndef LIGHTSHOW_CLEARCOAT_GLSL
#define LIGHTSHOW_CLEARCOAT_GLSL

#include "pbr.glsl"

const float COAT_F0 = 0.04;

// Schlick's Fresnel from 0.04 at |N_c.V|. Twin: reference::clearcoat::coat_fresnel.
float coat_fresnel(vec3 n_coat, vec3 v) {
    float c = min(abs(dot(n_coat, v)), 1.0);
    return COAT_F0 + (1.0 - COAT_F0) * pow5(1.0 - c);
}

// The coat lobe's radiance towards v from light of `radiance` along l: visibility times GGX
// at alpha = roughness^2, times N_c.L. Twin: reference::clearcoat::coat_direct.
vec3 coat_direct(vec3 n_coat, vec3 v, vec3 l, vec3 radiance, float roughness) {
    float alpha = roughness * roughness;
    float n_dot_l = clamp(dot(n_coat, l), 0.0, 1.0);
    if (n_dot_l <= 0.0) {
        return vec3(0.0);
    }
    vec3 h = normalize(l + v);
    float n_dot_v = clamp(dot(n_coat, v), 0.0, 1.0);
    return radiance * (visibility_smith(n_dot_l, n_dot_v, alpha) * distribution_ggx(clamp(dot(n_coat, h), 0.0, 1.0), alpha) * n_dot_l);
}

#endif
