// Tone mapping operators of the display transform, applied to linear light before sRGB
// encoding. Twins in src/reference/tonemap.rs.
#ifndef LIGHTSHOW_TONEMAP_GLSL
#define LIGHTSHOW_TONEMAP_GLSL

const uint TONEMAP_NONE = 0u;
const uint TONEMAP_KHRONOS_NEUTRAL = 1u;
const uint TONEMAP_ACES = 2u;

// Khronos PBR Neutral (Khronos 3D Commerce, 2024): colours whose largest channel stays under
// 0.76 (after a small black offset) pass unchanged; brighter ones are compressed towards
// white and slightly desaturated.
vec3 tonemap_khronos_neutral(vec3 colour) {
    const float start_compression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(colour.r, min(colour.g, colour.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    colour -= offset;
    float peak = max(colour.r, max(colour.g, colour.b));
    if (peak < start_compression) {
        return colour;
    }
    const float d = 1.0 - start_compression;
    float new_peak = 1.0 - d * d / (peak + d - start_compression);
    colour *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(colour, vec3(new_peak), g);
}

// ACES filmic, Stephen Hill's fit: sRGB to the ACES working space, the RRT and ODT as one
// rational fit, and back.
vec3 tonemap_aces(vec3 colour) {
    const mat3 to_aces = mat3(0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823, 0.01566, 0.83777);
    const mat3 from_aces = mat3(1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276, -0.07367, -0.00605, 1.07602);
    vec3 v = to_aces * colour;
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.432951) + 0.238081;
    return from_aces * (a / b);
}

// The operator `op` (TONEMAP_*), then a clamp to 0..1.
vec3 tonemap(uint op, vec3 colour) {
    vec3 mapped = colour;
    if (op == TONEMAP_KHRONOS_NEUTRAL) {
        mapped = tonemap_khronos_neutral(colour);
    } else if (op == TONEMAP_ACES) {
        mapped = tonemap_aces(colour);
    }
    return clamp(mapped, 0.0, 1.0);
}

#endif
