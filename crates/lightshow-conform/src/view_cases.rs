//! Views and the output transform: several views of one scene in one frame, a render into
//! every face of a cube image, a flipped winding drawn through a stencil mask with the same
//! pipeline, the display transform against its twin, and a texel's round trip through the
//! linear working space.
//!
//! The frames here are built from the pass functions of [`lightshow::render::passes`] by hand,
//! as an engine would compose its own.

use glam::{Mat4, Vec3, Vec4};
use image::RgbaImage;

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::Result;
use crate::camera_frame::camera_frame;
use lightshow::gpu::{Format, GpuContext, ImageDesc, ImageDimension, ImageUsage, Readback, StencilState};
use lightshow::graph::{FrameGraph, GraphCache, ImageNode, ImageSize, TransientImageDesc};
use lightshow::reference::tonemap::display;
use lightshow::render::passes::opaque::{OpaqueTargets, SceneInputs, TargetLoad, add_opaque_pass};
use lightshow::render::passes::output::{OutputPipeline, add_output_pass};
use lightshow::render::passes::readback::add_readback_pass;
use lightshow::render::{
    CubeFace, FramePlan, FrameSlot, HDR_FORMAT, OffscreenTarget, SceneRenderer, View, Viewport, upload_image,
};
use lightshow::sampling::SamplerDesc;
use lightshow::scene::{
    Camera, Light, LightKind, Material, Mesh, Object, Scene, ShadingModel, Texture, TextureEncoding, Tonemap,
    checker_texture,
};
use lightshow::showcase::default_scene;

/// The HDR image of a frame, row-major linear RGBA as the RGBA16F target holds it.
type Hdr = Vec<[f32; 4]>;

/// How many pixels of `a` and `b` differ in any channel.
fn differing(a: &[[f32; 4]], b: &[[f32; 4]]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

/// The display image of an HDR image, through the CPU twin of the output transform.
fn displayed(hdr: &[[f32; 4]], width: u32, height: u32) -> RgbaImage {
    RgbaImage::from_fn(width, height, |x, y| {
        image::Rgba(display(Tonemap::None, Vec4::from(hdr[(y * width + x) as usize])))
    })
}

/// Renders `views` of `scene` through the renderer's own frame plan and returns the HDR
/// image.
fn render_hdr(
    ctx: &GpuContext,
    renderer: &mut SceneRenderer,
    scene: &Scene,
    slot: &mut FrameSlot,
    views: &[View],
) -> Result<Hdr> {
    renderer.render(ctx, scene, &FramePlan::views(views.to_vec()), slot)?;
    Ok(slot.target().hdr_pixels().expect("targets here read HDR back"))
}

const VIEW_SIZE: (u32, u32) = (96, 72);

pub(super) fn two_views(ctx: &GpuContext) -> Result<CaseOutput> {
    // The showcase from its camera and from the other side, side by side in one target in
    // one frame (two opaque passes, the second keeping the first's pixels), against each
    // drawn alone into a target of one view's size. The offset is whole pixels, but the
    // viewport transform adds it in float, so attributes may differ in their last bits.
    // Without its mirrors: this case is about camera views.
    let scene = Scene {
        mirrors: Vec::new(),
        ..default_scene()
    };
    let other = Camera {
        eye: Vec3::new(-scene.camera.eye.x, scene.camera.eye.y * 0.8, scene.camera.eye.z),
        ..scene.camera
    };
    let cameras = [scene.camera, other];
    let (w, h) = VIEW_SIZE;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let mut single = renderer.new_slot(ctx, OffscreenTarget::new(ctx, w, h)?)?;
    let mut expected = RgbaImage::new(w * 2, h);
    for (i, camera) in cameras.iter().enumerate() {
        let view = View::of_camera(camera, w, h);
        let (image, _) = renderer.render(ctx, &scene, &FramePlan::views(vec![view]), &mut single)?;
        image::imageops::replace(&mut expected, &image, i64::from(i as u32 * w), 0);
    }
    let both = OffscreenTarget::new(ctx, w * 2, h)?;
    let views: Vec<View> = cameras
        .iter()
        .enumerate()
        .map(|(i, camera)| {
            View::in_viewport(
                camera,
                Viewport {
                    x: i as u32 * w,
                    y: 0,
                    width: w,
                    height: h,
                },
            )
        })
        .collect();
    let (actual, report) = renderer.render(
        ctx,
        &scene,
        &FramePlan::views(views),
        &mut renderer.new_slot(ctx, both)?,
    )?;
    // The halves must differ: two copies of one view would not show that each view drew.
    let halves_differ = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| expected.get_pixel(x, y) != expected.get_pixel(x + w, y))
        .count();
    let opaque_passes = report
        .passes
        .iter()
        .filter(|p| p.name.starts_with("opaque"))
        .count();
    let tolerance = Tolerance {
        max_channel_error: 2,
        max_outliers: (w * h * 2) as usize / 100,
    };
    let mut out = CaseOutput::images(expected, actual, tolerance);
    out.checks
        .push(Check::equals("opaque_passes", opaque_passes as f64, 2.0));
    out.checks.push(Check::at_least(
        "pixels_differing_between_the_views",
        halves_differ as f64,
        f64::from(w * h) / 2.0,
    ));
    out.notes
        .push(format!(
            "left: the scene's camera; right: the camera moved to the eye ({:.2}, {:.2}, {:.2}), looking at the same target",
            other.eye.x, other.eye.y, other.eye.z
        ));
    Ok(out)
}

