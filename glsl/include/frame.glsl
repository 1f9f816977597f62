// The per-frame data every mesh shader reads (descriptor set 0), and the per-draw indices.
// Layouts mirror `render::layouts` (std430); each block's twin is named there.
#ifndef LIGHTSHOW_FRAME_GLSL
#define LIGHTSHOW_FRAME_GLSL

// One view: a camera, and an optional world-space clip plane (points with
// dot(plane.xyz, p) + plane.w < 0 are clipped). Twin: render::layouts::GpuView.
struct View {
    mat4 view_proj;
    mat4 view;
    vec3 eye;
    uint clip_enabled;
    vec4 clip_plane;
};

// One placed object, and where its deformation lies. Twin: render::layouts::GpuObject.
struct Object {
    mat4 model;
    mat4 normal_matrix;   // inverse transpose of the model matrix's upper 3x3
    uint joint_first;     // first of its joint matrices in the frame's joint buffer
    uint joint_count;     // 0: not skinned
    uint skin_first;      // its mesh's first vertex in the scene's skin buffer
    uint morph_count;     // morph targets (0: none)
    uint morph_first;     // its mesh's first delta in the scene's morph buffer
    uint morph_vertices;  // vertices per target: deltas lie [target][vertex]
    uint weight_first;    // first of its morph weights in the frame's weight buffer
    uint pad;
};

// A texture transform (KHR_texture_transform): uv' = (dot(row0.xy, uv) + row0.z,
// dot(row1.xy, uv) + row1.z) on the UV set uint(row0.w).
struct UvTransform {
    vec4 row0;
    vec4 row1;
};

// The transformed coordinate of a point on UV set 0 (`uv`) or 1 (`uv1`), as the transform
// picks. Twin: scene::UvTransform::apply.
vec2 uv_transform_point(UvTransform t, vec2 uv, vec2 uv1) {
    vec2 p = uint(t.row0.w) == 1u ? uv1 : uv;
    return vec2(dot(t.row0.xy, p) + t.row0.z, dot(t.row1.xy, p) + t.row1.z);
}

// The same for a derivative of the coordinate (no offset).
vec2 uv_transform_vector(UvTransform t, vec2 d_uv, vec2 d_uv1) {
    vec2 d = uint(t.row0.w) == 1u ? d_uv1 : d_uv;
    return vec2(dot(t.row0.xy, d), dot(t.row1.xy, d));
}

// One material, named fields only. Twin: render::layouts::GpuMaterial. (Mirrors carry their
// tint and absorption themselves: they are not materials.)
struct Material {
    vec4 base_colour;       // linear RGBA
    vec3 specular;          // specular colour
    float shininess;        // exponent m
    vec3 emission;          // emitted colour (times the emission map)
    uint stage_count;       // texture stages after the base texture
    uint stage_op[3];       // COMBINE_* of each stage
    uint stage_uv_set[3];   // 0: uv, 1: uv1
    uint gloss_mapped;      // 1: the gloss map scales the highlight
    uint emission_mapped;   // 1: the emission map scales the emission
    uint normal_mapped;     // 1: the normal map perturbs the normal
    uint fogged;            // 1: fog applies
    uint alpha_mode;        // ALPHA_OPAQUE, _MASK, _BLEND
    float alpha_cutoff;     // MASK: fragments below it are discarded
    float metallic;         // PBR metalness (times the map's blue)
    float roughness;        // PBR perceptual roughness (times the map's green)
    float ior;              // index of refraction; 0: it does not refract
    float reflectivity;     // how much of the environment it reflects, 0..1
    uint environment_lookup; // ENVIRONMENT_NONE, _CUBE, _SPHERE
    float environment_blur; // mip level bias of environment lookups
    uint metallic_roughness_mapped; // 1: the metallic-roughness map applies
    uint occlusion_mapped;  // 1: the occlusion map applies
    float occlusion_strength;
    float normal_scale;     // scales the normal map's x and y
    uint double_sided;      // 1: back faces are drawn, lit from their side
    float dielectric_f0;    // PBR: the dielectric part's F0 (KHR_materials_ior; 0.04 for 1.5)
    vec3 specular_colour;   // PBR: the dielectric F0's tint (KHR_materials_specular's colour)
    float specular_weight;  // PBR: the dielectric lobe's strength (its specularFactor)
    uint specular_weight_mapped; // 1: the specular map's alpha scales specular_weight
    uint specular_colour_mapped; // 1: the specular colour map's RGB scales specular_colour
    uint specular_pad[2];
    float clearcoat_factor;      // PBR: the clear coat's factor (0: no coat)
    float clearcoat_roughness;   // PBR: its perceptual roughness
    float clearcoat_normal_scale; // scales its normal map's x and y
    uint clearcoat_factor_mapped; // 1: the coat map's red scales clearcoat_factor
    uint clearcoat_roughness_mapped; // 1: the coat roughness map's green scales clearcoat_roughness
    uint clearcoat_normal_mapped; // 1: the coat has a normal map of its own
    uint clearcoat_pad[2];
    UvTransform base_uv;
    UvTransform metallic_roughness_uv;
    UvTransform normal_uv;
    UvTransform occlusion_uv;
    UvTransform emission_uv;
    UvTransform specular_uv;
    UvTransform specular_colour_uv;
    UvTransform clearcoat_uv;
    UvTransform clearcoat_roughness_uv;
    UvTransform clearcoat_normal_uv;
};

const uint ALPHA_OPAQUE = 0u;
const uint ALPHA_MASK = 1u;
const uint ALPHA_BLEND = 2u;

layout(set = 0, binding = 0, std430) readonly buffer Views {
    View views[];
};
layout(set = 0, binding = 1, std430) readonly buffer Objects {
    Object objects[];
};
// The object of each draw, in the renderer's draw order: instance i draws draw_objects[i].
layout(set = 0, binding = 14, std430) readonly buffer DrawObjects {
    uint draw_objects[];
};
layout(set = 0, binding = 2, std430) readonly buffer Materials {
    Material materials[];
};
// Bindings 3 (lights) and 4 (fog) are declared by lighting.glsl and fog.glsl.
// The environment: an HDR cube, and the classic sphere map made from it.
layout(set = 0, binding = 5) uniform samplerCube environment;
layout(set = 0, binding = 6) uniform sampler2D sphere_map;

// Skinning and morphing: per-vertex joints and weights and per-target deltas of the scene's
// meshes, and this frame's joint matrices and morph weights.
struct SkinVertex {
    uvec4 joints;   // eight u16 joint indices, two per word, low half first
    vec4 weights0;
    vec4 weights1;
};
struct MorphDelta {
    vec4 position;
    vec4 normal;
    vec4 tangent;
};
layout(set = 0, binding = 7, std430) readonly buffer Skins {
    SkinVertex skin_vertices[];
};
layout(set = 0, binding = 8, std430) readonly buffer Morphs {
    MorphDelta morph_deltas[];
};
layout(set = 0, binding = 9, std430) readonly buffer Joints {
    mat4 joint_matrices[];
};
layout(set = 0, binding = 10, std430) readonly buffer Weights {
    float morph_weights[];
};

// Image-based lighting: the irradiance cube, the prefiltered specular cube (roughness
// level / (levels - 1) in each mip) and the BRDF table (n.v across, roughness down).
layout(set = 0, binding = 11) uniform samplerCube irradiance_map;
layout(set = 0, binding = 12) uniform samplerCube prefiltered_map;
layout(set = 0, binding = 13) uniform sampler2D brdf_table;

#endif
