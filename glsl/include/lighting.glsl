// The chapter's light sources and lighting models. Each formula has a CPU twin in
// src/reference/lighting.rs.
#ifndef LIGHTSHOW_LIGHTING_GLSL
#define LIGHTSHOW_LIGHTING_GLSL

const uint LIGHT_AMBIENT = 0u;
const uint LIGHT_DIRECTIONAL = 1u;
const uint LIGHT_POINT = 2u;
const uint LIGHT_SPOT_EXPONENT = 3u;
const uint LIGHT_SPOT_CONE = 4u;

// The kinds of light the pipeline handles (render::light_kinds::LightKinds; the frame's lights
// decide them). Each is true in the generic pipeline and false where the frame has no light of
// the kind, whose code is then not compiled: CPU drivers (lavapipe) run both sides of a
// uniform branch under a mask. A constant only guards code that lights of its kind alone
// reach, so a pipeline with more kinds lights exactly as one with fewer.
layout(constant_id = 13) const bool AMBIENT_LIGHTS = true;
layout(constant_id = 14) const bool DIRECTIONAL_LIGHTS = true;
layout(constant_id = 15) const bool POINT_LIGHTS = true;
layout(constant_id = 16) const bool SPOT_EXPONENT_LIGHTS = true;
layout(constant_id = 17) const bool SPOT_CONE_LIGHTS = true;

// Layout mirrors `render::GpuLight` (std430, 80 bytes).
struct Light {
    vec4 position_kind; // xyz: position; w: kind
    vec4 direction;     // xyz: towards the light (directional) or the spot axis; w: spot exponent
    vec4 colour;        // rgb
    vec4 attenuation;   // xyz: a, b, c of 1 / (a + b d + c d^2)
    vec4 cone;          // x: cos(inner), y: cos(outer), z: glTF range (0: none)
};

// The scene's lights (descriptor set 0). Twin: render::layouts::GpuLight.
layout(set = 0, binding = 3, std430) readonly buffer Lights {
    uint light_count;
    Light lights[];
};

// 1 / (a + b d + c d^2). Twin: Attenuation::at.
float attenuation(vec3 abc, float d) {
    return 1.0 / (abc.x + abc.y * d + abc.z * d * d);
}

// The chapter's spot: max(axis . (v - p) / |v - p|, 0)^p, and 0 behind the spot whatever p
// (GLSL leaves pow(0, 0) undefined). Twin: reference::lighting::spot_exponent.
float spot_exponent(vec3 axis, vec3 light_to_point, float p) {
    float c = dot(axis, light_to_point);
    return c > 0.0 ? pow(c, p) : 0.0;
}

// A highlight term s^m, and 0 where s <= 0 (past the reflection) whatever m.
// Twin: reference::lighting::highlight.
float highlight(float s, float m) {
    return s > 0.0 ? pow(s, m) : 0.0;
}

// glTF's cone: t = clamp((cos - cos_outer) / (cos_inner - cos_outer), 0, 1), then t^2.
// Twin: reference::lighting::spot_cone.
float spot_cone(vec3 axis, vec3 light_to_point, float cos_inner, float cos_outer) {
    float t = clamp((dot(axis, light_to_point) - cos_outer) / (cos_inner - cos_outer), 0.0, 1.0);
    return t * t;
}

// glTF's range window: clamp(1 - (d/range)^4, 0, 1)^2, and 1 without a range.
// Twin: reference::lighting::range_window.
float range_window(float d, float range) {
    if (range <= 0.0) {
        return 1.0;
    }
    float r = d / range;
    float w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    return w * w;
}

// The light `light` brings to point p: the unit direction l towards it and its colour times
// the attenuation, spot and range falloffs. False for an ambient light (whose colour is in
// `radiance`: it has no direction). Twin: reference::lighting::light_arriving.
bool light_arriving(Light light, vec3 p, out vec3 l, out vec3 radiance) {
    uint kind = uint(light.position_kind.w);
    if (AMBIENT_LIGHTS && kind == LIGHT_AMBIENT) {
        l = vec3(0.0);
        radiance = light.colour.rgb;
        return false;
    }
    float intensity = 1.0;
    bool positional_lights = POINT_LIGHTS || SPOT_EXPONENT_LIGHTS || SPOT_CONE_LIGHTS;
    if (!positional_lights || (DIRECTIONAL_LIGHTS && kind == LIGHT_DIRECTIONAL)) {
        l = normalize(light.direction.xyz);
    } else {
        vec3 to_light = light.position_kind.xyz - p;
        float d = length(to_light);
        l = to_light / d;
        intensity = attenuation(light.attenuation.xyz, d) * range_window(d, light.cone.z);
        if (SPOT_EXPONENT_LIGHTS && kind == LIGHT_SPOT_EXPONENT) {
            intensity *= spot_exponent(normalize(light.direction.xyz), -l, light.direction.w);
        } else if (SPOT_CONE_LIGHTS && kind == LIGHT_SPOT_CONE) {
            intensity *= spot_cone(normalize(light.direction.xyz), -l, light.cone.x, light.cone.y);
        }
    }
    radiance = light.colour.rgb * intensity;
    return true;
}

// Diffuse and specular light reaching point p with unit normal n, seen from `eye`; Lambert
// diffuse, specular from the reflection vector (or Blinn's half vector) with exponent m.
// Twin: reference::lighting::light_surface.
void light_surface(vec3 eye, vec3 p, vec3 n, float m, bool blinn, out vec3 diffuse, out vec3 specular) {
    diffuse = vec3(0.0);
    specular = vec3(0.0);
    vec3 v = normalize(eye - p);
    for (uint i = 0u; i < light_count; ++i) {
        vec3 l;
        vec3 c;
        if (!light_arriving(lights[i], p, l, c)) {
            diffuse += c;
            continue;
        }
        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0) {
            continue;
        }
        diffuse += c * n_dot_l;
        float s = blinn ? dot(n, normalize(l + v)) : dot(reflect(-l, n), v);
        specular += c * highlight(s, m);
    }
}

#endif
