#version 460
// The environment cube along each pixel's ray, unfiltered by distance (it lies at infinity):
// the HDR colour, tone-mapped and encoded later with everything else.
#include "frame.glsl"

layout(location = 0) in vec3 ray;
layout(location = 0) out vec4 colour;

void main() {
    colour = vec4(textureLod(environment, normalize(ray), 0.0).rgb, 1.0);
}
