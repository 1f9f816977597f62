//! The mesh pipelines: which shaders, specialization constants and blend state a draw needs
//! ([`MeshShaders`]), the material features a pipeline compiles ([`MaterialFeatures`]), and
//! making the pipelines a scene needs.

use std::collections::HashMap;

use super::interface;
use super::light_kinds::LightKinds;
use super::passes::post::HDR_FORMAT;
use crate::error::Result;
use crate::gpu::shaders::{mesh_frag, mesh_vert};
use crate::gpu::{
    BindingKind, ColourOutput, GpuContext, GraphicsPipeline, GraphicsPipelineDesc, PrimitiveTopology,
    VertexAttribute, VertexFormat,
};
use crate::scene::{AlphaMode, Material, Mesh, ShadingModel, TextureMapping, Topology};

/// Bytes per vertex: position (vec3), normal (vec3), uv (vec2), uv1 (vec2), tangent (vec4),
/// colour (vec4).
pub(crate) const VERTEX_STRIDE: u32 = 72;
const VERTEX_ATTRIBUTES: [VertexAttribute; 6] = [
    VertexAttribute {
        location: 0,
        format: VertexFormat::Float3,
        offset: 0,
    },
    VertexAttribute {
        location: 1,
        format: VertexFormat::Float3,
        offset: 12,
    },
    VertexAttribute {
        location: 2,
        format: VertexFormat::Float2,
        offset: 24,
    },
    VertexAttribute {
        location: 3,
        format: VertexFormat::Float2,
        offset: 32,
    },
    VertexAttribute {
        location: 4,
        format: VertexFormat::Float4,
        offset: 40,
    },
    VertexAttribute {
        location: 5,
        format: VertexFormat::Float4,
        offset: 56,
    },
];

/// Descriptor set 0 of the mesh pipelines (per frame): views, objects, materials, lights, fog,
/// the environment cube and the sphere map, skin vertices, morph deltas, joint matrices,
/// morph weights, the irradiance cube, the prefiltered cube and the BRDF table, then the
/// draw list (each draw's object), as the shaders declare them.
pub(crate) const FRAME_BINDINGS: [BindingKind; 15] = interface::mesh::Set0::<()>::KINDS;
/// Descriptor set 1 (per material): base texture, three stage textures, gloss, emission and
/// normal maps, the metallic-roughness and occlusion maps, the specular weight and colour maps,
/// the clear coat's factor, roughness and normal maps.
pub(crate) const MATERIAL_BINDINGS: [BindingKind; 14] = interface::mesh::Set1::<()>::KINDS;
const MESH_SETS: [&[BindingKind]; 2] = [&FRAME_BINDINGS, &MATERIAL_BINDINGS];

/// `constant_id` of `FOG` in `glsl/mesh.frag`.
const FOG_CONSTANT_ID: u32 = 0;

/// The parts of the mesh shaders' material code a pipeline compiles: specialization constants
/// 1 to 10, 18 and 19 of `glsl/include/features.glsl`, in field order. A feature left out is not
/// compiled
/// at all; one kept in still checks the material's own field, or multiplies by a missing base
/// texture's white stand-in, exactly 1 (the vertex shader writes constants to the outputs only
/// such code reads), so a pipeline with a feature draws a material without it exactly as one
/// without. [`ALL`](Self::ALL) is the generic pipeline,
/// which draws every material.
///
/// Why: CPU drivers (lavapipe) run both sides of a uniform branch under a mask, so one
/// pipeline for every material makes each pay for every feature any material has. Specialised,
/// NormalTangentTest's 1080p opaque pass takes a third less time on lavapipe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MaterialFeatures {
    /// Combiner stages after the base texture (`STAGES`).
    pub stages: bool,
    /// Alpha testing, glTF's MASK (`ALPHA_TEST`); without it the pipeline never discards.
    pub alpha_test: bool,
    /// A normal map (`NORMAL_MAP`).
    pub normal_map: bool,
    /// An emission map (`EMISSION_MAP`).
    pub emission_map: bool,
    /// A gloss map (`GLOSS_MAP`).
    pub gloss_map: bool,
    /// A metallic-roughness map (`METALLIC_ROUGHNESS_MAP`).
    pub metallic_roughness_map: bool,
    /// An occlusion map (`OCCLUSION_MAP`).
    pub occlusion_map: bool,
    /// Environment lookups: reflection or refraction (`ENVIRONMENT`).
    pub environment: bool,
    /// Refraction through the environment (`REFRACTION`; only read with `environment`).
    pub refraction: bool,
    /// A base-colour texture (`BASE_TEXTURE`); without one the material's colour is not
    /// multiplied by a white stand-in's texel, which is exact, but costs a lookup per pixel.
    pub base_texture: bool,
    /// Either map of `KHR_materials_specular` (`SPECULAR_MAPS`, constant 18: 11 to 17 were
    /// taken when it came).
    pub specular_maps: bool,
    /// A clear coat (`CLEARCOAT`, constant 19), with its maps.
    pub clearcoat: bool,
}