/// Six coloured cubes around the origin, one along each axis (the +X one raised, so a face
/// is not symmetric), lit by a point light at the origin.
fn cube_room() -> Scene {
    let colours = [
        Vec4::new(0.8, 0.1, 0.1, 1.0),
        Vec4::new(0.1, 0.7, 0.7, 1.0),
        Vec4::new(0.1, 0.8, 0.1, 1.0),
        Vec4::new(0.7, 0.1, 0.7, 1.0),
        Vec4::new(0.1, 0.1, 0.9, 1.0),
        Vec4::new(0.8, 0.8, 0.1, 1.0),
    ];
    let objects = CubeFace::ALL
        .iter()
        .enumerate()
        .map(|(i, face)| {
            let raise = if i == 0 { Vec3::Y * 0.7 } else { Vec3::ZERO };
            Object {
                mesh: 0,
                material: i,
                transform: Mat4::from_translation(face.forward() * 3.0 + raise)
                    * Mat4::from_rotation_y(0.4 + i as f32 * 0.3),
            }
        })
        .collect();
    Scene {
        meshes: vec![Mesh::cube(1.2)],
        textures: Vec::new(),
        materials: colours.iter().map(|&c| Material::coloured(c)).collect(),
        objects,
        camera: Camera {
            eye: Vec3::ZERO,
            target: -Vec3::Z,
            up: Vec3::Y,
            fov_y: std::f32::consts::FRAC_PI_2,
            near: 0.1,
            far: 20.0,
            orthographic: None,
        },
        lights: vec![Light {
            name: "centre".into(),
            colour: Vec3::ONE,
            kind: LightKind::Point {
                position: Vec3::new(0.3, 0.4, 0.2),
                attenuation: lightshow::scene::Attenuation {
                    constant: 1.0,
                    linear: 0.0,
                    quadratic: 0.02,
                },
            },
            range: None,
        }],
        background: [0.02, 0.02, 0.03, 1.0],
        tonemap: Tonemap::None,
        fog: lightshow::scene::Fog::none(),
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    }
}

const CUBE_SIDE: u32 = 48;

