//! Mirrors: the chapter's reflection vector and mirror matrix for any plane, and Lengyel's
//! oblique near plane re-derived for Vulkan's clip space (depth 0 to w).

use glam::{Mat4, Vec3, Vec4};

/// The reflection of direction `d` about unit normal `n`: `r = d − 2n(d·n)`.
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - 2.0 * n * d.dot(n)
}

/// The chapter's mirror matrix for the plane with unit normal `n` through point `v`:
///
/// ```text
/// | 1−2nx²   −2nx ny  −2nx nz  2(n·v)nx |
/// | −2nx ny  1−2ny²   −2ny nz  2(n·v)ny |
/// | −2nx nz  −2ny nz  1−2nz²   2(n·v)nz |
/// |    0        0        0        1     |
/// ```
pub fn mirror_matrix(n: Vec3, v: Vec3) -> Mat4 {
    let k = 2.0 * n.dot(v);
    Mat4::from_cols(
        Vec4::new(1.0 - 2.0 * n.x * n.x, -2.0 * n.x * n.y, -2.0 * n.x * n.z, 0.0),
        Vec4::new(-2.0 * n.x * n.y, 1.0 - 2.0 * n.y * n.y, -2.0 * n.y * n.z, 0.0),
        Vec4::new(-2.0 * n.x * n.z, -2.0 * n.y * n.z, 1.0 - 2.0 * n.z * n.z, 0.0),
        Vec4::new(k * n.x, k * n.y, k * n.z, 1.0),
    )
}

/// The mirror matrix of the plane `(n, d)` (points with `n·p + d = 0`, n unit).
pub fn mirror_matrix_of_plane(plane: Vec4) -> Mat4 {
    let n = plane.truncate();
    mirror_matrix(n, -n * plane.w)
}

