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
