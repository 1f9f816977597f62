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

// One placed object. Twin: render::layouts::GpuObject.
struct Object {
    mat4 model;
    mat4 normal_matrix; // inverse transpose of the model matrix's upper 3x3
};

// One material, named fields only. Twin: render::layouts::GpuMaterial. Alpha and the PBR
// factors are reserved, with defaults, for glTF. (Mirrors carry their tint and absorption
// themselves: they are not materials.)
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
    uint alpha_mode;        // 0 opaque, 1 mask, 2 blend (reserved: glTF)
    float alpha_cutoff;     // (reserved: glTF)
    float metallic;         // (reserved: glTF PBR)
    float roughness;        // (reserved: glTF PBR)
    float ior;              // index of refraction; 0: it does not refract
    float reflectivity;     // how much of the environment it reflects, 0..1
    uint environment_lookup; // ENVIRONMENT_NONE, _CUBE, _SPHERE
    float environment_blur; // mip level bias of environment lookups
    uint pad0;
    uint pad1;
};

layout(set = 0, binding = 0, std430) readonly buffer Views {
    View views[];
};
layout(set = 0, binding = 1, std430) readonly buffer Objects {
    Object objects[];
};
layout(set = 0, binding = 2, std430) readonly buffer Materials {
    Material materials[];
};
// Bindings 3 (lights) and 4 (fog) are declared by lighting.glsl and fog.glsl.
// The environment: an HDR cube, and the classic sphere map made from it.
layout(set = 0, binding = 5) uniform samplerCube environment;
layout(set = 0, binding = 6) uniform sampler2D sphere_map;

#endif