pub(super) fn cube_face_views(ctx: &GpuContext) -> Result<CaseOutput> {
    // One frame draws the six cube-face views, each into its layer of a cube-compatible HDR
    // transient; all six layers are read back. Each must equal the same view rendered alone
    // into a plain 2D target.
    let scene = cube_room();
    let side = CUBE_SIDE;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let mut slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, side, side)?)?;
    let views: Vec<View> = CubeFace::ALL
        .iter()
        .map(|&face| View::cube_face(Vec3::ZERO, face, 0.1, 20.0))
        .collect();
    let mut alone = Vec::new();
    for view in &views {
        alone.push(render_hdr(ctx, &mut renderer, &scene, &mut slot, &[*view])?);
    }

    let readback = Readback::of_format(ctx, side, side * 6, HDR_FORMAT)?;
    renderer.prepare(ctx, &scene, &FramePlan::views(views.clone()), &mut slot)?;
    {
        let mut graph = FrameGraph::new(side, side);
        let scene_nodes = renderer.scene_gpu().import(&mut graph);
        let frame_nodes = slot.frame_data().import(&mut graph);
        let size = ImageSize::Absolute(side, side);
        let mut targets = OpaqueTargets {
            colour: graph.create_image("cube", TransientImageDesc::new(size, HDR_FORMAT).cube()),
            layer: 0,
            depth: graph.create_image("depth", TransientImageDesc::new(size, Format::DepthStencil)),
        };
        let inputs = SceneInputs::of(
            renderer.scene_gpu(),
            slot.frame_data(),
            &scene_nodes,
            &frame_nodes,
        );
        for (face, view) in CubeFace::ALL.iter().zip(&views) {
            targets.layer = face.layer();
            let load = TargetLoad::Clear(scene.background);
            add_opaque_pass(&mut graph, inputs, face.layer(), view, &mut targets, load);
        }
        add_readback_pass(&mut graph, targets.colour, &readback);
        graph.execute(ctx, &mut GraphCache::default())?;
    }
    let cube = readback.rgba_f32();
    let face_pixels = (side * side) as usize;
    let mut mismatched = 0;
    let mut expected = RgbaImage::new(side * 6, side);
    let mut actual = expected.clone();
    let mut own_colour = 0;
    for (f, alone) in alone.iter().enumerate() {
        let layer = &cube[f * face_pixels..(f + 1) * face_pixels];
        mismatched += differing(layer, alone);
        let x = i64::from(f as u32 * side);
        image::imageops::replace(&mut expected, &displayed(alone, side, side), x, 0);
        image::imageops::replace(&mut actual, &displayed(layer, side, side), x, 0);
        // The face's middle shows the cube on its axis, in that cube's hue (which channels
        // stand out); the +X cube is raised, so look a little above the middle there.
        let row = if f == 0 { side / 3 } else { side / 2 };
        let c = Vec4::from(layer[(row * side + side / 2) as usize]).truncate();
        let hue = |v: Vec3| v.to_array().map(|x| x > 0.4 * v.max_element());
        let lit = c.max_element() > 4.0 * Vec3::from_slice(&scene.background).max_element();
        if lit && hue(c) == hue(scene.materials[f].base_colour.truncate()) {
            own_colour += 1;
        }
    }
    let mut out = CaseOutput::images(expected, actual, Tolerance::EXACT);
    out.checks.push(Check::equals(
        "hdr_pixels_differing_from_2d_renders",
        mismatched as f64,
        0.0,
    ));
    out.checks.push(Check::equals(
        "faces_showing_their_axis_cube",
        own_colour as f64,
        6.0,
    ));
    out.notes
        .push("faces left to right: +X, -X, +Y, -Y, +Z, -Z (layers 0-5)".into());
    Ok(out)
}

const STENCIL_SIZE: (u32, u32) = (80, 60);

/// A checkered square facing +Z, lit from the front.
fn facing_square() -> Scene {
    Scene {
        meshes: vec![Mesh::plane(2.0, 1.0)],
        textures: vec![checker_texture(
            "checker",
            64,
            4,
            [230, 200, 60, 255],
            [60, 90, 200, 255],
        )],
        materials: vec![Material::textured(0)],
        objects: vec![Object {
            mesh: 0,
            material: 0,
            transform: Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
        }],
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 3.2),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 60f32.to_radians(),
            near: 0.1,
            far: 20.0,
            orthographic: None,
        },
        lights: vec![Light {
            name: "front".into(),
            colour: Vec3::ONE,
            kind: LightKind::Directional {
                direction: Vec3::new(0.3, 0.4, 1.0),
            },
            range: None,
        }],
        background: [0.0, 0.0, 0.0, 1.0],
        tonemap: Tonemap::None,
        fog: lightshow::scene::Fog::none(),
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    }
}

