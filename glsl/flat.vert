#version 460
// Positions already in clip space (w = 1), for analytic raster tests.
layout(location = 0) in vec3 in_position;

void main() {
    gl_Position = vec4(in_position, 1.0);
}
