// Post-effect formulas. Twins in src/reference/post.rs.
#ifndef LIGHTSHOW_POST_GLSL
#define LIGHTSHOW_POST_GLSL

#include "colour.glsl"

// The chapter's intensity of linear light, alpha kept.
vec4 grayscale(vec4 c) {
    return vec4(vec3(intensity(c.rgb)), c.a);
}

// 1 - rgb, alpha kept.
vec4 invert(vec4 c) {
    return vec4(1.0 - c.rgb, c.a);
}

#endif
