// Lighting formulas. Each has a CPU twin in src/reference/lighting.rs.
#ifndef LIGHTSHOW_LIGHTING_GLSL
#define LIGHTSHOW_LIGHTING_GLSL

// Lambert diffuse with an ambient term: albedo * (ambient + light * max(N.L, 0)).
// Twin: reference::lighting::lambert.
vec3 lambert(vec3 albedo, vec3 normal, vec3 to_light, vec3 light_colour, vec3 ambient) {
    float n_dot_l = max(dot(normal, to_light), 0.0);
    return albedo * (ambient + light_colour * n_dot_l);
}

#endif