impl MaterialFeatures {
    /// Every feature: the generic pipeline.
    pub const ALL: Self = Self {
        stages: true,
        alpha_test: true,
        normal_map: true,
        emission_map: true,
        gloss_map: true,
        metallic_roughness_map: true,
        occlusion_map: true,
        environment: true,
        refraction: true,
        base_texture: true,
        specular_maps: true,
        clearcoat: true,
    };

    /// What `material` uses, decided as the material buffer decides it
    /// ([`GpuMaterial`](super::GpuMaterial)).
    pub fn of(material: &Material) -> Self {
        let environment = material.reflectivity > 0.0 || material.ior.is_some();
        Self {
            stages: !material.stages.is_empty(),
            alpha_test: matches!(material.alpha, AlphaMode::Mask(_)),
            normal_map: material.normal_map.is_some(),
            emission_map: material.emission_map.is_some(),
            gloss_map: material.gloss_map.is_some(),
            metallic_roughness_map: material.metallic_roughness_map.is_some(),
            occlusion_map: material.occlusion_map.is_some(),
            environment,
            refraction: environment && material.ior.is_some(),
            base_texture: material.base_texture.is_some(),
            specular_maps: material.dielectric_specular.weight_map.is_some()
                || material.dielectric_specular.colour_map.is_some(),
            clearcoat: material.clearcoat.factor > 0.0,
        }
    }

    /// Only the features `shading` reads: the normal map with per-pixel lighting (Phong,
    /// Blinn-Phong, PBR), the metallic-roughness and occlusion maps with PBR, the gloss map
    /// with the chapter's models that have a highlight (Gouraud, Phong, Blinn-Phong).
    /// Materials that differ only in a map
    /// their shading ignores then share a pipeline.
    pub fn read_by(self, shading: mesh_frag::Shading) -> Self {
        use mesh_frag::Shading;
        let per_pixel = matches!(shading, Shading::Phong | Shading::Blinn | Shading::Pbr);
        let pbr = shading == Shading::Pbr;
        Self {
            normal_map: self.normal_map && per_pixel,
            metallic_roughness_map: self.metallic_roughness_map && pbr,
            occlusion_map: self.occlusion_map && pbr,
            specular_maps: self.specular_maps && pbr,
            clearcoat: self.clearcoat && pbr,
            gloss_map: self.gloss_map
                && matches!(shading, Shading::Gouraud | Shading::Phong | Shading::Blinn),
            ..self
        }
    }

    /// The features as `(constant_id, value)` pairs.
    pub fn constants(self) -> [(u32, u32); 12] {
        [
            (1, self.stages),
            (2, self.alpha_test),
            (3, self.normal_map),
            (4, self.emission_map),
            (5, self.gloss_map),
            (6, self.metallic_roughness_map),
            (7, self.occlusion_map),
            (8, self.environment),
            (9, self.refraction),
            (10, self.base_texture),
            (18, self.specular_maps),
            (19, self.clearcoat),
        ]
        .map(|(id, on)| (id, u32::from(on)))
    }

