//! A scene's bounds as drawn: each object's mesh deformed (morph weights, then skin) as the
//! vertex shader deforms it, placed by its transform. Framing uses them, so that a posed
//! model is framed as it stands, not as it rests.

use glam::Vec3;

use super::Scene;

impl Scene {
    /// The world-space bounds of every object as drawn, or `None` with no vertex at all.
    pub fn world_bounds(&self) -> Option<(Vec3, Vec3)> {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for (i, object) in self.objects.iter().enumerate() {
            let mesh = &self.meshes[object.mesh];
            let deformed = self
                .deformations
                .iter()
                .find(|d| d.object == i)
                .map(|d| crate::reference::deform::deform(mesh, d));
            for v in &deformed.as_ref().unwrap_or(mesh).vertices {
                let p = object.transform.transform_point3(v.position);
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo.x <= hi.x).then_some((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use glam::{Mat4, Vec3};

    use crate::scene::{Camera, Deformation, Material, Mesh, MorphTarget, Object, Scene};

    #[test]
    fn bounds_follow_transforms_and_morphs() {
        let mut mesh = Mesh::cube(2.0);
        // One target moving every vertex up by 3.
        let n = mesh.vertices.len();
        mesh.morph_targets.push(MorphTarget {
            positions: vec![Vec3::new(0.0, 3.0, 0.0); n],
            normals: Vec::new(),
            tangents: Vec::new(),
        });
        let mut scene = Scene {
            meshes: vec![mesh],
            materials: vec![Material::coloured(glam::Vec4::ONE)],
            objects: vec![Object {
                mesh: 0,
                material: 0,
                transform: Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)),
            }],
            ..Scene::with_camera(Camera {
                eye: Vec3::new(0.0, 0.0, 5.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_y: 1.0,
                near: 0.1,
                far: 100.0,
                orthographic: None,
            })
        };
        let (lo, hi) = scene.world_bounds().unwrap();
        assert!((lo - Vec3::new(9.0, -1.0, -1.0)).length() < 1e-6, "{lo}");
        assert!((hi - Vec3::new(11.0, 1.0, 1.0)).length() < 1e-6, "{hi}");
        scene.deformations.push(Deformation {
            object: 0,
            joint_matrices: Vec::new(),
            morph_weights: vec![0.5],
        });
        let (lo, hi) = scene.world_bounds().unwrap();
        assert!(
            (lo.y - 0.5).abs() < 1e-6 && (hi.y - 2.5).abs() < 1e-6,
            "{lo} {hi}"
        );
        // A flat mesh: zero extent along an axis is still bounds.
        scene.deformations.clear();
        scene.objects[0].transform = Mat4::from_scale(Vec3::new(0.0, 1.0, 1.0));
        let (lo, hi) = scene.world_bounds().expect("a flattened cube has bounds");
        assert!(lo.x == 0.0 && hi.x == 0.0 && hi.y - lo.y > 1.9, "{lo} {hi}");
        scene.objects.clear();
        assert_eq!(scene.world_bounds(), None);
    }
}
