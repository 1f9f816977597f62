//! Views: a camera, and how the scene is drawn through it. A mirror level or a cube face is
//! just another view; all views of a frame live in one buffer, addressed by index.

use glam::{Mat4, Vec3, Vec4};

use super::layouts::GpuView;
use crate::gpu::{FrontFace, RasterState, StencilState};
use crate::scene::Camera;

/// A rectangle of the target, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Viewport {
    /// Left edge.
    pub x: u32,
    /// Top edge.
    pub y: u32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

/// One view of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// World to view.
    pub view: Mat4,
    /// View to clip (Vulkan: y down, depth 0..1).
    pub projection: Mat4,
    /// The eye, in world space (lighting and, later, fog measure from it).
    pub eye: Vec3,
    /// A world-space plane `(n, d)`: what lies where `n·p + d < 0` is clipped away.
    pub clip_plane: Option<Vec4>,
    /// The winding that faces the viewer: clockwise for a reflected view.
    pub front_face: FrontFace,
    /// Draw only where the stencil passes this test (and update it as it says).
    pub stencil: Option<StencilState>,
    /// The part of the target drawn into; `None`: all of it.
    pub viewport: Option<Viewport>,
}

impl View {
    /// `camera` seen through a `width`×`height` target (its aspect ratio).
    pub fn of_camera(camera: &Camera, width: u32, height: u32) -> Self {
        Self {
            view: camera.view(),
            projection: camera.projection(width as f32 / height.max(1) as f32),
            eye: camera.eye,
            clip_plane: None,
            front_face: FrontFace::CounterClockwise,
            stencil: None,
            viewport: None,
        }
    }

    /// `camera` drawn into `viewport` (with the viewport's aspect ratio).
    pub fn in_viewport(camera: &Camera, viewport: Viewport) -> Self {
        Self {
            viewport: Some(viewport),
            ..Self::of_camera(camera, viewport.width, viewport.height)
        }
    }

    /// The same view, clipping away what lies behind `plane` (`(n, d)`, keeping `n·p + d ≥ 0`).
    pub fn with_clip_plane(self, plane: Vec4) -> Self {
        Self {
            clip_plane: Some(plane),
            ..self
        }
    }

    /// The same view with the other winding facing the viewer (what a reflection needs).
    pub fn with_front_face_flipped(self) -> Self {
        Self {
            front_face: self.front_face.flipped(),
            ..self
        }
    }

    /// The same view, drawn only where `stencil` passes.
    pub fn with_stencil(self, stencil: StencilState) -> Self {
        Self {
            stencil: Some(stencil),
            ..self
        }
    }

    /// World to clip.
    pub fn view_projection(&self) -> Mat4 {
        self.projection * self.view
    }

    /// The rasterization state of opaque geometry drawn through this view: back faces
    /// culled against the view's front face, depth LESS with writes, its stencil test.
    pub fn raster_state(&self) -> RasterState {
        RasterState {
            front_face: self.front_face,
            stencil: self.stencil,
            ..RasterState::OPAQUE
        }
    }

    pub(crate) fn gpu(&self) -> GpuView {
        GpuView {
            view_proj: self.view_projection(),
            view: self.view,
            eye: self.eye,
            clip_plane: self.clip_plane,
        }
    }
}
