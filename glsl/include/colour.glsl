// Colour encodings. Twins in src/reference/colour.rs.
#ifndef LIGHTSHOW_COLOUR_GLSL
#define LIGHTSHOW_COLOUR_GLSL

// Linear to sRGB (IEC 61966-2-1), per channel.
vec3 srgb_encode(vec3 linear) {
    vec3 c = clamp(linear, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

// The chapter's intensity: 0.299 R + 0.587 G + 0.114 B. Twin: reference::colour::intensity.
float intensity(vec3 rgb) {
    return dot(rgb, vec3(0.299, 0.587, 0.114));
}

#endif