pub(super) fn stencil_flipped_view(ctx: &GpuContext) -> Result<CaseOutput> {
    // View 0 draws a square from the front and writes stencil 1 where it lands. View 1 looks
    // at the square's back from behind and off-centre, with its front face flipped (so the
    // back, culled otherwise, is drawn), through stencil EQUAL 1 after a depth clear, with
    // the same pipeline. Only pixels holding 1 may change: where both views cover, view 1's
    // colour; where only view 0 covers, view 0's; elsewhere the background, even where view
    // 1 alone would have drawn.
    let scene = facing_square();
    let (w, h) = STENCIL_SIZE;
    let mut renderer = SceneRenderer::with_anisotropy(ctx, &scene, 1.0)?;
    let mut slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, w, h)?)?;
    let front = View::of_camera(&scene.camera, w, h);
    let behind_camera = Camera {
        eye: Vec3::new(0.9, 0.5, -3.0),
        target: Vec3::new(0.5, 0.3, 0.0),
        ..scene.camera
    };
    let behind = View::of_camera(&behind_camera, w, h).with_front_face_flipped();
    let unflipped = View::of_camera(&behind_camera, w, h);

    let a = render_hdr(ctx, &mut renderer, &scene, &mut slot, &[front])?;
    let b = render_hdr(ctx, &mut renderer, &scene, &mut slot, &[behind])?;
    let b_unflipped = render_hdr(ctx, &mut renderer, &scene, &mut slot, &[unflipped])?;
    let pipelines_before = renderer.pipeline_count();

    let views = [
        front.with_stencil(StencilState::write(1)),
        behind.with_stencil(StencilState::equal(1)),
    ];
    renderer.prepare(ctx, &scene, &FramePlan::views(views.to_vec()), &mut slot)?;
    {
        let mut graph = FrameGraph::new(w, h);
        let mut output = slot.target().import_colour(&mut graph);
        let scene_nodes = renderer.scene_gpu().import(&mut graph);
        let frame_nodes = slot.frame_data().import(&mut graph);
        let mut targets = OpaqueTargets::transient(&mut graph, ImageSize::Output);
        let inputs = SceneInputs::of(
            renderer.scene_gpu(),
            slot.frame_data(),
            &scene_nodes,
            &frame_nodes,
        );
        add_opaque_pass(
            &mut graph,
            inputs,
            0,
            &views[0],
            &mut targets,
            TargetLoad::Clear(scene.background),
        );
        add_opaque_pass(
            &mut graph,
            inputs,
            1,
            &views[1],
            &mut targets,
            TargetLoad::ClearDepth,
        );
        add_readback_pass(
            &mut graph,
            targets.colour,
            slot.target().hdr.as_ref().expect("made with HDR readback"),
        );
        add_output_pass(
            &mut graph,
            renderer.output_pipeline(),
            scene.tonemap,
            targets.colour,
            &mut output,
        );
        slot.target().add_readback_pass(&mut graph, output);
        graph.execute(ctx, &mut GraphCache::default())?;
    }
    let actual_hdr = slot.target().hdr_pixels().expect("made with HDR readback");
    let background = scene.background;
    let (mut both, mut front_only, mut refused) = (0, 0, 0);
    let expected_hdr: Hdr = a
        .iter()
        .zip(&b)
        .map(|(&pa, &pb)| {
            let (in_a, in_b) = (pa != background, pb != background);
            match (in_a, in_b) {
                (true, true) => {
                    both += 1;
                    pb
                }
                (true, false) => {
                    front_only += 1;
                    pa
                }
                (false, true) => {
                    refused += 1;
                    pa
                }
                (false, false) => pa,
            }
        })
        .collect();
    let drawn_unflipped = b_unflipped.iter().filter(|&&p| p != background).count();
    let mut out = CaseOutput::images(
        displayed(&expected_hdr, w, h),
        slot.target().rgba8(),
        Tolerance::within(1),
    );
    let min_region = f64::from(w * h) / 20.0;
    out.checks.extend([
        Check::equals(
            "hdr_pixels_differing",
            differing(&actual_hdr, &expected_hdr) as f64,
            0.0,
        ),
        Check::at_least("pixels_redrawn_through_the_mask", f64::from(both), min_region),
        Check::at_least("pixels_kept_inside_the_mask", f64::from(front_only), min_region),
        Check::at_least("pixels_refused_by_the_stencil", f64::from(refused), min_region),
        Check::equals("back_view_pixels_without_the_flip", drawn_unflipped as f64, 0.0),
        Check::equals(
            "pipelines_made_by_the_frame",
            (renderer.pipeline_count() - pipelines_before) as f64,
            0.0,
        ),
        Check::equals(
            "mesh_pipelines",
            renderer.scene_gpu().pipeline_count() as f64,
            1.0,
        ),
    ]);
    out.notes.push(
        "the 8-bit image is the GPU's output transform against the CPU twin's (1 code); the HDR check is exact"
            .into(),
    );
    Ok(out)
}

