//! Uploaded assets against the frame's state: a material edited between frames takes effect
//! through `SceneRenderer::update_materials` (the pixels follow its CPU twin), a frame whose
//! materials were edited without it is refused, and changes the upload fixed (textures, the
//! objects' meshes and materials until applied) are refused with what to do. Instances added,
//! removed or changed between frames take effect through `SceneRenderer::update_instances`,
//! and draw exactly as a renderer made for the new scene does.

mod one_device;

use glam::{Mat4, Vec3, Vec4};
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::reference::lighting::light_surface;
use lightshow::reference::tonemap::display_from_hdr;
use lightshow::render::{FramePlan, FrameSlot, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Camera, Light, LightKind, Material, Mesh, Object, Scene, ShadingModel, Tonemap};
use lightshow::{Error, StaleUpload};

const SIZE: u32 = 48;

/// A frame slot of `renderer` drawing into a SIZE² target.
fn slot(ctx: &GpuContext, renderer: &SceneRenderer) -> FrameSlot {
    renderer
        .new_slot(ctx, OffscreenTarget::new(ctx, SIZE, SIZE).unwrap())
        .unwrap()
}

/// `scene` drawn by a renderer made for it, through its camera.
fn fresh(ctx: &GpuContext, scene: &Scene) -> image::RgbaImage {
    let mut renderer = SceneRenderer::new(ctx, scene).unwrap();
    let mut slot = slot(ctx, &renderer);
    renderer
        .render(ctx, scene, &FramePlan::camera(), &mut slot)
        .unwrap()
        .0
}

/// A Phong floor filling the view, lit straight down, seen from straight above.
fn floor(material: Material) -> Scene {
    let camera = Camera {
        eye: Vec3::new(0.0, 3.0, 0.0),
        target: Vec3::ZERO,
        up: Vec3::NEG_Z,
        fov_y: 40f32.to_radians(),
        near: 0.1,
        far: 50.0,
        orthographic: None,
    };
    Scene {
        meshes: vec![Mesh::plane(40.0, 1.0)],
        materials: vec![material.clone(), material],
        objects: vec![Object {
            mesh: 0,
            material: 0,
            transform: Mat4::IDENTITY,
        }],
        lights: vec![Light {
            name: "sun".into(),
            colour: Vec3::ONE,
            kind: LightKind::Directional { direction: Vec3::Y },
            range: None,
        }],
        tonemap: Tonemap::None,
        ..Scene::with_camera(camera)
    }
}

/// What the twin says the floor's centre pixel is: the point under the eye, lit by the sun.
fn twin_centre(scene: &Scene) -> [u8; 4] {
    let m = &scene.materials[0];
    let lit = light_surface(
        &scene.lights,
        Vec3::ZERO,
        Vec3::Y,
        scene.camera.eye,
        m.shininess,
        false,
    );
    let c = m.base_colour.truncate() * lit.diffuse + m.specular * lit.specular;
    display_from_hdr(Tonemap::None, c.extend(1.0))
}

fn assert_near(got: [u8; 4], want: [u8; 4], what: &str) {
    let off = (0..3)
        .map(|c| (i32::from(got[c]) - i32::from(want[c])).abs())
        .max()
        .unwrap();
    // 2 codes, the lighting cases' tolerance: f32 on the GPU, one 8-bit rounding.
    assert!(off <= 2, "{what}: rendered {got:?}, the twin says {want:?}");
}

/// Runs `test` on a validated device, one test at a time, and fails on any validation
/// message once everything it made is dropped.
fn on_validated_device(test: impl FnOnce(&GpuContext)) {
    let _one_device = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    test(&ctx);
    drop(ctx);
    assert_eq!(
        canary.count(),
        0,
        "validation reported {} message(s)",
        canary.count()
    );
}

