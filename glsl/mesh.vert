#version 460
// @axis lighting: per_pixel per_vertex per_face
// @axis mapping: perspective affine
// @axis clip: plane none
// Mesh vertices: morphed (the frame's weights times the mesh's deltas) and skinned (the
// frame's joint matrices, up to eight weighted joints) in object space, then world position
// and normal from the object and clip position from the view. Lighting per vertex (Gouraud)
// or per face (flat: only the provoking vertex's counts, and the renderer draws flat
// materials from a faceted mesh, so its normal is the face's) happens here; per pixel, in
// mesh.frag. The material's texture transforms are applied here too: they are affine, so
// interpolating their results is exact. `clip: plane` writes the view's clip plane as a clip
// distance (devices without shaderClipDistance get `none`). Outputs only features the
// pipeline compiles read (features.glsl) are written as constants otherwise.
#include "frame.glsl"
#include "features.glsl"
#include "draw.glsl"
#include "lighting.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec2 in_uv1;
layout(location = 4) in vec4 in_tangent;
layout(location = 5) in vec4 in_colour;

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
// The transformed coordinates of the base, metallic-roughness, normal, occlusion and
// emission maps, two to a slot.
layout(location = 12) out vec4 out_map_uv0;
layout(location = 13) out vec4 out_map_uv1;
layout(location = 14) out vec2 out_map_uv2;
layout(location = 15) out vec4 out_colour;

#ifdef CLIP_PLANE
out gl_PerVertex {
    vec4 gl_Position;
    float gl_PointSize;
    float gl_ClipDistance[1];
};
#endif

// A texture transform applied to the UV set it names.
vec2 transformed(UvTransform t) {
    return uv_transform_point(t, in_uv, in_uv1);
}

void main() {
    View view = views[draw.view];
    Object object = objects[draw_objects[gl_InstanceIndex]];
    Material material = materials[draw.material];

    vec3 position = in_position;
    vec3 normal = in_normal;
    vec3 tangent = in_tangent.xyz;
    uint morph_count = MORPH ? object.morph_count : 0u;
    for (uint t = 0u; t < morph_count; ++t) {
        float w = morph_weights[object.weight_first + t];
        MorphDelta d = morph_deltas[object.morph_first + t * object.morph_vertices + uint(gl_VertexIndex)];
        position += w * d.position.xyz;
        normal += w * d.normal.xyz;
        tangent += w * d.tangent.xyz;
    }
    mat4 skin = mat4(1.0);
    if (SKIN && object.joint_count > 0u) {
        SkinVertex s = skin_vertices[object.skin_first + uint(gl_VertexIndex)];
        skin = mat4(0.0);
        for (int k = 0; k < 8; ++k) {
            float w = k < 4 ? s.weights0[k] : s.weights1[k - 4];
            if (w > 0.0) {
                uint joint = (s.joints[k / 2] >> (16u * uint(k % 2))) & 0xffffu;
                skin += w * joint_matrices[object.joint_first + min(joint, object.joint_count - 1u)];
            }
        }
    }

    vec4 world = object.model * (skin * vec4(position, 1.0));
    out_world_position = world.xyz;
    out_world_normal = mat3(object.normal_matrix) * (mat3(skin) * normal);
    out_world_tangent = NORMAL_MAP || CLEARCOAT ? vec4(mat3(object.model) * (mat3(skin) * tangent), in_tangent.w) : vec4(0.0);
    gl_Position = view.view_proj * world;
    // Read only when the mesh is points (glTF's POINTS: one pixel each).
    gl_PointSize = 1.0;
    out_view_vector = world.xyz - view.eye;
    out_eta = REFRACTION && material.ior > 0.0 ? 1.0 / material.ior : 0.0;
    out_view_rotation = ENVIRONMENT ? mat3(view.view) : mat3(1.0);
    out_colour = in_colour;
#ifdef CLIP_PLANE
    gl_ClipDistance[0] = view.clip_enabled != 0u ? dot(view.clip_plane.xyz, world.xyz) + view.clip_plane.w : 1.0;
#endif
    vec2 unused = vec2(0.0);
    vec4 maps0 = vec4(
        BASE_TEXTURE ? transformed(material.base_uv) : unused,
        METALLIC_ROUGHNESS_MAP ? transformed(material.metallic_roughness_uv) : unused);
    vec4 maps1 = vec4(
        NORMAL_MAP ? transformed(material.normal_uv) : unused,
        OCCLUSION_MAP ? transformed(material.occlusion_uv) : unused);
    vec2 maps2 = EMISSION_MAP ? transformed(material.emission_uv) : unused;
    // uv and uv1 themselves are read by the combiner stages, the gloss map, and the specular
    // and clear coat maps (whose transforms the fragment shader applies) only.
    vec2 uv = STAGES || GLOSS_MAP || SPECULAR_MAPS || CLEARCOAT ? in_uv : unused;
    vec2 uv1 = STAGES || SPECULAR_MAPS || CLEARCOAT ? in_uv1 : unused;
#ifdef MAPPING_AFFINE
    // Affine mapping without `noperspective`: interpolate uv*w; the fragment multiplies by
    // gl_FragCoord.w. Twin: reference::raster::TexturedQuad::footprints (affine).
    float w = gl_Position.w;
    out_uv = uv * w;
    out_uv1 = uv1 * w;
    out_map_uv0 = maps0 * w;
    out_map_uv1 = maps1 * w;
    out_map_uv2 = maps2 * w;
#else
    out_uv = uv;
    out_uv1 = uv1;
    out_map_uv0 = maps0;
    out_map_uv1 = maps1;
    out_map_uv2 = maps2;
#endif
#if defined(LIGHTING_PER_VERTEX) || defined(LIGHTING_PER_FACE)
    light_surface(view.eye, world.xyz, normalize(out_world_normal), material.shininess, false, out_diffuse, out_specular);
#else
    out_diffuse = vec3(0.0);
    out_specular = vec3(0.0);
#endif
}
