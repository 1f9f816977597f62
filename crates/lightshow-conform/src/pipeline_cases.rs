//! Pipelines specialised by material and mesh features and by the frame's kinds of light draw
//! what the generic pipeline draws: the showcase (its lights are of every kind but the
//! exponent spot), with objects added so that every feature is used by some material or mesh
//! and left out by others, and its reflections shaded per vertex (the cheaper pipelines),
//! uploaded with an exponent spot besides (so the frame makes its lights' pipelines),
//! rendered once with a pipeline per feature set and once with one shared pipeline per
//! shading model.

use glam::{Mat4, Quat, Vec3, Vec4};

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::render::{
    FramePlan, LightKinds, MaterialFeatures, MaterialPipelines, MeshFeatures, OffscreenTarget, SceneRenderer,
    UploadOptions,
};
use lightshow::scene::{
    AlphaMode, Attenuation, Deformation, EnvironmentLookup, Light, LightKind, Material, Mesh, MeshSkin,
    MorphTarget, Object, Scene, ShadingModel, SphereMap, SpotFalloff, Texture, TextureEncoding,
    TextureMapping,
};

/// The target's size in pixels.
const SIZE: (u32, u32) = (320, 180);

/// A texture whose texels run from dark to light across and down, in each channel
/// differently: a metallic-roughness or occlusion map that varies over an object.
fn ramp(name: &str, encoding: TextureEncoding) -> Texture {
    let image = image::RgbaImage::from_fn(64, 64, |x, y| {
        image::Rgba([(x * 4) as u8, (64 + y * 3) as u8, (255 - x * 3) as u8, 255])
    });
    Texture::rgba8(name, image, encoding)
}

/// A checker of opaque and clear squares, for alpha testing.
fn holes() -> Texture {
    let image = image::RgbaImage::from_fn(64, 64, |x, y| {
        let clear = (x / 8 + y / 8) % 2 == 0;
        image::Rgba([230, 200, 90, if clear { 20 } else { 255 }])
    });
    Texture::rgba8("holes", image, TextureEncoding::Srgb)
}

/// The showcase with two PBR spheres (metallic-roughness, occlusion, normal and emission
/// maps; metallic-roughness alone), a gloss-mapped cube without a normal map, an
/// affine-mapped panel, an alpha-tested panel and a sphere-mapped chrome ball in front of its
/// cubes, and three meshes of their own: a cube with vertex colours, a panel skinned to two
/// joints (one bends its far edge up) and a sphere with a morph target (it bulges); its
/// reflections are shaded per vertex.
pub(super) fn feature_scene() -> Scene {
    let mut scene = lightshow::showcase::default_scene();
    scene.reflections.cheap_shading = true;
    if let Some(environment) = &mut scene.environment {
        environment.sphere_map = Some(SphereMap {
            size: 64,
            highlight: None,
        });
    }
    let texture = |scene: &mut Scene, t: Texture| {
        scene.textures.push(t);
        scene.textures.len() - 1
    };
    let metallic_roughness = texture(
        &mut scene,
        ramp("metallic-roughness ramp", TextureEncoding::Linear),
    );
    let occlusion = texture(&mut scene, ramp("occlusion ramp", TextureEncoding::Linear));
    let holes = texture(&mut scene, holes());
    // The showcase's bump map (the brick wall's) and neon glow.
    let (normal_map, gloss, glow) = (3, 4, 5);
    let material = |scene: &mut Scene, m: Material| {
        scene.materials.push(m);
        scene.materials.len() - 1
    };
    let pbr = material(
        &mut scene,
        Material {
            name: "feature pbr".into(),
            shading: ShadingModel::Pbr,
            metallic: 0.8,
            roughness: 0.6,
            metallic_roughness_map: Some(metallic_roughness),
            occlusion_map: Some(occlusion),
            occlusion_strength: 1.0,
            normal_map: Some(normal_map),
            emission: Vec3::new(0.3, 0.1, 0.0),
            emission_map: Some(glow),
            ..Material::coloured(Vec4::new(0.9, 0.6, 0.4, 1.0))
        },
    );
    // The same maps in other combinations, so that one feature's code cannot stand in for
    // another's: metallic-roughness without occlusion.
    let rough = material(
        &mut scene,
        Material {
            name: "feature pbr, metallic-roughness only".into(),
            shading: ShadingModel::Pbr,
            metallic: 1.0,
            roughness: 1.0,
            metallic_roughness_map: Some(metallic_roughness),
            ..Material::coloured(Vec4::new(0.7, 0.8, 0.9, 1.0))
        },
    );
    let glossy = material(
        &mut scene,
        Material {
            name: "feature gloss only".into(),
            gloss_map: Some(gloss),
            specular: Vec3::splat(0.8),
            shininess: 20.0,
            ..Material::textured(1)
        },
    );
    let affine = material(
        &mut scene,
        Material {
            name: "feature affine".into(),
            mapping: TextureMapping::Affine,
            ..Material::textured(1)
        },
    );
    let masked = material(
        &mut scene,
        Material {
            name: "feature mask".into(),
            alpha: AlphaMode::Mask(0.5),
            double_sided: true,
            ..Material::textured(holes)
        },
    );
    let sphere_chrome = material(
        &mut scene,
        Material {
            name: "feature sphere map".into(),
            reflectivity: 0.8,
            environment_lookup: EnvironmentLookup::Sphere,
            ..Material::coloured(Vec4::new(0.3, 0.3, 0.3, 1.0))
        },
    );
    let (cube, plane, sphere) = (1, 2, 3);
    let place =
        |scale: Vec3, rotation: Quat, at: Vec3| Mat4::from_scale_rotation_translation(scale, rotation, at);
    scene.objects.extend([
        Object {
            mesh: sphere,
            material: pbr,
            transform: place(
                Vec3::splat(0.5),
                Quat::from_rotation_y(0.5),
                Vec3::new(0.2, 0.5, 2.6),
            ),
        },
        Object {
            mesh: sphere,
            material: rough,
            transform: place(
                Vec3::splat(0.4),
                Quat::from_rotation_y(1.0),
                Vec3::new(-0.9, 0.4, 2.4),
            ),
        },
        Object {
            mesh: cube,
            material: glossy,
            transform: place(
                Vec3::splat(0.4),
                Quat::from_rotation_y(0.3),
                Vec3::new(1.2, 0.2, 2.9),
            ),
        },
        Object {
            mesh: plane,
            material: affine,
            transform: place(
                Vec3::new(1.2, 1.0, 0.8),
                Quat::from_rotation_x(1.2),
                Vec3::new(-1.3, 0.5, 3.6),
            ),
        },
        Object {
            mesh: plane,
            material: masked,
            transform: place(
                Vec3::new(1.4, 1.0, 1.0),
                Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                Vec3::new(-2.0, 0.8, 3.2),
            ),
        },
        Object {
            mesh: sphere,
            material: sphere_chrome,
            transform: place(Vec3::splat(0.45), Quat::IDENTITY, Vec3::new(2.4, 0.45, 3.4)),
        },
    ]);
    deformed_objects(&mut scene);
    scene
}