#[test]
fn materials_edited_between_frames() {
    on_validated_device(|ctx| {
        let mut scene = floor(Material::coloured(Vec4::new(0.8, 0.2, 0.1, 1.0)));
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let mut slot = slot(ctx, &renderer);
        let first = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut slot)
            .unwrap()
            .0;
        let centre = |image: &image::RgbaImage| image.get_pixel(SIZE / 2, SIZE / 2).0;
        assert_near(centre(&first), twin_centre(&scene), "before the edit");

        // Another colour and a highlight: refused until applied, then drawn as the twin says.
        scene.materials[0].name = "floor".into();
        scene.materials[0].base_colour = Vec4::new(0.1, 0.3, 0.7, 1.0);
        scene.materials[0].specular = Vec3::splat(0.25);
        scene.materials[0].shininess = 8.0;
        let refused = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut slot)
            .unwrap_err();
        assert!(
            matches!(&refused, Error::StaleUpload(StaleUpload::MaterialEdited { index: 0, name }) if name == "floor"),
            "{refused:?}"
        );
        let refused = refused.to_string();
        assert!(
            refused.contains("material 0 `floor`") && refused.contains("update_materials"),
            "{refused}"
        );
        assert_eq!(renderer.update_materials(ctx, &scene).unwrap(), 1);
        let second = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut slot)
            .unwrap()
            .0;
        assert_near(centre(&second), twin_centre(&scene), "after the edit");
        let changed = first
            .pixels()
            .zip(second.pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            changed,
            (SIZE * SIZE) as usize,
            "every pixel of the floor changes"
        );
        assert_eq!(
            renderer.update_materials(ctx, &scene).unwrap(),
            0,
            "nothing left to apply"
        );

        // What the upload fixed is refused, saying to make a new renderer.
        let mut unlit = scene.clone();
        unlit.materials[0].shading = ShadingModel::Unlit;
        let e = renderer.update_materials(ctx, &unlit).unwrap_err().to_string();
        assert!(
            e.contains("material 0 `floor`") && e.contains("make a new renderer"),
            "{e}"
        );
        let mut textured = scene.clone();
        textured.textures = vec![lightshow::scene::checker_texture(
            "checker",
            8,
            2,
            [255; 4],
            [0, 0, 0, 255],
        )];
        let e = renderer
            .render(ctx, &textured, &FramePlan::camera(), &mut slot)
            .unwrap_err()
            .to_string();
        assert!(e.contains("textures") && e.contains("make a new renderer"), "{e}");
        let mut moved = scene.clone();
        moved.objects[0].material = 1;
        let e = renderer
            .render(ctx, &moved, &FramePlan::camera(), &mut slot)
            .unwrap_err()
            .to_string();
        assert!(e.contains("object 0") && e.contains("update_instances"), "{e}");
        // The renderer still draws the applied state.
        assert!(
            renderer
                .render(ctx, &scene, &FramePlan::camera(), &mut slot)
                .unwrap()
                .0
                == second,
            "the applied state"
        );
    });
}

/// Instances added, moved to another material and removed between frames, applied with
/// `update_instances`: each frame equals, pixel for pixel, a renderer made afresh for that
/// scene, and each change is refused until applied.
#[test]
fn instances_added_and_removed_between_frames() {
    on_validated_device(|ctx| {
        let mut scene = floor(Material::coloured(Vec4::new(0.8, 0.2, 0.1, 1.0)));
        // A second material, and a small cube mesh the first frame does not draw.
        scene.materials[1] = Material::coloured(Vec4::new(0.1, 0.6, 0.9, 1.0));
        // And a flat-shaded one no object draws yet.
        scene.materials.push(Material {
            shading: ShadingModel::Flat,
            ..Material::coloured(Vec4::new(0.9, 0.8, 0.2, 1.0))
        });
        scene.meshes.push(Mesh::cube(1.0));
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let mut slot = slot(ctx, &renderer);
        let fresh = |scene: &Scene| fresh(ctx, scene);
        let floor_only = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut slot)
            .unwrap()
            .0;

        // Two cubes added: refused, then applied.
        let mut grown = scene.clone();
        for x in [-0.6, 0.6] {
            grown.objects.push(Object {
                mesh: 1,
                material: 1,
                transform: Mat4::from_translation(Vec3::new(x, 0.5, 0.0))
                    * Mat4::from_scale(Vec3::splat(0.5)),
            });
        }
        let refused = renderer
            .render(ctx, &grown, &FramePlan::camera(), &mut slot)
            .unwrap_err();
        // Typed, so that an engine can match on what to do.
        assert!(
            matches!(
                refused,
                Error::StaleUpload(StaleUpload::ObjectCount {
                    objects: 3,
                    uploaded: 1
                })
            ),
            "{refused:?}"
        );
        let refused = refused.to_string();
        assert!(
            refused.contains("3 objects") && refused.contains("update_instances"),
            "{refused}"
        );
        renderer.update_instances(ctx, &grown).unwrap();
        let with_cubes = renderer
            .render(ctx, &grown, &FramePlan::camera(), &mut slot)
            .unwrap()
            .0;
        assert!(
            with_cubes == fresh(&grown),
            "two cubes added: not as a fresh renderer draws them"
        );
        let covered = with_cubes
            .pixels()
            .zip(floor_only.pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert!(covered > 100, "the cubes cover only {covered} pixels");

        // One cube drawn with the floor's material instead.
        grown.objects[1].material = 0;
        renderer.update_instances(ctx, &grown).unwrap();
        assert!(
            renderer
                .render(ctx, &grown, &FramePlan::camera(), &mut slot)
                .unwrap()
                .0
                == fresh(&grown),
            "a cube given another material"
        );
        // The other cube flat-shaded: a faceted copy of a mesh no flat material drew before.
        grown.objects[2].material = 2;
        renderer.update_instances(ctx, &grown).unwrap();
        assert!(
            renderer
                .render(ctx, &grown, &FramePlan::camera(), &mut slot)
                .unwrap()
                .0
                == fresh(&grown),
            "a cube newly flat-shaded"
        );

        // Both removed: the first frame again.
        renderer.update_instances(ctx, &scene).unwrap();
        assert!(
            renderer
                .render(ctx, &scene, &FramePlan::camera(), &mut slot)
                .unwrap()
                .0
                == floor_only,
            "cubes removed: not the floor alone"
        );
        // Assets are not instances: a mesh more is refused.
        let mut more = scene.clone();
        more.meshes.push(Mesh::sphere(1.0, 8, 4));
        let e = renderer.update_instances(ctx, &more).unwrap_err();
        assert!(matches!(e, Error::StaleUpload(StaleUpload::AssetCount)), "{e:?}");
        assert!(e.to_string().contains("make a new renderer"), "{e}");
    });
}

