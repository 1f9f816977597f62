//! [`SceneRenderer`]: a scene uploaded once ([`SceneGpu`]), the output, post and mirror
//! pipelines, and the three ways to run a frame into one of its [`FrameSlot`]s.

use std::sync::atomic::{AtomicU64, Ordering};

use super::features::{
    EnvironmentCapture, FrameFeature, HdrReadback, Mirrors, Output, PostFeature, Readback, SceneViews,
};
use super::frame::{FramePlan, FrameViews};
use super::frame_data::FrameData;
use super::passes::mips::MipSource;
use super::passes::mirror::MirrorPipelines;
use super::passes::output::OutputPipeline;
use super::passes::post::PostPipelines;
use super::scene_gpu::{SceneGpu, UploadOptions};
use super::slot::{FrameSlot, SubmittedFrame};
use super::target::OffscreenTarget;
use crate::error::{Error, Result};
use crate::gpu::{GpuContext, Recorder};
use crate::graph::{FrameGraph, FrameReport, GraphCache, PendingFrame};
use crate::scene::Scene;

/// Renders one scene, frame after frame, into [`FrameSlot`]s it makes.
///
/// Three ways to run a frame, each into a slot: [`render`](Self::render) waits and reads
/// the image back; [`submit`](Self::submit) returns the frame on the GPU, holding its slot
/// until waited for; [`record`](Self::record) records it into an engine's command buffer.
pub struct SceneRenderer {
    scene: SceneGpu,
    /// Which renderer this is: its slots carry it, and others' slots are refused.
    id: u64,
    /// Counts [`update_instances`](Self::update_instances): a slot made before the last one
    /// gets new per-object buffers on its next frame.
    instances: u64,
    /// The built-in features that own pipelines: the output transform, the post effects
    /// (made on first use) and the mirrors (made the first time a frame has mirrors).
    output: Output,
    post: PostFeature,
    mirrors: Mirrors,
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
        static NEXT_ID: AtomicU64 = AtomicU64::new(0);
        let scene = SceneGpu::new(ctx, scene, options)?;
        Ok(Self {
            mirrors: Mirrors::new(scene.clip_planes()),
            scene,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            instances: 0,
            output: Output {
                pipeline: OutputPipeline::new(ctx)?,
            },
            post: PostFeature::default(),
        })
    }

    /// A frame slot drawing into `target`, with its own graph cache and per-frame buffers.
    /// Keep one per frame in flight; make another for another target size.
    pub fn new_slot(&self, ctx: &GpuContext, target: OffscreenTarget) -> Result<FrameSlot> {
        let data = FrameData::new(ctx, &self.scene, self.scene.object_count())?;
        Ok(FrameSlot::new(data, target, self.id, self.instances))
    }

    /// The scene's GPU data.
    pub fn scene_gpu(&self) -> &SceneGpu {
        &self.scene
    }

    /// How each texture's mip chain was made.
    pub fn mip_sources(&self) -> &[MipSource] {
        self.scene.mip_sources()
    }

    /// Graphics pipelines made so far: the scene's mesh pipelines, the output pass, and the
    /// mirrors' once a frame had mirrors. (Post effects are compute pipelines, made on first
    /// use.)
    pub fn pipeline_count(&self) -> usize {
        self.scene.pipeline_count() + 1 + if self.mirrors.made() { 3 } else { 0 }
    }

    /// The mirror pipelines, made on first use.
    pub fn mirror_pipelines(&self, ctx: &GpuContext) -> Result<&MirrorPipelines> {
        self.mirrors.pipelines(ctx)
    }

    /// The output transform's pipeline (for frames built from the pass functions).
    pub fn output_pipeline(&self) -> &OutputPipeline {
        &self.output.pipeline
    }

    /// The post effects' pipelines, made on first use.
    pub fn post_pipelines(&self, ctx: &GpuContext) -> Result<&PostPipelines> {
        self.post.pipelines(ctx)
    }

    /// The features a frame of `plan` runs, in order: the built-in ones, with the plan's own
    /// after the post effects.
    pub(super) fn features<'a>(&'a self, plan: &'a FramePlan) -> impl Iterator<Item = &'a dyn FrameFeature> {
        let before: [&'a dyn FrameFeature; 3] = [&EnvironmentCapture, &SceneViews, &self.post];
        let after: [&'a dyn FrameFeature; 3] = [&HdrReadback, &self.output, &Readback];
        before
            .into_iter()
            .chain(plan.features.iter().map(|f| &**f as &dyn FrameFeature))
            .chain(after)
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
    /// are made again (a slot's on its next frame). The assets must be as uploaded (materials as last updated); anything
    /// else is refused. Waits for the frames in flight first. A frame whose objects differ in
    /// number, mesh or material from the applied ones is refused, never drawn stale.
    pub fn update_instances(&mut self, ctx: &GpuContext, scene: &Scene) -> Result<()> {
        self.scene.update_instances(ctx, scene)?;
        self.instances += 1;
        Ok(())
    }

    /// Whether `slot` is one of this renderer's (made by its [`new_slot`](Self::new_slot)).
    pub fn owns(&self, slot: &FrameSlot) -> bool {
        slot.renderer == self.id
    }

    /// Draws one frame of `scene` (the one this renderer was built from, possibly with a
    /// moved camera, lights or transforms, or edited materials once
    /// [applied](Self::update_materials)) as `plan` says into `slot`, waits for it and reads
    /// its image back.
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        plan: &FramePlan,
        slot: &mut FrameSlot,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        self.submit(ctx, scene, plan, slot)?.wait_rgba8()
    }

    /// Builds and submits one frame of `plan` into `slot` without waiting. The frame holds
    /// the slot until [`SubmittedFrame::wait`]: for frames in flight at once, use a slot
    /// each ([`super::FramesInFlight`] keeps a ring of them).
    pub fn submit<'c, 's>(
        &mut self,
        ctx: &'c GpuContext,
        scene: &Scene,
        plan: &FramePlan,
        slot: &'s mut FrameSlot,
    ) -> Result<SubmittedFrame<'c, 's>> {
        let pending = self.submit_pending(ctx, scene, plan, slot)?;
        Ok(SubmittedFrame::new(pending, slot))
    }

    /// [`submit`](Self::submit) for a caller that keeps the pending frame beside the slot
    /// (the ring of [`super::FramesInFlight`]) and waits for it before the slot's next frame.
    pub(super) fn submit_pending<'c>(
        &mut self,
        ctx: &'c GpuContext,
        scene: &Scene,
        plan: &FramePlan,
        slot: &mut FrameSlot,
    ) -> Result<PendingFrame<'c>> {
        self.run_frame(ctx, scene, plan, slot, |graph, cache| graph.submit(ctx, cache))
    }

    /// Builds one frame of `plan` and records it into `rec`, a command buffer the caller owns
    /// and submits (an engine's: see [`GpuContext::recorder_for`]), through `slot`. Nothing
    /// waits. The slot's target may be an engine's image ([`OffscreenTarget::adopt`]), left
    /// in the state the engine asked for.
    ///
    /// # Safety
    ///
    /// - The GPU must have finished every earlier frame recorded into `slot` (the engine's
    ///   fence for that command buffer has signalled): this call rewrites the slot's
    ///   per-frame buffers, descriptor sets and transients, which such a frame would read.
    /// - `slot` and this renderer must outlive the GPU's execution of the recorded frame
    ///   (the plan's features are kept alive by the slot).
    /// - Recorded frames must reach the queue in the order they were recorded, before any
    ///   later frame of this renderer is submitted: a frame that captures the environment
    ///   leaves the next frames to import the environment's images as written by it.
    pub unsafe fn record(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        plan: &FramePlan,
        slot: &mut FrameSlot,
        rec: &mut Recorder<'_>,
    ) -> Result<FrameReport> {
        self.run_frame(ctx, scene, plan, slot, |graph, cache| {
            graph.record(ctx, cache, rec)
        })
    }

    /// Prepares `slot` for a frame of `plan`, builds its graph and hands it to `run` (which
    /// submits or records it through the slot's cache).
    fn run_frame<T>(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        plan: &FramePlan,
        slot: &mut FrameSlot,
        run: impl FnOnce(FrameGraph<'_>, &mut GraphCache) -> Result<T>,
    ) -> Result<T> {
        let views = self.prepare(ctx, scene, plan, slot)?;
        let FrameSlot {
            data, cache, target, ..
        } = slot;
        let graph = plan.build(self, ctx, scene, data, target, &views)?;
        let out = run(graph, cache)?;
        if !views.captures.is_empty() {
            // Later frames see the capture: they run after this one on the queue, and their
            // barriers order them after it.
            self.scene.environment.mark_captured();
        }
        Ok(out)
    }

    /// Checks `scene`, `plan` and `slot` (a slot of another renderer is refused), writes
    /// the slot's frame data for them and makes any pipeline the frame needs that does not
    /// exist yet (the fogged ones, the first time a frame has fog; those for other kinds of
    /// light, the first time its lights have them); returns the views. [`render`](Self::render),
    /// [`submit`](Self::submit) and [`record`](Self::record) call it; a frame built by hand
    /// (see `examples/custom_pass.rs`) calls it first, then imports
    /// [`FrameSlot::frame_data`] into its graph.
    pub fn prepare(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        plan: &FramePlan,
        slot: &mut FrameSlot,
    ) -> Result<FrameViews> {
        self.claim(ctx, slot, plan)?;
        self.scene.check_scene(scene)?;
        let capture = self.scene.environment.capture_point();
        let views = plan.frame_views(scene, slot.target(), self.scene.clip_planes(), capture);
        if views.mirrors.iter().any(|m| m.depth_clamped) {
            log::warn!(
                "reflection depth {} is over the maximum {}: clamped",
                scene.reflections.depth,
                crate::scene::MAX_MIRROR_DEPTH
            );
        }
        plan.check(&views, self, slot.target())?;
        slot.data.write(scene, &self.scene, &views.all, plan.time)?;
        let (fogged, lights) = (slot.data.fogged(), slot.data.light_kinds());
        let cheap = views.all.iter().any(|v| v.cheap_shading);
        self.scene.prepare_pipelines(ctx, fogged, lights, cheap)?;
        if !scene.mirrors.is_empty() {
            self.mirror_pipelines(ctx)?;
        }
        Ok(views)
    }

    /// Refuses another renderer's slot, and gives a slot made before the last
    /// [`update_instances`](Self::update_instances) buffers for today's objects.
    fn claim(&self, ctx: &GpuContext, slot: &mut FrameSlot, plan: &FramePlan) -> Result<()> {
        if !self.owns(slot) {
            return Err(Error::ForeignFrameSlot);
        }
        // The slot's last submitted frame reads its buffers: it has finished when its
        // SubmittedFrame was waited for or dropped, but not if that was leaked. (A recorded
        // frame is the caller's to have waited for, as `record` says.)
        slot.cache.wait_in_flight()?;
        if slot.instances != self.instances {
            slot.data = FrameData::new(ctx, &self.scene, self.scene.object_count())?;
            slot.instances = self.instances;
        }
        // The plan's features (their pipelines) live as long as the frame may run.
        slot.features.clone_from(&plan.features);
        Ok(())
    }

    /// The graph of one frame of `plan` into `slot`, without running it (for `lightshow
    /// graph --dot`). Call [`prepare`](Self::prepare) first when the frame is to run.
    pub fn build_frame<'a>(
        &'a self,
        ctx: &GpuContext,
        scene: &'a Scene,
        plan: &'a FramePlan,
        slot: &'a FrameSlot,
    ) -> Result<FrameGraph<'a>> {
        if !self.owns(slot) {
            return Err(Error::ForeignFrameSlot);
        }
        let capture = self.scene.environment.capture_point();
        let views = plan.frame_views(scene, slot.target(), self.scene.clip_planes(), capture);
        plan.check(&views, self, slot.target())?;
        plan.build(self, ctx, scene, &slot.data, slot.target(), &views)
    }
}