/// Lengyel's oblique near plane for a Vulkan projection (view space looking down −z, clip
/// `z_c` from 0 at the near plane to `w_c` at the far one): a projection whose near plane is
/// `plane` (view space, `(n, d)`, keeping `n·p + d ≥ 0`), so what lies behind it is clipped
/// as depth below 0.
///
/// Derivation: the near plane is `z_c = 0`, so the third row becomes `a·C` for the plane C,
/// and the far plane `z_c = w_c` becomes `(a·C − row₄)·p = 0`. Choosing `a` so that plane
/// passes through the view-space point Q that the clip-space corner
/// `(sgn C'x, sgn C'y, 1, 1)` maps to (C' = P⁻ᵀ C) keeps the whole frustum in front of it:
/// `a = (row₄·Q)/(C·Q)`. Returns `None` unless the eye lies behind the plane by more than
/// `1e-4` (a reflected eye lies behind its mirror) with the kept side in view: as the plane
/// nears the eye the frustum degenerates (depth precision collapses as the near
/// plane meets the eye), and a clip distance must be used instead.
pub fn oblique_projection(projection: Mat4, plane: Vec4) -> Option<Mat4> {
    // The eye is the view-space origin, on the clipped side (d < 0) for a usable plane.
    if plane.w >= -1e-4 * plane.truncate().length() {
        return None;
    }
    let clip_plane = projection.inverse().transpose() * plane;
    let corner = Vec4::new(clip_plane.x.signum(), clip_plane.y.signum(), 1.0, 1.0);
    let q = projection.inverse() * corner;
    let row4 = projection.row(3);
    let a = row4.dot(q) / plane.dot(q);
    if !a.is_finite() || a <= 0.0 {
        return None;
    }
    let row3 = plane * a;
    let mut m = projection.transpose();
    m.z_axis = row3;
    Some(m.transpose())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planes() -> Vec<(Vec3, Vec3)> {
        vec![
            (Vec3::Y, Vec3::ZERO),
            (Vec3::Z, Vec3::new(0.0, 0.0, -3.0)),
            (Vec3::new(1.0, 2.0, -0.5).normalize(), Vec3::new(0.3, -1.0, 2.0)),
            (Vec3::new(-0.2, 0.1, 0.97).normalize(), Vec3::new(5.0, 4.0, -7.0)),
        ]
    }

    #[test]
    fn the_xz_plane_gives_the_chapters_diagonal() {
        let m = mirror_matrix(Vec3::Y, Vec3::ZERO);
        assert_eq!(m, Mat4::from_diagonal(Vec4::new(1.0, -1.0, 1.0, 1.0)));
    }

    #[test]
    fn mirror_matrices_are_involutions_that_fix_the_plane_and_flip_the_normal() {
        for (n, v) in planes() {
            let m = mirror_matrix(n, v);
            assert!((m * m).abs_diff_eq(Mat4::IDENTITY, 1e-5), "M·M = I for {n}");
            assert!((m.determinant() + 1.0).abs() < 1e-5, "det = −1 for {n}");
            let t1 = n.any_orthonormal_vector();
            let t2 = n.cross(t1);
            for p in [v, v + t1 * 2.0, v - t2 * 3.5 + t1] {
                assert!(
                    (m.transform_point3(p) - p).length() < 1e-5,
                    "{p} on the plane stays put"
                );
            }
            assert!((m.transform_vector3(n) + n).length() < 1e-6, "the normal flips");
            let off = v + n * 1.7 + t1;
            assert!((m.transform_point3(off) - (v - n * 1.7 + t1)).length() < 1e-5);
            let plane = n.extend(-n.dot(v));
            assert!(mirror_matrix_of_plane(plane).abs_diff_eq(m, 1e-6));
        }
    }

    #[test]
    fn the_reflection_vector() {
        assert_eq!(
            reflect(Vec3::new(1.0, -1.0, 0.0), Vec3::Y),
            Vec3::new(1.0, 1.0, 0.0)
        );
        let d = Vec3::new(0.3, -0.8, 0.5).normalize();
        let n = Vec3::new(0.1, 1.0, 0.2).normalize();
        let r = reflect(d, n);
        assert!((r.length() - 1.0).abs() < 1e-6 && (r.dot(n) + d.dot(n)).abs() < 1e-6);
    }

    #[test]
    fn an_oblique_near_plane_clips_behind_the_plane_and_keeps_the_far_plane() {
        let p = glam::camera::rh::proj::vulkan::perspective(1.0, 1.5, 0.1, 50.0);
        // A plane 3 units in front of the eye, tilted; keep what lies beyond it.
        let n = Vec3::new(0.2, -0.1, -1.0).normalize();
        let point = Vec3::new(0.0, 0.0, -3.0);
        let plane = n.extend(-n.dot(point));
        let m = oblique_projection(p, plane).expect("the eye is well in front of it");
        let depth = |x: Vec3| {
            let c = m * x.extend(1.0);
            c.z / c.w
        };
        let t = n.any_orthonormal_vector() * 0.5;
        assert!(
            depth(point).abs() < 1e-5,
            "on the plane: depth 0 (the near plane)"
        );
        assert!(depth(point + t).abs() < 1e-4);
        assert!(
            depth(point - n * 0.5) < 0.0,
            "between the eye and the plane: clipped"
        );
        let beyond = depth(point + n * 2.0);
        assert!(beyond > 0.0 && beyond <= 1.0, "beyond: kept, got {beyond}");
        // x and y (and w) are the original projection's.
        let x = Vec3::new(0.4, 0.3, -6.0);
        let (a, b) = (m * x.extend(1.0), p * x.extend(1.0));
        assert!((a.x - b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6 && (a.w - b.w).abs() < 1e-6);
        // Nothing in the original frustum beyond the plane goes past the far plane.
        for &cx in &[-1.0f32, 1.0] {
            for &cy in &[-1.0f32, 1.0] {
                let far = p.inverse().project_point3(Vec3::new(cx, cy, 1.0));
                assert!(
                    depth(far) <= 1.0 + 1e-4,
                    "far corner ({cx}, {cy}): {}",
                    depth(far)
                );
            }
        }
    }

    #[test]
    fn an_oblique_plane_through_the_eye_degenerates() {
        let p = glam::camera::rh::proj::vulkan::perspective(1.0, 1.0, 0.1, 50.0);
        assert!(
            oblique_projection(p, Vec4::new(0.0, 0.0, -1.0, 0.0)).is_none(),
            "through the eye"
        );
        assert!(
            oblique_projection(p, Vec4::new(0.0, 0.0, 1.0, -2.0)).is_none(),
            "facing away"
        );
    }
}