/// Adds a cube with vertex colours, a skinned panel and a morphed sphere, each with a mesh of
/// its own, and the panel's and sphere's deformations.
fn deformed_objects(scene: &mut Scene) {
    let mut coloured = Mesh::cube(0.35);
    coloured.colours = Some(
        coloured
            .vertices
            .iter()
            .map(|v| (v.position / 0.35 + 0.5).extend(1.0))
            .collect(),
    );
    let mut skinned = Mesh::plane(0.8, 1.0);
    // The far edge (z < 0) follows joint 1, the near one joint 0.
    skinned.skin = Some(MeshSkin {
        joints: vec![[0, 1, 0, 0, 0, 0, 0, 0]; 4],
        weights: skinned
            .vertices
            .iter()
            .map(|v| {
                let far = if v.position.z < 0.0 { 0.9 } else { 0.1 };
                [1.0 - far, far, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            })
            .collect(),
    });
    let mut morphed = Mesh::sphere(0.3, 16, 8);
    morphed.morph_targets = vec![MorphTarget {
        positions: morphed
            .vertices
            .iter()
            .map(|v| Vec3::new(v.position.x, 0.0, 0.0))
            .collect(),
        normals: morphed.vertices.iter().map(|v| v.normal * 0.2).collect(),
        tangents: Vec::new(),
    }];
    let material = scene.materials.len();
    scene.materials.push(Material {
        name: "feature deformed".into(),
        shading: ShadingModel::Phong,
        specular: Vec3::splat(0.5),
        shininess: 30.0,
        ..Material::coloured(Vec4::new(0.5, 0.7, 0.6, 1.0))
    });
    let first_mesh = scene.meshes.len();
    scene.meshes.extend([coloured, skinned, morphed]);
    let first_object = scene.objects.len();
    for (i, at) in [
        Vec3::new(0.9, 0.3, 3.6),
        Vec3::new(4.1, 0.1, 2.0),
        Vec3::new(3.3, 0.4, 3.3),
    ]
    .into_iter()
    .enumerate()
    {
        scene.objects.push(Object {
            mesh: first_mesh + i,
            material,
            transform: Mat4::from_rotation_translation(Quat::from_rotation_y(0.4), at),
        });
    }
    scene.deformations.extend([
        Deformation {
            object: first_object + 1,
            joint_matrices: vec![
                Mat4::IDENTITY,
                Mat4::from_rotation_translation(Quat::from_rotation_x(0.6), Vec3::new(0.0, 0.2, 0.0)),
            ],
            morph_weights: Vec::new(),
        },
        Deformation {
            object: first_object + 2,
            joint_matrices: Vec::new(),
            morph_weights: vec![0.7],
        },
    ]);
}

/// For each material and mesh feature, how many of `scene`'s objects have it and how many
/// lack it.
fn feature_use(scene: &Scene) -> Vec<(&'static str, usize, usize)> {
    let drawn: Vec<(MaterialFeatures, MeshFeatures)> = scene
        .objects
        .iter()
        .map(|o| {
            (
                MaterialFeatures::of(&scene.materials[o.material]),
                MeshFeatures::of(&scene.meshes[o.mesh]),
            )
        })
        .collect();
    let count = |name, has: fn(&(MaterialFeatures, MeshFeatures)) -> bool| {
        let with = drawn.iter().filter(|d| has(d)).count();
        (name, with, drawn.len() - with)
    };
    vec![
        count("stages", |(f, _)| f.stages),
        count("alpha test", |(f, _)| f.alpha_test),
        count("normal map", |(f, _)| f.normal_map),
        count("emission map", |(f, _)| f.emission_map),
        count("gloss map", |(f, _)| f.gloss_map),
        count("metallic-roughness map", |(f, _)| f.metallic_roughness_map),
        count("occlusion map", |(f, _)| f.occlusion_map),
        count("environment", |(f, _)| f.environment),
        count("refraction", |(f, _)| f.refraction),
        count("base texture", |(f, _)| f.base_texture),
        count("skin", |(_, m)| m.skin),
        count("morph", |(_, m)| m.morph),
    ]
}

pub(super) fn specialised_pipelines(ctx: &GpuContext) -> Result<CaseOutput> {
    let scene = feature_scene();
    // Uploaded with an exponent spot besides, so the pipelines made at upload handle every
    // kind of light and the frame, which has the showcase's kinds only, must make its own.
    let mut uploaded = scene.clone();
    uploaded.lights.push(Light {
        name: "exponent spot".into(),
        colour: Vec3::splat(0.5),
        kind: LightKind::Spot {
            position: Vec3::new(0.0, 5.0, 0.0),
            direction: Vec3::NEG_Y,
            falloff: SpotFalloff::Exponent(4.0),
            attenuation: Attenuation::NONE,
        },
        range: None,
    });
    // The image, its HDR pixels, the mesh pipelines, and those specialised by kinds of light.
    let render = |material_pipelines| -> Result<(image::RgbaImage, Vec<[f32; 4]>, usize, usize)> {
        let options = UploadOptions {
            max_anisotropy: 1.0,
            material_pipelines,
        };
        let mut renderer = SceneRenderer::with_options(ctx, &uploaded, &options)?;
        let mut slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, SIZE.0, SIZE.1)?)?;
        let (image, _) = renderer.render(ctx, &scene, &FramePlan::camera(), &mut slot)?;
        let hdr = slot
            .target()
            .hdr_pixels()
            .expect("the target reads its HDR image back");
        let pipelines = renderer.scene_gpu().pipeline_keys();
        let count = pipelines.len();
        let by_light_kinds = pipelines.filter(|k| k.lights != LightKinds::ALL).count();
        Ok((image, hdr, count, by_light_kinds))
    };
    let (generic, generic_hdr, shared_pipelines, shared_by_light_kinds) = render(MaterialPipelines::Shared)?;
    let (specialised, specialised_hdr, specialised_pipelines, specialised_by_light_kinds) =
        render(MaterialPipelines::Specialised)?;
    let bits = |p: &[f32; 4]| p.map(f32::to_bits);
    let hdr_differing = generic_hdr
        .iter()
        .zip(&specialised_hdr)
        .filter(|(a, b)| bits(a) != bits(b))
        .count();
    let uses = feature_use(&scene);
    let least_used = uses
        .iter()
        .map(|&(_, with, without)| with.min(without))
        .min()
        .unwrap_or(0);
    let kinds_left_out = LightKinds::of(&scene.lights)
        .constants()
        .iter()
        .filter(|&&(_, on)| on == 0)
        .count();
    let mut out = CaseOutput::images(generic, specialised, Tolerance::EXACT);
    out.checks.extend([
        Check::equals("hdr_pixels_differing", hdr_differing as f64, 0.0),
        Check::at_least("objects_with_and_without_each_feature", least_used as f64, 1.0),
        Check::at_least("light_kinds_left_out", kinds_left_out as f64, 1.0),
        Check::at_least(
            "specialised_pipelines_by_light_kinds",
            specialised_by_light_kinds as f64,
            1.0,
        ),
        Check::equals(
            "shared_pipelines_by_light_kinds",
            shared_by_light_kinds as f64,
            0.0,
        ),
        Check::at_least(
            "specialised_pipelines_over_shared",
            specialised_pipelines as f64 - shared_pipelines as f64,
            1.0,
        ),
    ]);
    out.notes.push(format!(
        "{specialised_pipelines} specialised mesh pipelines against {shared_pipelines} shared; objects with / without each feature: {}",
        uses.iter()
            .map(|(name, with, without)| format!("{name} {with}/{without}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_feature_is_used_and_left_out() {
        for (name, with, without) in feature_use(&feature_scene()) {
            assert!(with > 0 && without > 0, "{name}: {with} with, {without} without");
        }
    }
}
