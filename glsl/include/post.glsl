// Post-effect formulas. Twins in src/reference/post.rs.
#ifndef LIGHTSHOW_POST_GLSL
#define LIGHTSHOW_POST_GLSL

// Rec. 601 luma of the stored values, alpha kept.
vec4 grayscale(vec4 c) {
    float y = dot(c.rgb, vec3(0.299, 0.587, 0.114));
    return vec4(vec3(y), c.a);
}

// 1 - rgb, alpha kept.
vec4 invert(vec4 c) {
    return vec4(1.0 - c.rgb, c.a);
}

#endif
