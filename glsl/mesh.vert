#version 460
// @variant perspective
// @variant affine: AFFINE_UV
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

layout(location = 0) out vec3 out_world_normal;
layout(location = 1) out vec2 out_uv;

void main() {
    // Inverse-transpose keeps normals perpendicular under non-uniform scale.
    mat3 normal_matrix = transpose(inverse(mat3(draw.model)));
    out_world_normal = normal_matrix * in_normal;
    gl_Position = frame.view_proj * draw.model * vec4(in_position, 1.0);
#ifdef AFFINE_UV
    // Affine mapping without `noperspective`: interpolate uv*w; the fragment multiplies by
    // gl_FragCoord.w. Twin: reference::raster::TexturedQuad::footprints (affine).
    out_uv = in_uv * gl_Position.w;
#else
    out_uv = in_uv;
#endif
}
