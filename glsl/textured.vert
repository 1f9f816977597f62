#version 460
// @variant perspective
// @variant affine: AFFINE_UV
// @variant noperspective: NOPERSPECTIVE_UV
// A textured triangle given in clip space. Perspective-correct (the default `smooth`
// interpolation), or affine without `noperspective`: uv*w is interpolated perspective-
// correctly and the fragment multiplies it by gl_FragCoord.w (= 1/w interpolated linearly),
// leaving uv interpolated linearly in screen space on every driver.
layout(location = 0) in vec4 in_clip;
layout(location = 1) in vec2 in_uv;

#ifdef NOPERSPECTIVE_UV
// The driver's own affine interpolation, checked separately (see texture_noperspective).
layout(location = 0) noperspective out vec2 out_uv;
#else
layout(location = 0) out vec2 out_uv;
#endif

void main() {
#ifdef AFFINE_UV
    out_uv = in_uv * in_clip.w;
#else
    out_uv = in_uv;
#endif
    gl_Position = in_clip;
}