    /// The names of the features it has, for pipeline names ("none" without any).
    fn describe(self) -> String {
        let names = [
            (self.stages, "stages"),
            (self.alpha_test, "alpha test"),
            (self.normal_map, "normal map"),
            (self.emission_map, "emission map"),
            (self.gloss_map, "gloss map"),
            (self.metallic_roughness_map, "metallic-roughness map"),
            (self.occlusion_map, "occlusion map"),
            (self.environment, "environment"),
            (self.refraction, "refraction"),
            (self.base_texture, "base texture"),
            (self.specular_maps, "specular maps"),
            (self.clearcoat, "clear coat"),
        ];
        names_joined(&names).unwrap_or_else(|| "none".into())
    }
}

/// The parts of the vertex shader's deformation code a pipeline compiles: specialization
/// constants 11 and 12 of `glsl/include/features.glsl`. As with [`MaterialFeatures`], one kept
/// in still checks the object's own counts, so a pipeline with a feature draws a mesh without
/// it exactly as one without; [`ALL`](Self::ALL) is the generic pipeline.
///
/// Why: lavapipe runs the vertex shader eight vertices at a time and pays for the skinning
/// and morphing loops' uniform branches even when no object has them (P4's grid of 10,000
/// quads: about a sixth of its frame). Vertex colours are not a feature: a mesh without them
/// has white ones, and lavapipe's perspective-correct interpolation of a constant 1 is not
/// always exactly 1, so leaving the multiply out would change some pixels' last bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshFeatures {
    /// Skinning by joint matrices (`SKIN`).
    pub skin: bool,
    /// Morph targets (`MORPH`).
    pub morph: bool,
}

impl MeshFeatures {
    /// Every feature: the generic pipeline.
    pub const ALL: Self = Self {
        skin: true,
        morph: true,
    };

    /// No feature: a mesh drawn without deformation.
    pub const NONE: Self = Self {
        skin: false,
        morph: false,
    };

    /// What `mesh` has: a skin, morph targets.
    pub fn of(mesh: &Mesh) -> Self {
        Self {
            skin: mesh.skin.is_some(),
            morph: !mesh.morph_targets.is_empty(),
        }
    }

    /// The features as `(constant_id, value)` pairs.
    pub fn constants(self) -> [(u32, u32); 2] {
        [(11, u32::from(self.skin)), (12, u32::from(self.morph))]
    }

    /// The names of the features it has, each after ", ", for pipeline names.
    fn describe(self) -> String {
        names_on(&[(self.skin, ", skin"), (self.morph, ", morph")]).concat()
    }
}

/// The names whose flag is set, joined by ", "; `None` when no flag is.
pub(super) fn names_joined(names: &[(bool, &str)]) -> Option<String> {
    let on = names_on(names);
    (!on.is_empty()).then(|| on.join(", "))
}

/// The names whose flag is set, in order.
fn names_on<'a>(names: &[(bool, &'a str)]) -> Vec<&'a str> {
    names
        .iter()
        .filter(|(on, _)| *on)
        .map(|(_, name)| *name)
        .collect()
}

/// How many mesh pipelines a scene's materials get.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MaterialPipelines {
    /// A pipeline per set of [`MaterialFeatures`] and [`MeshFeatures`] the objects use (and
    /// per shading model, mapping and blend state), for the [`LightKinds`] of the frame's
    /// lights: each compiles only the code its objects and lights need.
    #[default]
    Specialised,
    /// One pipeline per shading model, mapping and blend state, with every feature and kind
    /// of light decided at run time ([`MeshShaders::generic`]): fewer pipelines to build (a
    /// scene with many distinct materials on a cold shader cache), slower fragments on CPU
    /// drivers.
    Shared,
}