/// The output transform's test image: 64 columns by 12 rows of linear values, each exactly
/// representable as a half float. Bands of 4 rows: a 0..4 ramp per channel (values over 1),
/// fine steps through 0..1, and negatives with alpha running from -0.5 to 1.5 (opaque above).
const OUTPUT_SIZE: (u32, u32) = (64, 12);

fn output_input() -> Vec<[f32; 4]> {
    let (w, h) = OUTPUT_SIZE;
    let half = |v: f32| half::f16::from_f32(v).to_f32();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let t = x as f32 / (w - 1) as f32;
            let row = y % 4;
            let base = match y / 4 {
                0 => [t * 4.0, t * 2.0, t * 0.5],
                1 => [t, t * t, (1.0 - t) * 0.9],
                _ => [t * 2.0 - 1.0, -t, 1.0 - 2.0 * t],
            };
            let offset = row as f32 * 0.013;
            let alpha = if y / 4 == 2 { t * 2.0 - 0.5 } else { 1.0 };
            [
                base[0] + offset,
                base[1] + offset * 2.0,
                base[2] + offset * 3.0,
                alpha,
            ]
            .map(half)
        })
        .collect()
}

pub(super) fn output_transform(ctx: &GpuContext) -> Result<CaseOutput> {
    // Known linear values in an RGBA16F image, through the output pass with each tone
    // mapping operator, against the twin (reference::tonemap::display): one band per
    // operator, none (clamp) at the top.
    let (w, h) = OUTPUT_SIZE;
    let input = output_input();
    let bytes: Vec<u8> = input
        .iter()
        .flat_map(|p| p.map(|c| half::f16::from_f32(c).to_bits()))
        .flat_map(u16::to_ne_bytes)
        .collect();
    let image = upload_image(
        ctx,
        &ImageDesc {
            name: "output transform input",
            width: w,
            height: h,
            format: HDR_FORMAT,
            usage: ImageUsage::SAMPLED,
            mip_levels: 1,
            layers: 1,
            dimension: ImageDimension::D2,
            depth: 1,
        },
        &bytes,
    )?;
    let pipeline = OutputPipeline::new(ctx)?;
    let target = OffscreenTarget::new(ctx, w, h)?;
    let operators = [Tonemap::None, Tonemap::KhronosNeutral, Tonemap::Aces];
    let mut expected = RgbaImage::new(w, h * 3);
    let mut actual = expected.clone();
    let mut over_one = 0;
    for (band, &op) in operators.iter().enumerate() {
        let mut graph = FrameGraph::new(w, h);
        let sampled = lightshow::gpu::Access::SampledRead(lightshow::gpu::ShaderStage::Fragment).state();
        let hdr: ImageNode = graph.import_image("input", &image, sampled, Some(sampled));
        let mut output = target.import_colour(&mut graph);
        add_output_pass(&mut graph, &pipeline, op, hdr, &mut output);
        target.add_readback_pass(&mut graph, output);
        graph.execute(ctx, &mut GraphCache::default())?;
        let rendered = target.rgba8();
        let y0 = i64::from(band as u32 * h);
        image::imageops::replace(&mut actual, &rendered, 0, y0);
        let twin = RgbaImage::from_fn(w, h, |x, y| {
            image::Rgba(display(op, Vec4::from(input[(y * w + x) as usize])))
        });
        image::imageops::replace(&mut expected, &twin, 0, y0);
        if op == Tonemap::None {
            over_one = input
                .iter()
                .zip(rendered.pixels())
                .filter(|(v, p)| v[0] > 1.0 && p[0] == 255)
                .count();
        }
    }
    let clamped = input.iter().filter(|v| v[0] > 1.0).count();
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(1));
    out.checks.push(Check::equals(
        "values_over_one_stored_as_255",
        over_one as f64,
        clamped as f64,
    ));
    out.notes
        .push("bands top to bottom: none (clamp), Khronos PBR Neutral, ACES".into());
    Ok(out)
}

