// The mesh shaders' push constant: which material and view a draw uses. The object comes
// from the draw list (draw_objects[gl_InstanceIndex]; a draw's firstInstance is its first
// place in the list), so the objects of one mesh and material are one instanced draw.
// Twin: render::layouts::DrawIndices.
#ifndef LIGHTSHOW_DRAW_GLSL
#define LIGHTSHOW_DRAW_GLSL

layout(push_constant, std430) uniform Draw {
    uint material;
    uint view;
} draw;

#endif