/// The shaders a material is drawn with: keys generated by `build.rs` from the shaders' axes,
/// the material and mesh features compiled in, whether the fragment shader is specialised
/// with fog, and the kinds of light both handle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshShaders {
    /// The vertex shader's variant.
    pub vertex: mesh_vert::Key,
    /// The fragment shader's variant.
    pub fragment: mesh_frag::Key,
    /// What its mesh's indices make.
    pub topology: PrimitiveTopology,
    /// Blended over what lies behind (glTF's BLEND): drawn after the opaque surfaces.
    pub blend: bool,
    /// The material code both shaders compile.
    pub features: MaterialFeatures,
    /// The deformation code the vertex shader compiles.
    pub mesh_features: MeshFeatures,
    /// The fragment shader's `FOG` specialization constant. Fog's modes, parameters and
    /// volumes are frame data; only whether a draw is fogged at all is compiled in, because
    /// CPU drivers (lavapipe) run both sides of a uniform branch under a mask, so a fogless
    /// frame would pay for the fog code (8% of the showcase's opaque pass, measured).
    pub fog: bool,
    /// The kinds of light its lighting code handles: the frame's, like fog.
    pub lights: LightKinds,
}

impl MeshShaders {
    /// The same shaders, fogged or not.
    pub fn with_fog(self, fog: bool) -> Self {
        Self { fog, ..self }
    }

    /// The same shaders handling the kinds of light `lights`.
    pub fn with_lights(self, lights: LightKinds) -> Self {
        Self { lights, ..self }
    }

    /// The same shaders compiling `features`.
    pub fn with_features(self, features: MaterialFeatures) -> Self {
        Self { features, ..self }
    }

    /// The same shaders with every material and mesh feature and every kind of light decided
    /// at run time: the generic pipeline for their shading model, mapping and blend state.
    pub fn generic(self) -> Self {
        Self {
            features: MaterialFeatures::ALL,
            mesh_features: MeshFeatures::ALL,
            lights: LightKinds::ALL,
            ..self
        }
    }

    /// Cheaper shaders for the same material: per-pixel shading (Phong, Blinn-Phong) becomes
    /// per-vertex (Gouraud), which reads no normal map; the rest stay.
    pub fn cheaper(self) -> Self {
        use mesh_frag::Shading;
        match self.fragment.shading {
            Shading::Phong | Shading::Blinn => Self {
                vertex: mesh_vert::Key {
                    lighting: mesh_vert::Lighting::PerVertex,
                    ..self.vertex
                },
                fragment: mesh_frag::Key {
                    shading: Shading::Gouraud,
                    ..self.fragment
                },
                features: self.features.read_by(Shading::Gouraud),
                ..self
            },
            _ => self,
        }
    }

    /// The variants for `material` drawing `mesh` (unfogged, for every kind of light,
    /// compiling the material's and the mesh's features; flat materials draw a faceted copy,
    /// which has no deformation); `clip_planes` when the device writes clip distances.
    pub fn of(material: &Material, mesh: &Mesh, clip_planes: bool) -> Self {
        use mesh_frag::Shading;
        use mesh_vert::Lighting;
        let (lighting, shading) = match material.shading {
            ShadingModel::Unlit => (Lighting::PerPixel, Shading::Unlit),
            ShadingModel::Flat => (Lighting::PerFace, Shading::Flat),
            ShadingModel::Gouraud => (Lighting::PerVertex, Shading::Gouraud),
            ShadingModel::Phong => (Lighting::PerPixel, Shading::Phong),
            ShadingModel::BlinnPhong => (Lighting::PerPixel, Shading::Blinn),
            ShadingModel::Pbr => (Lighting::PerPixel, Shading::Pbr),
        };
        let affine = material.mapping == TextureMapping::Affine;
        Self {
            vertex: mesh_vert::Key {
                lighting,
                mapping: if affine {
                    mesh_vert::Mapping::Affine
                } else {
                    mesh_vert::Mapping::Perspective
                },
                clip: if clip_planes {
                    mesh_vert::Clip::Plane
                } else {
                    mesh_vert::Clip::None
                },
            },
            fragment: mesh_frag::Key {
                shading,
                mapping: if affine {
                    mesh_frag::Mapping::Affine
                } else {
                    mesh_frag::Mapping::Perspective
                },
            },
            topology: match mesh.topology {
                Topology::Triangles => PrimitiveTopology::Triangles,
                Topology::Lines => PrimitiveTopology::Lines,
                Topology::Points => PrimitiveTopology::Points,
            },
            blend: material.alpha == AlphaMode::Blend,
            features: MaterialFeatures::of(material).read_by(shading),
            mesh_features: if material.shading == ShadingModel::Flat {
                MeshFeatures::NONE
            } else {
                MeshFeatures::of(mesh)
            },
            fog: false,
            lights: LightKinds::ALL,
        }
    }
}

