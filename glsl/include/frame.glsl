// Per-frame uniforms shared by every mesh shader. Layout mirrors `render::FrameUniforms`.
#ifndef LIGHTSHOW_FRAME_GLSL
#define LIGHTSHOW_FRAME_GLSL

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;
    vec4 light_direction; // xyz: unit vector from the surface towards the light
    vec4 light_colour;    // rgb: diffuse intensity of the directional light
    vec4 ambient;         // rgb: ambient intensity
} frame;

// Per-draw values. Layout mirrors `render::DrawPushConstants`.
layout(push_constant, std430) uniform Draw {
    mat4 model;
    vec4 base_colour;
} draw;

#endif
