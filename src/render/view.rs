//! Views: a camera, and how the scene is drawn through it. A mirror level or a cube face is
//! just another view; all views of a frame live in one buffer, addressed by index.

use glam::{Mat3, Mat4, Vec3, Vec4};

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

/// A face of a cube map, in Vulkan's layer order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CubeFace {
    /// +X, layer 0.
    PositiveX,
    /// -X, layer 1.
    NegativeX,
    /// +Y, layer 2.
    PositiveY,
    /// -Y, layer 3.
    NegativeY,
    /// +Z, layer 4.
    PositiveZ,
    /// -Z, layer 5.
    NegativeZ,
}

impl CubeFace {
    /// The six faces, in layer order.
    pub const ALL: [Self; 6] = [
        Self::PositiveX,
        Self::NegativeX,
        Self::PositiveY,
        Self::NegativeY,
        Self::PositiveZ,
        Self::NegativeZ,
    ];

    /// `+X` … `-Z`.
    pub fn label(self) -> &'static str {
        ["+X", "-X", "+Y", "-Y", "+Z", "-Z"][self as usize]
    }

    /// The array layer holding this face.
    pub fn layer(self) -> u32 {
        self as u32
    }

    /// The face's major axis (the direction its centre looks along).
    pub fn forward(self) -> Vec3 {
        self.basis().0
    }

    /// (forward, right, up): the world directions of the face's centre, its +s (column)
    /// axis and its -t (row) axis, from the spec's cube-map face table (sc, tc per face).
    fn basis(self) -> (Vec3, Vec3, Vec3) {
        match self {
            Self::PositiveX => (Vec3::X, -Vec3::Z, Vec3::Y),
            Self::NegativeX => (-Vec3::X, Vec3::Z, Vec3::Y),
            Self::PositiveY => (Vec3::Y, Vec3::X, -Vec3::Z),
            Self::NegativeY => (-Vec3::Y, Vec3::X, Vec3::Z),
            Self::PositiveZ => (Vec3::Z, Vec3::X, Vec3::Y),
            Self::NegativeZ => (-Vec3::Z, -Vec3::X, Vec3::Y),
        }
    }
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
    /// Draws are further limited to this rectangle (a mirror's bounds on screen); `None`:
    /// the viewport.
    pub scissor: Option<Viewport>,
    /// Shade per vertex instead of per pixel (cheaper; for reflections).
    pub cheap_shading: bool,
    /// Skip the materials that show the environment (the views that capture it).
    pub skip_environment_users: bool,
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
            scissor: None,
            cheap_shading: false,
            skip_environment_users: false,
        }
    }

    /// `camera` drawn into `viewport` (with the viewport's aspect ratio).
    pub fn in_viewport(camera: &Camera, viewport: Viewport) -> Self {
        Self {
            viewport: Some(viewport),
            ..Self::of_camera(camera, viewport.width, viewport.height)
        }
    }

    /// What a cube map sampled with direction `d` from `eye` must show in direction `d`,
    /// rendered into `face`'s layer: a 90° square frustum along the face's axis. The spec's
    /// face table makes each face's (column, row) axes left-handed with its direction, so the
    /// view is a reflection and its front faces wind clockwise.
    pub fn cube_face(eye: Vec3, face: CubeFace, near: f32, far: f32) -> Self {
        let (forward, right, up) = face.basis();
        let rotation = Mat3::from_cols(right, up, -forward).transpose();
        Self {
            view: Mat4::from_mat3(rotation) * Mat4::from_translation(-eye),
            projection: glam::camera::rh::proj::vulkan::perspective(
                std::f32::consts::FRAC_PI_2,
                1.0,
                near,
                far,
            ),
            eye,
            clip_plane: None,
            front_face: FrontFace::Clockwise,
            stencil: None,
            viewport: None,
            scissor: None,
            cheap_shading: false,
            skip_environment_users: false,
        }
    }

    /// The same view, capturing the environment: the materials that show it are skipped.
    pub fn capturing_environment(self) -> Self {
        Self {
            skip_environment_users: true,
            ..self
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::texture::cube_face;

    #[test]
    fn cube_face_views_put_each_direction_where_the_sampler_looks() {
        // Directions spread over the sphere (a Fibonacci lattice): each must project, in
        // its face's view, to the (s, t) the spec's cube-map table gives it.
        let n = 500;
        for i in 0..n {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let phi = i as f32 * 2.399_963;
            let r = (1.0 - y * y).sqrt();
            let direction = Vec3::new(r * phi.cos(), y, r * phi.sin());
            let Some((face, s, t)) = cube_face(direction) else {
                continue;
            };
            let eye = Vec3::new(0.5, -1.0, 2.0);
            let view = View::cube_face(eye, CubeFace::ALL[face], 0.1, 10.0);
            let clip = view.view_projection() * (eye + direction * 3.0).extend(1.0);
            assert!(clip.w > 0.0, "{direction} is behind face {face}");
            let ndc = clip.truncate() / clip.w;
            let expected = (2.0 * s - 1.0, 2.0 * t - 1.0);
            assert!(
                (ndc.x - expected.0).abs() < 1e-4 && (ndc.y - expected.1).abs() < 1e-4,
                "{direction} on face {face}: ndc ({}, {}), the sampler reads ({}, {})",
                ndc.x,
                ndc.y,
                expected.0,
                expected.1
            );
            assert!((0.0..=1.0).contains(&ndc.z));
        }
    }

    #[test]
    fn cube_face_views_are_reflections() {
        for face in CubeFace::ALL {
            let view = View::cube_face(Vec3::ZERO, face, 0.1, 10.0);
            assert!(view.view.determinant() < 0.0, "{face:?}");
            assert_eq!(view.front_face, FrontFace::Clockwise);
            assert_eq!(CubeFace::ALL[face.layer() as usize], face);
        }
    }
}
