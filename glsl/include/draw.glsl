// The mesh shaders' push constant: which object, material and view a draw uses.
// Twin: render::layouts::DrawIndices.
#ifndef LIGHTSHOW_DRAW_GLSL
#define LIGHTSHOW_DRAW_GLSL

layout(push_constant, std430) uniform Draw {
    uint object;
    uint material;
    uint view;
} draw;

#endif
