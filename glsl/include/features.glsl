// Which of the material and deformation code a mesh pipeline compiles. Each constant is true in the generic
// pipeline, where every feature is decided from the material buffer at run time, and false in
// a pipeline specialised for materials without the feature, which then compiles none of its
// code: CPU drivers (lavapipe) run both sides of a uniform branch under a mask, so a material
// would otherwise pay for every feature any material has. A constant only ever guards code
// that, without the feature, changes nothing: code also guarded by the material's own field
// or the object's own counts, or (BASE_TEXTURE) a multiply by the white stand-in's texel,
// exactly 1; the vertex shader writes constants to the outputs that only such code reads. So
// a pipeline with more features than its material draws it exactly as one with fewer. Twins:
// render::mesh_pipelines::MaterialFeatures (ids 1-10, 18 and 19) and MeshFeatures (11, 12). The frame's
// own constants are declared where they are used: FOG, id 0, in mesh.frag, and the kinds of
// light, 13-17, in lighting.glsl.
#ifndef LIGHTSHOW_FEATURES_GLSL
#define LIGHTSHOW_FEATURES_GLSL

layout(constant_id = 1) const bool STAGES = true;
layout(constant_id = 2) const bool ALPHA_TEST = true;
layout(constant_id = 3) const bool NORMAL_MAP = true;
layout(constant_id = 4) const bool EMISSION_MAP = true;
layout(constant_id = 5) const bool GLOSS_MAP = true;
layout(constant_id = 6) const bool METALLIC_ROUGHNESS_MAP = true;
layout(constant_id = 7) const bool OCCLUSION_MAP = true;
layout(constant_id = 8) const bool ENVIRONMENT = true;
layout(constant_id = 9) const bool REFRACTION = true;
layout(constant_id = 10) const bool BASE_TEXTURE = true;
layout(constant_id = 11) const bool SKIN = true;
layout(constant_id = 12) const bool MORPH = true;
// After the kinds of light (13-17, lighting.glsl), which were there first.
layout(constant_id = 18) const bool SPECULAR_MAPS = true;
layout(constant_id = 19) const bool CLEARCOAT = true;

#endif
