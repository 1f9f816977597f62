#version 460
// The display transform, the frame's one output pass: linear HDR light, tone mapped by the
// scene's operator, clamped, sRGB-encoded into the 8-bit target. Twin:
// reference::tonemap::display.
#include "colour.glsl"
#include "tonemap.glsl"

layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(push_constant, std430) uniform Output {
    uint tonemap;        // TONEMAP_*
    uint straight_alpha; // 1: the HDR colour is premultiplied; divide by alpha first
} output_transform;
layout(location = 0) out vec4 out_colour;

void main() {
    vec4 linear = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0);
    float alpha = clamp(linear.a, 0.0, 1.0);
    vec3 colour = linear.rgb;
    if (output_transform.straight_alpha != 0u) {
        colour = alpha > 0.0 ? colour / alpha : vec3(0.0);
    }
    out_colour = vec4(srgb_encode(tonemap(output_transform.tonemap, colour)), alpha);
}
