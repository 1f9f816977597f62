#version 460
// A mirror's colour: its reflectance (tint × (1 − absorption)), which the surface pipeline
// multiplies into the reflection under it and the opaque pipeline (the last level) writes.
// Stencil and depth passes write no colour.
#include "mirror_draw.glsl"

layout(location = 0) out vec4 out_colour;

void main() {
    out_colour = mirror.colour;
}
