//! [`SceneRenderer`]: a scene uploaded once ([`SceneGpu`]), its per-frame data, the output
//! pipeline, and the graph cache its frames run through.

use std::cell::OnceCell;

use super::frame::{FramePlan, FrameViews};
use super::frame_data::FrameData;
use super::passes::mips::MipSource;
use super::passes::mirror::MirrorPipelines;
use super::passes::output::OutputPipeline;
use super::passes::post::{PostEffect, PostPipelines};
use super::scene_gpu::{SceneGpu, UploadOptions};
use super::target::OffscreenTarget;
use super::view::View;
use crate::error::Result;
use crate::gpu::{GpuContext, Recorder};
use crate::graph::{FrameGraph, FrameReport, GraphCache, PendingFrame};
use crate::scene::Scene;

/// Renders one scene, frame after frame.
pub struct SceneRenderer {
    scene: SceneGpu,
    /// One set of per-frame buffers for each frame in flight (see
    /// [`super::FramesInFlight`]); `slot` is the one the frame being built uses.
    frames: Vec<FrameData>,
    slot: usize,
    output: OutputPipeline,
    /// Created on first use of a post effect.
    post: OnceCell<PostPipelines>,
    /// Created the first time a frame has mirrors.
    mirror: OnceCell<MirrorPipelines>,
    cache: GraphCache,
}

impl SceneRenderer {
    /// Uploads `scene` (see [`SceneGpu::new`]) with textures filtered at up to 16×
    /// anisotropy. Fails with [`crate::Error::Scene`] on an invalid scene.
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self> {
        Self::with_anisotropy(ctx, scene, 16.0)
    }

    /// [`new`](Self::new) with every texture's anisotropy capped at `max_anisotropy` (1:
    /// isotropic). On CPU drivers anisotropic filtering is expensive: lavapipe's 1080p
    /// opaque pass of the showcase takes about three times longer at 16 than at 1.
    pub fn with_anisotropy(ctx: &GpuContext, scene: &Scene, max_anisotropy: f32) -> Result<Self> {
        Self::with_options(
            ctx,
            scene,
            &UploadOptions {
                max_anisotropy,
                ..UploadOptions::default()
            },
        )
    }

    /// [`new`](Self::new) with the scene uploaded as `options` say.
    pub fn with_options(ctx: &GpuContext, scene: &Scene, options: &UploadOptions) -> Result<Self> {
        let gpu = SceneGpu::new(ctx, scene, options)?;
        let frame = FrameData::new(ctx, &gpu, scene.objects.len())?;
        Ok(Self {
            scene: gpu,
            frames: vec![frame],
            slot: 0,
            output: OutputPipeline::new(ctx)?,
            post: OnceCell::new(),
            mirror: OnceCell::new(),
            cache: GraphCache::default(),
        })
    }

    /// The scene's GPU data.
    pub fn scene_gpu(&self) -> &SceneGpu {
        &self.scene
    }

    /// This frame's views, objects and lights.
    pub fn frame_data(&self) -> &FrameData {
        &self.frames[self.slot]
    }

    /// How each texture's mip chain was made.
    pub fn mip_sources(&self) -> &[MipSource] {
        self.scene.mip_sources()
    }

    /// Graphics pipelines made so far: the scene's mesh pipelines, the output pass, and the
    /// mirrors' once a frame had mirrors. (Post effects are compute pipelines, made on first
    /// use.)
    pub fn pipeline_count(&self) -> usize {
        self.scene.pipeline_count() + 1 + self.mirror.get().map_or(0, |_| 3)
    }

    /// The mirror pipelines, made on first use.
    pub fn mirror_pipelines(&self, ctx: &GpuContext) -> Result<&MirrorPipelines> {
        if self.mirror.get().is_none() {
            let _ = self
                .mirror
                .set(MirrorPipelines::new(ctx, self.scene.clip_planes())?);
        }
        Ok(self.mirror.get().expect("set above"))
    }

    /// The output transform's pipeline (for frames built from the pass functions).
    pub fn output_pipeline(&self) -> &OutputPipeline {
        &self.output
    }

    /// The post effects' pipelines, made on first use.
    pub fn post_pipelines(&self, ctx: &GpuContext) -> Result<&PostPipelines> {
        if self.post.get().is_none() {
            let _ = self.post.set(PostPipelines::new(ctx)?);
        }
        Ok(self.post.get().expect("set above"))
    }

    /// Applies the changes made to `scene`'s materials since upload (or the last update)
    /// and returns how many materials changed. Values take effect from the next frame:
    /// colours, specular and shininess, emission, metalness and roughness, reflectivity,
    /// blur, an index of refraction, the alpha cut-off, occlusion strength, normal scale and
    /// UV transforms. A change that needs other textures or pipelines (a map added, another
    /// shading model, blending turned on) is refused, naming the material: make a new
    /// renderer for it. Waits for the device to finish the frames in flight first. A frame
    /// whose materials differ from the applied ones is refused, never drawn with the old ones.
    pub fn update_materials(&mut self, ctx: &GpuContext, scene: &Scene) -> Result<usize> {
        self.scene.update_materials(ctx, scene)
    }

    /// Applies `scene`'s objects (instances added, removed, or drawing another uploaded mesh
    /// or material) to this renderer, which keeps its meshes, textures, materials,
    /// environment and pipelines: the draw list and every frame slot's per-object buffers
    /// are made again. The assets must be as uploaded (materials as last updated); anything
    /// else is refused. Waits for the frames in flight first. A frame whose objects differ in
    /// number, mesh or material from the applied ones is refused, never drawn stale.
    pub fn update_instances(&mut self, ctx: &GpuContext, scene: &Scene) -> Result<()> {
        self.scene.update_instances(ctx, scene)?;
        let objects = self.scene.object_count();
        self.frames = (0..self.frames.len())
            .map(|_| FrameData::new(ctx, &self.scene, objects))
            .collect::<Result<_>>()?;
        Ok(())
    }

