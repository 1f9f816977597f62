#version 460
// @variant grayscale: POST_GRAYSCALE
// @variant invert: POST_INVERT
// Full-screen post effects on linear HDR light, before the output transform; each reads
// exactly the texel under the fragment. Twins: reference::post.
#include "post.glsl"

layout(set = 0, binding = 0) uniform sampler2D source;
layout(location = 0) out vec4 out_colour;

void main() {
    vec4 colour = texelFetch(source, ivec2(gl_FragCoord.xy), 0);
#if defined(POST_GRAYSCALE)
    out_colour = grayscale(colour);
#elif defined(POST_INVERT)
    out_colour = invert(colour);
#endif
}
