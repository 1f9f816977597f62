#version 460
// @variant perspective
// @variant affine: AFFINE_UV
// @variant noperspective: NOPERSPECTIVE_UV
#ifdef NOPERSPECTIVE_UV
layout(location = 0) noperspective in vec2 in_uv;
#else
layout(location = 0) in vec2 in_uv;
#endif
layout(set = 0, binding = 0) uniform sampler2D base_texture;
layout(location = 0) out vec4 out_colour;

void main() {
#ifdef AFFINE_UV
    vec2 uv = in_uv * gl_FragCoord.w;
#else
    vec2 uv = in_uv;
#endif
    out_colour = texture(base_texture, uv);
}
