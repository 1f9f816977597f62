#version 460
// @axis lighting: per_pixel per_vertex per_face
// @axis mapping: perspective affine
// @axis clip: plane none
// Mesh vertices: world position and normal from the object, clip position from the view.
// Lighting per vertex (Gouraud) or per face (flat: only the provoking vertex's counts, and
// the renderer draws flat materials from a faceted mesh, so its normal is the face's) happens
// here; per pixel, in mesh.frag. `clip: plane` writes the view's clip plane as a clip
// distance (devices without shaderClipDistance get `none`).
#include "frame.glsl"
#include "draw.glsl"
#include "lighting.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec2 in_uv1;
layout(location = 4) in vec4 in_tangent;

#ifdef LIGHTING_PER_FACE
#define LIGHT_INTERPOLATION flat
#else
#define LIGHT_INTERPOLATION
#endif
layout(location = 0) out vec3 out_world_normal;
layout(location = 1) out vec2 out_uv;
layout(location = 2) out vec3 out_world_position;
layout(location = 3) LIGHT_INTERPOLATION out vec3 out_diffuse;
layout(location = 4) LIGHT_INTERPOLATION out vec3 out_specular;
layout(location = 5) out vec2 out_uv1;
layout(location = 6) out vec4 out_world_tangent;
// From the eye to the vertex (world), for environment lookups: a varying, so the fragment's
// derivatives of the directions made from it are exact in every invocation of a quad.
layout(location = 7) out vec3 out_view_vector;
// η1/η2 entering the material from air (0: it does not refract), and the view's rotation
// (world to view, for sphere-map lookups), flat: from the vertex stage, where storage
// reads are never masked.
layout(location = 8) flat out float out_eta;
layout(location = 9) flat out mat3 out_view_rotation;

#ifdef CLIP_PLANE
out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[1];
};
#endif

void main() {
    View view = views[draw.view];
    Object object = objects[draw.object];
    vec4 world = object.model * vec4(in_position, 1.0);
    out_world_position = world.xyz;
    out_world_normal = mat3(object.normal_matrix) * in_normal;
    out_world_tangent = vec4(mat3(object.model) * in_tangent.xyz, in_tangent.w);
    gl_Position = view.view_proj * world;
    out_view_vector = world.xyz - view.eye;
    float ior = materials[draw.material].ior;
    out_eta = ior > 0.0 ? 1.0 / ior : 0.0;
    out_view_rotation = mat3(view.view);
#ifdef CLIP_PLANE
    gl_ClipDistance[0] = view.clip_enabled != 0u ? dot(view.clip_plane.xyz, world.xyz) + view.clip_plane.w : 1.0;
#endif
#ifdef MAPPING_AFFINE
    // Affine mapping without `noperspective`: interpolate uv*w; the fragment multiplies by
    // gl_FragCoord.w. Twin: reference::raster::TexturedQuad::footprints (affine).
    out_uv = in_uv * gl_Position.w;
    out_uv1 = in_uv1 * gl_Position.w;
#else
    out_uv = in_uv;
    out_uv1 = in_uv1;
#endif
#if defined(LIGHTING_PER_VERTEX) || defined(LIGHTING_PER_FACE)
    float m = materials[draw.material].shininess;
    light_surface(view.eye, world.xyz, normalize(out_world_normal), m, false, out_diffuse, out_specular);
#else
    out_diffuse = vec3(0.0);
    out_specular = vec3(0.0);
#endif
}