const ROUND_TRIP_SIDE: u32 = 64;
const ROUND_TRIP_TEXELS: u32 = 16;

/// Texel (i, j) of the round-trip texture: each channel runs through all 256 codes.
fn round_trip_texel(i: u32, j: u32) -> [u8; 4] {
    let code = (j * ROUND_TRIP_TEXELS + i) as u8;
    [code, 255 - code, code.wrapping_mul(37), 255]
}

pub(super) fn unlit_texel_round_trip(ctx: &GpuContext) -> Result<CaseOutput> {
    // An sRGB texture holding every code, drawn unlit and magnified 4x with nearest
    // filtering by a square that fills the view: the sampler decodes each texel to linear
    // light, the HDR target holds it, and the output transform must encode it back to the
    // texel's code.
    let n = ROUND_TRIP_TEXELS;
    let side = ROUND_TRIP_SIDE;
    let texels = RgbaImage::from_fn(n, n, |i, j| image::Rgba(round_trip_texel(i, j)));
    let scene = Scene {
        meshes: vec![Mesh::plane(2.0, 1.0)],
        textures: vec![
            Texture::rgba8("every code", texels, TextureEncoding::Srgb).with_sampler(SamplerDesc::NEAREST),
        ],
        materials: vec![Material {
            shading: ShadingModel::Unlit,
            ..Material::textured(0)
        }],
        objects: vec![Object {
            mesh: 0,
            material: 0,
            transform: Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
        }],
        // A 90° frustum at distance 1 from a 2x2 square: the square fills it exactly.
        camera: Camera {
            eye: Vec3::Z,
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: std::f32::consts::FRAC_PI_2,
            near: 0.1,
            far: 10.0,
            orthographic: None,
        },
        lights: Vec::new(),
        background: [1.0, 0.0, 1.0, 1.0],
        tonemap: Tonemap::None,
        fog: lightshow::scene::Fog::none(),
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    };
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let target = OffscreenTarget::new(ctx, side, side)?;
    let (actual, _) = camera_frame(ctx, &mut renderer, &scene, target)?;
    // The square maps x to u and y (up) to v: the plane's v runs with world y after the
    // rotation, and image rows run down.
    let magnification = side / n;
    let expected = RgbaImage::from_fn(side, side, |x, y| {
        let (i, j) = (x / magnification, (side - 1 - y) / magnification);
        image::Rgba(round_trip_texel(i, j))
    });
    let mut out = CaseOutput::images(expected, actual.clone(), Tolerance::within(1));
    // The example: sRGB 128 decoded to linear 0.216 must come back as 128, not 55.
    let at_128 = (0..side * side)
        .map(|k| (k % side, k / side))
        .find(|&(x, y)| out.expected.get_pixel(x, y)[0] == 128)
        .expect("the texture holds code 128");
    let code = actual.get_pixel(at_128.0, at_128.1)[0];
    out.checks.push(Check {
        name: "texel_128_displayed_as",
        value: f64::from(code),
        min: 127.0,
        max: 129.0,
    });
    Ok(out)
}
