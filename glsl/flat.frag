#version 460
// One colour per draw, from push constants.
layout(push_constant, std430) uniform Flat {
    vec4 colour;
} flat_draw;

layout(location = 0) out vec4 out_colour;

void main() {
    out_colour = flat_draw.colour;
}
