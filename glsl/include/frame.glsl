// Per-frame uniforms shared by every mesh shader. Layout mirrors `render::FrameUniforms`.
#ifndef LIGHTSHOW_FRAME_GLSL
#define LIGHTSHOW_FRAME_GLSL

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;
    vec4 eye;      // xyz: camera position (world)
    uvec4 counts;  // x: number of lights
} frame;

// Per-draw values. Layout mirrors `render::DrawPushConstants`.
layout(push_constant, std430) uniform Draw {
    mat4 model;
    vec4 base_colour;
    vec4 specular; // rgb: specular colour, a: exponent m
    ivec4 stages;  // x: stage count | 256 with a gloss map | 512 with an emission map;
                   // y, z, w: stage 0..2 as op | uv_set << 4
    vec4 emission; // rgb: emitted colour (times the emission map); a: 1 with a normal map
} draw;

#endif