    /// Draws `scene` (the one this renderer was built from, possibly with a moved camera,
    /// lights or transforms) through its camera into `target` and reads the colour back.
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        let mut cache = std::mem::take(&mut self.cache);
        let result = self.render_plan(ctx, scene, target, &FramePlan::camera(), &mut cache);
        self.cache = cache;
        result
    }

    /// Like [`render`](Self::render), then applies `post` effects in order, each a pass
    /// rewriting the HDR image in place, through `cache`.
    pub fn render_with(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        post: &[PostEffect],
        cache: &mut GraphCache,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        self.render_plan(ctx, scene, target, &FramePlan::camera().with_post(post), cache)
    }

    /// Draws `views` of `scene` in one frame (see [`FramePlan`]).
    pub fn render_views(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        views: &[View],
        cache: &mut GraphCache,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        self.render_plan(ctx, scene, target, &FramePlan::views(views.to_vec()), cache)
    }

    /// Renders one frame as `plan` says, through `cache`.
    pub fn render_plan(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        plan: &FramePlan,
        cache: &mut GraphCache,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        let report = self
            .submit_plan(ctx, scene, target, plan, cache, 0)?
            .wait(cache)?;
        Ok((target.rgba8(), report))
    }

    /// Builds and submits one frame of `plan` without waiting, through `cache` and the
    /// per-frame buffers of frame slot `slot` (made on first use). The caller keeps each
    /// slot, `cache` and `target` to one frame in flight at a time: wait for a slot's last
    /// frame before submitting another into it. [`super::FramesInFlight`] does this.
    pub fn submit_plan<'c>(
        &mut self,
        ctx: &'c GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        plan: &FramePlan,
        cache: &mut GraphCache,
        slot: usize,
    ) -> Result<PendingFrame<'c>> {
        self.run_frame(ctx, scene, target, plan, slot, |graph| graph.submit(ctx, cache))
    }

    /// Builds one frame of `plan` and records it into `rec`, a command buffer the caller owns
    /// and submits (an engine's: see [`GpuContext::recorder_for`]), through `cache` and frame
    /// slot `slot`'s per-frame buffers. Nothing waits: the caller must not reuse `slot` or
    /// `cache` until the GPU has finished this frame (its fence). The target may be an
    /// engine's image ([`OffscreenTarget::adopt`]), left in the state the engine asked for.
    #[allow(clippy::too_many_arguments)] // each is a distinct thing the engine owns or picks
    pub fn record_plan(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        plan: &FramePlan,
        cache: &mut GraphCache,
        slot: usize,
        rec: &mut Recorder<'_>,
    ) -> Result<FrameReport> {
        self.run_frame(ctx, scene, target, plan, slot, |graph| {
            graph.record(ctx, cache, rec)
        })
    }

    /// Prepares slot `slot` for a frame of `plan`, builds its graph and hands it to `run`
    /// (which submits or records it).
    fn run_frame<T>(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        plan: &FramePlan,
        slot: usize,
        run: impl FnOnce(FrameGraph<'_>) -> Result<T>,
    ) -> Result<T> {
        while self.frames.len() <= slot {
            let frame = FrameData::new(ctx, &self.scene, self.scene.object_count())?;
            self.frames.push(frame);
        }
        self.slot = slot;
        let views = self.prepare(ctx, scene, target, plan)?;
        let graph = plan.build(self, ctx, scene, target, &views)?;
        let out = run(graph)?;
        if !views.captures.is_empty() {
            // Later frames see the capture: they run after this one on the queue, and their
            // barriers order them after it.
            self.scene.environment.mark_captured();
        }
        Ok(out)
    }

    /// Checks `scene` and `plan`, writes the frame data for them and makes any pipeline the
    /// frame needs that does not exist yet (the fogged ones, the first time a frame has
    /// fog; those for other kinds of light, the first time its lights have them); returns
    /// the views.
    pub fn prepare(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        plan: &FramePlan,
    ) -> Result<FrameViews> {
        self.scene.check_scene(scene)?;
        let capture = self.scene.environment.capture_point();
        let views = plan.frame_views(scene, target, self.scene.clip_planes(), capture);
        if views.mirrors.iter().any(|m| m.depth_clamped) {
            log::warn!(
                "reflection depth {} is over the maximum {}: clamped",
                scene.reflections.depth,
                crate::scene::MAX_MIRROR_DEPTH
            );
        }
        plan.check(&views, self, target)?;
        let frame = &mut self.frames[self.slot];
        frame.write(scene, &self.scene, &views.all, plan.time)?;
        let (fogged, lights) = (frame.fogged(), frame.light_kinds());
        let cheap = views.all.iter().any(|v| v.cheap_shading);
        self.scene.prepare_pipelines(ctx, fogged, lights, cheap)?;
        if !scene.mirrors.is_empty() {
            self.mirror_pipelines(ctx)?;
        }
        Ok(views)
    }

    /// The graph of one frame of `plan`, without running it (for `lightshow graph --dot`).
    /// Call [`prepare`](Self::prepare) first when the frame is to run.
    pub fn build_frame<'a>(
        &'a self,
        ctx: &GpuContext,
        scene: &'a Scene,
        target: &'a OffscreenTarget,
        plan: &FramePlan,
    ) -> Result<FrameGraph<'a>> {
        let capture = self.scene.environment.capture_point();
        let views = plan.frame_views(scene, target, self.scene.clip_planes(), capture);
        plan.check(&views, self, target)?;
        plan.build(self, ctx, scene, target, &views)
    }
}
