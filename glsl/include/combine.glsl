// The chapter's texture combiners, applied to the colour so far (c) with a stage's texel (t).
// Twin: reference::combine::combine.
#ifndef LIGHTSHOW_COMBINE_GLSL
#define LIGHTSHOW_COMBINE_GLSL

const int COMBINE_MODULATE = 0;
const int COMBINE_DECAL = 1;
const int COMBINE_ADD = 2;
const int COMBINE_REPLACE = 3;

vec4 combine(int op, vec4 c, vec4 t) {
    if (op == COMBINE_MODULATE) {
        return c * t;
    } else if (op == COMBINE_DECAL) {
        return vec4((1.0 - t.a) * c.rgb + t.a * t.rgb, c.a);
    } else if (op == COMBINE_ADD) {
        return vec4(c.rgb + t.rgb, c.a);
    }
    return t;
}

#endif
