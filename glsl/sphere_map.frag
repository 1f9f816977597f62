#version 460
// A classic sphere map made from the environment cube: each texel holds the cube along the
// direction a mirrored sphere seen from +Z reflects there (the viewer looking down -Z),
// plus, optionally, the chapter's baked specular highlight: colour * max(r . l, 0)^m.
// Outside the disc, black. Twin: reference::environment::sphere_map_direction.
#include "environment.glsl"

layout(set = 0, binding = 0) uniform samplerCube environment;
layout(push_constant, std430) uniform SphereMap {
    vec4 highlight_direction; // xyz towards the light, w: exponent
    vec4 highlight_colour;    // rgb, a: 1 when there is a highlight
    float side;
} sphere;
layout(location = 0) out vec4 out_colour;

void main() {
    vec2 uv = gl_FragCoord.xy / sphere.side;
    vec3 r = sphere_map_direction(uv);
    if (r == vec3(0.0)) {
        out_colour = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    vec3 c = textureLod(environment, r, 0.0).rgb;
    if (sphere.highlight_colour.a > 0.0) {
        float s = max(dot(r, normalize(sphere.highlight_direction.xyz)), 0.0);
        c += sphere.highlight_colour.rgb * (s > 0.0 ? pow(s, sphere.highlight_direction.w) : 0.0);
    }
    out_colour = vec4(c, 1.0);
}