/// The draw list batches by mesh as well as by material: objects given in the order floor,
/// cube, floor, cube (one material) are two instanced draws, before and after an update that
/// interleaves them again, and the frame still equals a fresh renderer's.
#[test]
fn interleaved_meshes_draw_as_one_instanced_draw_each() {
    on_validated_device(|ctx| {
        let mut scene = floor(Material::coloured(Vec4::new(0.8, 0.2, 0.1, 1.0)));
        scene.meshes.push(Mesh::cube(1.0));
        let at = |mesh: usize, x: f32| Object {
            mesh,
            material: 0,
            transform: Mat4::from_translation(Vec3::new(x, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.3)),
        };
        scene.objects = vec![at(0, -0.9), at(1, -0.3), at(0, 0.3), at(1, 0.9)];
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let mut slot = slot(ctx, &renderer);
        assert_eq!(
            renderer.scene_gpu().draw_calls(),
            2,
            "4 objects of 2 meshes and 1 material"
        );
        scene.objects.push(at(0, 1.5));
        scene.objects.push(at(1, -1.5));
        renderer.update_instances(ctx, &scene).unwrap();
        assert_eq!(
            renderer.scene_gpu().draw_calls(),
            2,
            "6 objects of 2 meshes and 1 material, after update_instances"
        );
        let (image, _) = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut slot)
            .unwrap();
        let fresh = fresh(ctx, &scene);
        assert!(
            image == fresh,
            "the batched frame differs from a fresh renderer's"
        );
    });
}

/// A frame plan whose view reaches past the target is refused before anything is drawn, as
/// a typed error that says which view, its viewport and the target's size.
#[test]
fn a_viewport_outside_the_target_is_refused_with_its_rectangle() {
    on_validated_device(|ctx| {
        let scene = floor(Material::coloured(Vec4::ONE));
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let mut slot = slot(ctx, &renderer);
        let inside = lightshow::render::View::in_viewport(
            &scene.camera,
            lightshow::render::Viewport {
                x: 0,
                y: 0,
                width: SIZE / 2,
                height: SIZE / 2,
            },
        );
        let outside = lightshow::render::View::in_viewport(
            &scene.camera,
            lightshow::render::Viewport {
                x: 30,
                y: 4,
                width: SIZE - 20,
                height: 8,
            },
        );
        let plan = lightshow::render::FramePlan::views(vec![inside, outside]);
        let e = renderer.render(ctx, &scene, &plan, &mut slot).unwrap_err();
        assert!(
            matches!(
                e,
                Error::ViewportOutsideTarget {
                    view: 1,
                    width: 28,
                    height: 8,
                    x: 30,
                    y: 4,
                    target_width: SIZE,
                    target_height: SIZE
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("view 1's viewport 28x8 at (30, 4)"), "{e}");
    });
}

/// A frame slot binds its renderer's buffers: another renderer refuses it, in every entry
/// point, saying how to make one of its own; its own renderer draws into it.
#[test]
fn a_frame_slot_of_another_renderer_is_refused() {
    on_validated_device(|ctx| {
        let scene = floor(Material::coloured(Vec4::new(0.8, 0.2, 0.1, 1.0)));
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let other = SceneRenderer::new(ctx, &scene).unwrap();
        let mut foreign = slot(ctx, &other);
        assert!(!renderer.owns(&foreign) && other.owns(&foreign));
        let e = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut foreign)
            .unwrap_err();
        assert!(matches!(e, Error::ForeignFrameSlot), "{e:?}");
        assert!(e.to_string().contains("SceneRenderer::new_slot"), "{e}");
        let e = renderer
            .prepare(ctx, &scene, &FramePlan::camera(), &mut foreign)
            .unwrap_err();
        assert!(matches!(e, Error::ForeignFrameSlot), "{e:?}");
        assert!(matches!(
            renderer.build_frame(ctx, &scene, &FramePlan::camera(), &foreign),
            Err(Error::ForeignFrameSlot)
        ));
        let mut own = slot(ctx, &renderer);
        let (image, _) = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut own)
            .unwrap();
        assert_near(
            image.get_pixel(SIZE / 2, SIZE / 2).0,
            twin_centre(&scene),
            "its own slot",
        );
        drop((foreign, own, renderer, other));
    });
}