/// Makes the pipelines of `wanted` that `pipelines` lacks, one after another. (Made on
/// several threads at once, they gained nothing on lavapipe, which compiles at the first
/// draw. A SIGSEGV once blamed on those threads was the validation layer's race between
/// devices, see `tests/one_device/mod.rs`.) On failure, the first error; the pipelines made
/// are kept.
pub(crate) fn make_pipelines(
    ctx: &GpuContext,
    pipelines: &mut HashMap<MeshShaders, GraphicsPipeline>,
    wanted: impl IntoIterator<Item = MeshShaders>,
) -> Result<()> {
    for shaders in wanted {
        if let std::collections::hash_map::Entry::Vacant(slot) = pipelines.entry(shaders) {
            slot.insert(mesh_pipeline(ctx, shaders)?);
        }
    }
    Ok(())
}

/// A mesh pipeline for `shaders`, drawing into the HDR target with depth and stencil.
fn mesh_pipeline(ctx: &GpuContext, shaders: MeshShaders) -> Result<GraphicsPipeline> {
    let mut constants = vec![(FOG_CONSTANT_ID, u32::from(shaders.fog))];
    constants.extend(shaders.features.constants());
    constants.extend(shaders.mesh_features.constants());
    constants.extend(shaders.lights.constants());
    GraphicsPipeline::new(
        ctx,
        &GraphicsPipelineDesc {
            name: &format!(
                "mesh {:?} {:?} {:?}{}{} (features: {}{}; {})",
                shaders.vertex,
                shaders.fragment,
                shaders.topology,
                if shaders.blend { " blended" } else { "" },
                if shaders.fog { " fogged" } else { "" },
                shaders.features.describe(),
                shaders.mesh_features.describe(),
                shaders.lights.describe()
            ),
            vertex: shaders.vertex.shader(),
            fragment: shaders.fragment.shader(),
            vertex_stride: VERTEX_STRIDE,
            attributes: &VERTEX_ATTRIBUTES,
            sets: &MESH_SETS,
            push_constant_size: super::layouts::DrawIndices::SIZE,
            colour_format: HDR_FORMAT,
            depth_stencil: true,
            constants: &constants,
            colour_output: if shaders.blend {
                ColourOutput::AlphaBlend
            } else {
                ColourOutput::Write
            },
            topology: shaders.topology,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_device_requirement_counts_the_frame_set() {
        let storage = FRAME_BINDINGS
            .iter()
            .filter(|&&b| b == BindingKind::StorageBuffer)
            .count();
        assert_eq!(storage as u32, crate::gpu::STORAGE_BUFFERS_PER_STAGE);
    }

    #[test]
    fn pipelines_binding_the_frame_set_declare_it_as_the_mesh_shaders_do() {
        // The background and mirror pipelines bind the mesh pipelines' frame set (set 0) and
        // are made with its layout: each binding their shaders declare must be that binding.
        let frame = interface::mesh::SET0_BINDINGS;
        for (program, declared) in [
            ("background", &interface::background::SET0_BINDINGS[..]),
            ("mirror", &interface::mirror::SET0_BINDINGS[..]),
        ] {
            for binding in declared {
                assert!(
                    frame.contains(binding),
                    "{program} declares set 0 binding {binding:?}, not the mesh frame set's"
                );
            }
        }
        assert_eq!(FRAME_BINDINGS.len(), frame.len());
    }

    #[test]
    fn the_constants_are_their_ids_in_field_order() {
        let only_normal_map = MaterialFeatures {
            normal_map: true,
            ..MaterialFeatures::of(&Material::coloured(glam::Vec4::ONE))
        };
        let constants = only_normal_map.constants();
        assert_eq!(
            constants.map(|(id, _)| id),
            [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 19]
        );
        assert_eq!(constants.map(|(_, on)| on), [0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(MaterialFeatures::ALL.constants().map(|(_, on)| on), [1; 12]);
        let morphed = MeshFeatures {
            skin: false,
            morph: true,
        };
        assert_eq!(morphed.constants(), [(11, 0), (12, 1)]);
        assert_eq!(MeshFeatures::ALL.constants(), [(11, 1), (12, 1)]);
        assert_eq!(MeshFeatures::ALL.describe(), ", skin, morph");
    }

    #[test]
    fn features_follow_the_material() {
        let plain = Material::coloured(glam::Vec4::ONE);
        assert_eq!(MaterialFeatures::of(&plain).describe(), "none");
        let glass = Material {
            ior: Some(1.5),
            ..plain.clone()
        };
        let features = MaterialFeatures::of(&glass);
        assert!(features.environment && features.refraction);
        let chrome = Material {
            reflectivity: 0.5,
            ..plain.clone()
        };
        let features = MaterialFeatures::of(&chrome);
        assert!(features.environment && !features.refraction);
        let masked = Material {
            alpha: AlphaMode::Mask(0.5),
            ..plain
        };
        assert_eq!(MaterialFeatures::of(&masked).describe(), "alpha test");
        assert_eq!(
            MaterialFeatures::of(&Material::textured(0)).describe(),
            "base texture"
        );
    }

    #[test]
    fn maps_a_shading_model_ignores_are_left_out() {
        use mesh_frag::Shading;
        let mapped = MaterialFeatures {
            normal_map: true,
            gloss_map: true,
            metallic_roughness_map: true,
            occlusion_map: true,
            ..MaterialFeatures::of(&Material::coloured(glam::Vec4::ONE))
        };
        assert_eq!(mapped.read_by(Shading::Phong).describe(), "normal map, gloss map");
        assert_eq!(mapped.read_by(Shading::Gouraud).describe(), "gloss map");
        assert_eq!(mapped.read_by(Shading::Unlit).describe(), "none");
        assert_eq!(
            mapped.read_by(Shading::Pbr).describe(),
            "normal map, metallic-roughness map, occlusion map"
        );
        let phong = MeshShaders::of(
            &Material {
                normal_map: Some(0),
                shading: ShadingModel::Phong,
                ..Material::coloured(glam::Vec4::ONE)
            },
            &Mesh::plane(1.0, 1.0),
            false,
        );
        assert!(phong.features.normal_map && !phong.cheaper().features.normal_map);
    }

    #[test]
    fn mesh_features_follow_the_mesh_and_flat_materials_drop_them() {
        let mut mesh = Mesh::plane(1.0, 1.0);
        mesh.morph_targets = vec![crate::scene::MorphTarget::default()];
        let plain = Material::coloured(glam::Vec4::ONE);
        assert_eq!(
            MeshShaders::of(&plain, &mesh, false).mesh_features,
            MeshFeatures {
                skin: false,
                morph: true
            }
        );
        // Flat materials draw a faceted copy of the mesh, which has no deformation data.
        let flat = Material {
            shading: ShadingModel::Flat,
            ..plain
        };
        assert_eq!(
            MeshShaders::of(&flat, &mesh, false).mesh_features,
            MeshFeatures::NONE
        );
        assert_eq!(
            MeshShaders::of(&flat, &mesh, false).generic().mesh_features,
            MeshFeatures::ALL
        );
    }
}
