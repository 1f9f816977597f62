// The mirror shaders' push constant. Twin: render::passes::mirror::MirrorDraw.
#ifndef LIGHTSHOW_MIRROR_DRAW_GLSL
#define LIGHTSHOW_MIRROR_DRAW_GLSL

layout(push_constant, std430) uniform MirrorDraw {
    uint view;      // index into the frame's views
    uint at_far;    // 1: at depth 1 (the depth reset)
    uint pad0;
    uint pad1;
    vec4 colour;    // linear reflectance, alpha 1
} mirror;

#endif
