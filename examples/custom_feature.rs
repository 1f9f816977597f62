//! A post effect of one's own, a vignette, added to a glTF frame through lightshow's
//! [`FrameFeature`] interface, without touching lightshow's source:
//!
//! 1. **The shader.** A compute shader that reads and rewrites the frame's linear HDR image
//!    (`rgba16f`, set 0 binding 0) in place, its size and parameters in push constants.
//! 2. **Its SPIR-V.** Compiled here at run time with shaderc (glslc at build time does as
//!    well), and made into a pipeline with `ComputePipeline::from_spirv`, naming the set's
//!    binding kinds and the push constants' size.
//! 3. **The feature.** `FrameFeature::add_passes` takes the HDR image the views and post
//!    effects left (`FrameBuilder::hdr`), declares a compute pass that binds it as a storage
//!    image (`PassBuilder::bind` with `Bind::storage`: the graph then knows the pass reads and
//!    writes it, and puts the barriers in), records the dispatch, and hands the version it
//!    wrote on (`FrameBuilder::colour`) to the output transform.
//! 4. **The frame.** `FramePlan::camera().with_feature(Arc::new(vignette))`: the feature runs
//!    after the built-in post effects, before the output transform.
//!
//! ```text
//! cargo run --example custom_feature -- tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb vignette.png
//! ```
//!
//! `tests/custom_feature.rs` checks its pixels against [`Vignette::factor`], its CPU twin.

use std::path::Path;
use std::sync::Arc;

use lightshow::gpu::{BindingKind, ComputePipeline, ContextOptions, GpuContext, ShaderStage};
use lightshow::graph::{Bind, QueueType};
use lightshow::render::{FrameBuilder, FrameFeature, FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::Scene;
use lightshow::scene::gltf::GltfModel;
// Links the static glslang and SPIRV-Tools libraries shaderc needs (Debian's split them out).
use libshaderc_link as _;

/// The vignette's shader: light scaled down towards the corners, from 1 inside `inner` to
/// `1 - strength` beyond `outer` (radii as fractions of the half diagonal), smoothstep between.
const VIGNETTE_GLSL: &str = r#"#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform image2D colour;
layout(push_constant, std430) uniform Params {
    uvec2 size;
    float strength;
    float inner;
    float outer;
} params;

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= params.size.x || id.y >= params.size.y) {
        return;
    }
    vec2 half_size = vec2(params.size) * 0.5;
    float r = length((vec2(id) + 0.5 - half_size) / length(half_size));
    float factor = 1.0 - params.strength * smoothstep(params.inner, params.outer, r);
    vec4 c = imageLoad(colour, ivec2(id));
    imageStore(colour, ivec2(id), vec4(c.rgb * factor, c.a));
}
"#;

/// The push constants, as the shader's `Params` block lays them out (std430: 20 bytes).
#[repr(C)]
#[derive(Clone, Copy)]
struct Params {
    size: [u32; 2],
    strength: f32,
    inner: f32,
    outer: f32,
}

