use glam::{Mat4, Vec3};

/// A perspective camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Up direction.
    pub up: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
    /// An orthographic camera's half height (glTF's `ymag`); `None`: perspective with
    /// `fov_y`.
    pub orthographic: Option<f32>,
}

impl Camera {
    /// World-to-view (right-handed, looking down -Z).
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }

    /// View-to-clip for Vulkan: Y down, depth 0 (near) to 1 (far).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        match self.orthographic {
            None => glam::camera::rh::proj::vulkan::perspective(self.fov_y, aspect, self.near, self.far),
            Some(half_height) => {
                let half_width = half_height * aspect;
                glam::camera::rh::proj::vulkan::orthographic(
                    -half_width,
                    half_width,
                    -half_height,
                    half_height,
                    self.near,
                    self.far,
                )
            }
        }
    }

    /// World-to-clip.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An orthographic camera sees ±half_height·aspect across and ±half_height up: the
    /// corners of that rectangle land on the corners of clip space (Vulkan: y down).
    #[test]
    fn orthographic_views_span_the_aspect() {
        let camera = Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 1.0,
            near: 0.1,
            far: 10.0,
            orthographic: Some(1.5),
        };
        let clip = camera.projection(2.0) * camera.view();
        for (world, ndc) in [
            (Vec3::new(3.0, 1.5, 0.0), (1.0, -1.0)),
            (Vec3::new(-3.0, -1.5, 0.0), (-1.0, 1.0)),
            (Vec3::new(1.5, 0.75, 0.0), (0.5, -0.5)),
        ] {
            let p = clip * world.extend(1.0);
            let (x, y) = (p.x / p.w, p.y / p.w);
            assert!(
                (x - ndc.0).abs() < 1e-5 && (y - ndc.1).abs() < 1e-5,
                "{world} -> ({x}, {y}), not {ndc:?}"
            );
        }
    }
}

/// The world axis that is up, for framing, orbits and turntables (F3D's `--up`) and for
/// the environment's orientation: glTF is +Y up; CAD and many scanned models are +Z up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum UpAxis {
    /// +Y up; the front camera looks down −Z (from +Z).
    #[default]
    Y,
    /// +Z up; the front camera looks down +Y (from −Y).
    Z,
}

impl UpAxis {
    /// The up direction.
    pub fn up(self) -> Vec3 {
        match self {
            Self::Y => Vec3::Y,
            Self::Z => Vec3::Z,
        }
    }

    /// From the target towards a camera at yaw 0 and pitch 0: F3D's front, whose view
    /// direction is up × right with right = +X.
    pub fn front(self) -> Vec3 {
        match self {
            Self::Y => Vec3::Z,
            Self::Z => Vec3::NEG_Y,
        }
    }

    /// From the target towards a camera `yaw` degrees about the up axis (90: from +X) and
    /// `pitch` degrees above the horizontal (clamped just short of ±90°).
    pub fn orbit_direction(self, yaw: f32, pitch: f32) -> Vec3 {
        let (yaw, pitch) = (yaw.to_radians(), pitch.to_radians().clamp(-1.55, 1.55));
        (Vec3::X * yaw.sin() + self.front() * yaw.cos()) * pitch.cos() + self.up() * pitch.sin()
    }

    /// The rotation from this world into the environment's own frame, whose up is +Y (an
    /// equirectangular image's top row, a cube's +Y face): the identity for +Y; for +Z,
    /// (x, y, z) → (x, z, −y), so world +Z is the environment's +Y and the front (−Y) its +Z.
    pub fn to_environment(self) -> glam::Mat3 {
        match self {
            Self::Y => glam::Mat3::IDENTITY,
            Self::Z => glam::Mat3::from_cols(Vec3::X, Vec3::NEG_Z, Vec3::Y),
        }
    }
}

#[cfg(test)]
mod up_axis_tests {
    use super::*;

    #[test]
    fn up_axes_turn_the_world_into_the_environment_frame() {
        for up in [UpAxis::Y, UpAxis::Z] {
            let m = up.to_environment();
            // A rotation (no mirror) taking up to +Y and the front to +Z.
            assert!((m.determinant() - 1.0).abs() < 1e-6, "{up:?}");
            assert!((m * up.up() - Vec3::Y).length() < 1e-6, "{up:?}");
            assert!((m * up.front() - Vec3::Z).length() < 1e-6, "{up:?}");
            // Yaw 0 is the front, yaw 90 is +X, and the pitch tilts towards up.
            assert!((up.orbit_direction(0.0, 0.0) - up.front()).length() < 1e-6);
            assert!((up.orbit_direction(90.0, 0.0) - Vec3::X).length() < 1e-6);
            assert!(up.orbit_direction(0.0, 60.0).dot(up.up()) > 0.86);
        }
        // F3D's front: the view direction up × right, right = +X.
        assert_eq!(UpAxis::Z.front(), -(Vec3::Z.cross(Vec3::X)));
        assert_eq!(UpAxis::Y.front(), -(Vec3::Y.cross(Vec3::X)));
    }
}
