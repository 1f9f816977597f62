#version 460
// The environment drawn as the background: one triangle covering the view at depth 1 (the
// far plane), each corner carrying the world-space ray through it, from the near plane's
// point to the far plane's (so orthographic and reflected views get their rays too).
// Twin: the environment_background case's rays, from the camera alone.
#include "frame.glsl"
#include "draw.glsl"

layout(location = 0) out vec3 ray;

void main() {
    vec2 corner = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2) * 2.0 - 1.0;
    mat4 to_world = inverse(views[draw.view].view_proj);
    vec4 near = to_world * vec4(corner, 0.0, 1.0);
    vec4 far = to_world * vec4(corner, 1.0, 1.0);
    ray = far.xyz / far.w - near.xyz / near.w;
    gl_Position = vec4(corner, 1.0, 1.0);
}