impl Params {
    fn bytes(&self) -> Vec<u8> {
        let words = [
            self.size[0],
            self.size[1],
            self.strength.to_bits(),
            self.inner.to_bits(),
            self.outer.to_bits(),
        ];
        words.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

/// A vignette: a frame feature with its own pipeline.
pub struct Vignette {
    pipeline: ComputePipeline,
    /// How much light the corners lose (0: none, 1: all).
    pub strength: f32,
    /// Where the darkening starts, as a fraction of the half diagonal.
    pub inner: f32,
    /// Where it reaches `strength`.
    pub outer: f32,
}

impl Vignette {
    /// Compiles the shader and makes its pipeline on `ctx`.
    pub fn new(ctx: &GpuContext, strength: f32, inner: f32, outer: f32) -> Result<Self, Failure> {
        let compiler = shaderc::Compiler::new()?;
        let mut options = shaderc::CompileOptions::new()?;
        options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_3 as u32);
        let spirv = compiler.compile_into_spirv(
            VIGNETTE_GLSL,
            shaderc::ShaderKind::Compute,
            "vignette.comp",
            "main",
            Some(&options),
        )?;
        // SAFETY: shaderc's output for a Vulkan 1.3 compute shader whose one binding is the
        // storage image declared here, and whose push constants are `Params`' 20 bytes.
        let pipeline = unsafe {
            ComputePipeline::from_spirv(
                ctx,
                "vignette",
                spirv.as_binary(),
                &[&[BindingKind::StorageImage]],
                std::mem::size_of::<Params>() as u32,
            )
        }?;
        Ok(Self {
            pipeline,
            strength,
            inner,
            outer,
        })
    }

    /// The CPU twin: the factor the shader scales pixel (`x`, `y`) of a `width`×`height`
    /// image by.
    pub fn factor(&self, x: u32, y: u32, width: u32, height: u32) -> f32 {
        let half = glam::Vec2::new(width as f32, height as f32) * 0.5;
        let p = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - half;
        let r = (p / half.length()).length();
        let t = ((r - self.inner) / (self.outer - self.inner)).clamp(0.0, 1.0);
        1.0 - self.strength * t * t * (3.0 - 2.0 * t)
    }
}

impl FrameFeature for Vignette {
    fn name(&self) -> &str {
        "vignette"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> lightshow::Result<()> {
        let mut colour = frame.hdr(self.name())?;
        let (pass, set) = frame
            .graph
            .pass("vignette", QueueType::Compute)
            .bind([Bind::storage(&mut colour, ShaderStage::Compute)]);
        let (image, pipeline) = (colour, &self.pipeline);
        let (strength, inner, outer) = (self.strength, self.inner, self.outer);
        pass.record(move |pass| {
            let (width, height) = (pass.image(image).width(), pass.image(image).height());
            let set = pass.bound_set(pipeline, 0, &set)?;
            let params = Params {
                size: [width, height],
                strength,
                inner,
                outer,
            };
            let rec = pass.recorder();
            rec.bind_pipeline(pipeline);
            rec.bind_descriptor_set(pipeline, 0, &set);
            rec.push_constants(pipeline, &params.bytes());
            rec.dispatch(width.div_ceil(8), height.div_ceil(8), 1);
            Ok(())
        });
        frame.colour = Some(colour);
        Ok(())
    }
}

/// What the example's functions fail with.
pub type Failure = Box<dyn std::error::Error>;

/// `model` framed and posed as `lightshow render` would at `width`×`height`.
pub fn model_scene(model: &Path, width: u32, height: u32) -> Result<Scene, Failure> {
    let mut model = GltfModel::load(model)?;
    if !model.has_camera() {
        model.frame(width as f32 / height as f32, 0.0, 0.0);
    }
    let animation = (!model.animations.is_empty()).then_some(0);
    Ok(model.pose(animation, 0.0))
}

/// `scene` drawn through `plan` into a target that reads its HDR image back too: the image
/// and the HDR pixels.
pub fn render(
    ctx: &GpuContext,
    scene: &Scene,
    plan: &FramePlan,
    (width, height): (u32, u32),
) -> Result<(image::RgbaImage, Vec<[f32; 4]>), Failure> {
    let mut renderer = SceneRenderer::new(ctx, scene)?;
    let mut slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, width, height)?)?;
    let (image, _) = renderer.render(ctx, scene, plan, &mut slot)?;
    let hdr = slot.target().hdr_pixels().expect("made with an HDR readback");
    Ok((image, hdr))
}

#[allow(dead_code)] // tests/custom_feature.rs includes this file for the functions above
fn main() -> Result<(), Failure> {
    let mut args = std::env::args().skip(1);
    let input = args
        .next()
        .ok_or("usage: custom_feature MODEL.gltf|MODEL.glb [OUTPUT.png]")?;
    let output = args.next().unwrap_or_else(|| "vignette.png".into());
    let size = (640, 480);
    let scene = model_scene(Path::new(&input), size.0, size.1)?;
    let ctx = GpuContext::new(&ContextOptions::default())?;
    let vignette = Arc::new(Vignette::new(&ctx, 0.8, 0.3, 1.0)?);
    let plan = FramePlan::camera().with_feature(vignette.clone());
    let (image, _) = render(&ctx, &scene, &plan, size)?;
    lightshow::output::write_png_atomic(Path::new(&output), &image)?;
    println!(
        "{input} with a vignette (strength {}, from {} to {} of the half diagonal) -> {output}",
        vignette.strength, vignette.inner, vignette.outer
    );
    Ok(())
}
