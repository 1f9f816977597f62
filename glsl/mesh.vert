#version 460
// @variant perspective
// @variant affine: AFFINE_UV
// @variant gouraud: SHADING_GOURAUD
// @variant flat: SHADING_FLAT
#include "frame.glsl"
#include "lighting.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec2 in_uv1;
layout(location = 4) in vec4 in_tangent;

layout(location = 0) out vec3 out_world_normal;
layout(location = 1) out vec2 out_uv;
layout(location = 2) out vec3 out_world_position;
#ifdef SHADING_FLAT
// Flat shading: the fragment shader takes the provoking (first) vertex's lighting.
#define LIGHT_INTERPOLATION flat
#else
#define LIGHT_INTERPOLATION
#endif
layout(location = 3) LIGHT_INTERPOLATION out vec3 out_diffuse;
layout(location = 4) LIGHT_INTERPOLATION out vec3 out_specular;
layout(location = 5) out vec2 out_uv1;
layout(location = 6) out vec4 out_world_tangent;

void main() {
    // Inverse-transpose keeps normals perpendicular under non-uniform scale.
    mat3 normal_matrix = transpose(inverse(mat3(draw.model)));
    out_world_normal = normal_matrix * in_normal;
    out_world_tangent = vec4(mat3(draw.model) * in_tangent.xyz, in_tangent.w);
    vec4 world = draw.model * vec4(in_position, 1.0);
    out_world_position = world.xyz;
    gl_Position = frame.view_proj * world;
#ifdef AFFINE_UV
    // Affine mapping without `noperspective`: interpolate uv*w; the fragment multiplies by
    // gl_FragCoord.w. Twin: reference::raster::TexturedQuad::footprints (affine).
    out_uv = in_uv * gl_Position.w;
    out_uv1 = in_uv1 * gl_Position.w;
#else
    out_uv = in_uv;
    out_uv1 = in_uv1;
#endif
#if defined(SHADING_GOURAUD) || defined(SHADING_FLAT)
    // Gouraud: the lighting itself is what gets interpolated. Flat: the same per vertex, but
    // only the provoking vertex's counts; its normal is the face normal (faceted mesh).
    light_surface(world.xyz, normalize(out_world_normal), draw.specular.a, false, out_diffuse, out_specular);
#else
    out_diffuse = vec3(0.0);
    out_specular = vec3(0.0);
#endif
}
