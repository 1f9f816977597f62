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
