//! Planar mirrors: convex polygons that show the scene reflected in their plane, drawn with
//! the stencil technique (see `render::mirrors`), and how deep reflections of reflections go.

use glam::{Vec3, Vec4};

use super::SceneError;

/// The deepest recursion a scene may ask for; deeper requests are clamped (with a warning).
pub const MAX_MIRROR_DEPTH: u32 = 8;

/// A planar mirror.
#[derive(Debug, Clone, PartialEq)]
pub struct Mirror {
    /// Name, for error messages and pass names.
    pub name: String,
    /// A convex planar polygon in world space, counter-clockwise seen from the reflecting
    /// side (its normal, by the right-hand rule, points to the viewer who sees the reflection).
    pub outline: Vec<Vec3>,
    /// Linear RGB the reflection is multiplied by: a real mirror darkens and greens slightly.
    pub tint: Vec3,
    /// Fraction of the light the mirror absorbs, in [0, 1]: the reflection is scaled by
    /// `1 − absorption` on top of the tint.
    pub absorption: f32,
}

impl Mirror {
    /// A rectangle centred on `centre` with half-size vectors `right` and `up` (the
    /// reflecting side faces `right × up`), with a faint green tint.
    pub fn rectangle(name: &str, centre: Vec3, right: Vec3, up: Vec3) -> Self {
        Self {
            name: name.to_string(),
            outline: vec![
                centre - right - up,
                centre + right - up,
                centre + right + up,
                centre - right + up,
            ],
            tint: Vec3::new(0.92, 0.97, 0.93),
            absorption: 0.05,
        }
    }

    /// The unit normal of the reflecting side (Newell's method, robust for any polygon).
    pub fn normal(&self) -> Vec3 {
        let mut n = Vec3::ZERO;
        for (i, a) in self.outline.iter().enumerate() {
            let b = self.outline[(i + 1) % self.outline.len()];
            n += Vec3::new(
                (a.y - b.y) * (a.z + b.z),
                (a.z - b.z) * (a.x + b.x),
                (a.x - b.x) * (a.y + b.y),
            );
        }
        n.normalize_or_zero()
    }

    /// The centroid of the outline's vertices.
    pub fn centre(&self) -> Vec3 {
        self.outline.iter().copied().sum::<Vec3>() / self.outline.len().max(1) as f32
    }

    /// The mirror's plane `(n, d)`: `n·p + d` is positive on the reflecting side.
    pub fn plane(&self) -> Vec4 {
        let n = self.normal();
        n.extend(-n.dot(self.centre()))
    }

    /// The colour factor the reflection is multiplied by: `tint · (1 − absorption)`.
    pub fn reflectance(&self) -> Vec3 {
        self.tint * (1.0 - self.absorption)
    }

    /// Checks the outline (at least 3 finite vertices, an area, planar, convex) and the
    /// tint and absorption.
    pub fn validate(&self) -> Result<(), SceneError> {
        let bad = |problem: String| {
            Err(SceneError::Mirror {
                mirror: self.name.clone(),
                problem,
            })
        };
        let points = &self.outline;
        if points.len() < 3 {
            return bad(format!(
                "its outline has {} vertices; a polygon needs 3",
                points.len()
            ));
        }
        if points.iter().any(|p| !p.is_finite()) {
            return bad("an outline vertex is not finite".into());
        }
        let size = points
            .iter()
            .flat_map(|a| points.iter().map(move |b| (*a - *b).length()))
            .fold(0.0, f32::max);
        let n = self.normal();
        // Twice the polygon's area is the length of Newell's sum; relative to its size.
        let area = {
            let mut s = Vec3::ZERO;
            for (i, a) in points.iter().enumerate() {
                s += a.cross(points[(i + 1) % points.len()]);
            }
            s.length() / 2.0
        };
        if n == Vec3::ZERO || area <= 1e-6 * size * size {
            return bad("its outline is degenerate (no area: repeated or collinear vertices)".into());
        }
        let centre = self.centre();
        let off_plane = points
            .iter()
            .map(|p| n.dot(*p - centre).abs())
            .fold(0.0, f32::max);
        if off_plane > 1e-4 * size.max(1.0) {
            return bad(format!(
                "its outline is not planar: a vertex lies {off_plane} from the plane of the others"
            ));
        }
        for i in 0..points.len() {
            let (a, b, c) = (
                points[i],
                points[(i + 1) % points.len()],
                points[(i + 2) % points.len()],
            );
            if (b - a).cross(c - b).dot(n) < -1e-6 * size * size {
                return bad(format!(
                    "its outline is not convex (or not counter-clockwise seen from its front) at vertex {}",
                    (i + 1) % points.len()
                ));
            }
        }
        if !self.tint.is_finite() || self.tint.min_element() < 0.0 {
            return bad(format!("tint {} must be finite and ≥ 0", self.tint));
        }
        if !(0.0..=1.0).contains(&self.absorption) {
            return bad(format!("absorption {} must be in [0, 1]", self.absorption));
        }
        Ok(())
    }
}

/// How a scene's mirrors recurse.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Reflections {
    /// How many reflections deep (0: mirrors show their tint, no reflection; 1: the scene
    /// in each mirror; N: mirrors seen in mirrors, N levels down). Clamped to
    /// [`MAX_MIRROR_DEPTH`].
    pub depth: u32,
    /// The most reflected views one frame draws; mirrors past it show their tint. With k
    /// mirrors that see each other the views grow as k^depth.
    pub max_views: usize,
    /// Shade reflected objects per vertex (Gouraud) instead of per pixel: cheaper.
    pub cheap_shading: bool,
}

impl Default for Reflections {
    /// One level, at most 32 reflected views, full shading.
    fn default() -> Self {
        Self {
            depth: 1,
            max_views: 32,
            cheap_shading: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall() -> Mirror {
        Mirror::rectangle("wall", Vec3::new(0.0, 1.0, -2.0), Vec3::X, Vec3::Y * 0.5)
    }

    #[test]
    fn a_rectangle_faces_right_cross_up() {
        let m = wall();
        assert!((m.normal() - Vec3::Z).length() < 1e-6);
        assert!((m.plane() - Vec4::new(0.0, 0.0, 1.0, 2.0)).length() < 1e-6);
        assert!(m.validate().is_ok());
    }

    #[test]
    fn bad_outlines_name_the_mirror() {
        let message = |m: &Mirror| m.validate().expect_err("refused").to_string();
        let mut m = wall();
        m.outline.truncate(2);
        assert!(message(&m).contains("`wall`") && message(&m).contains("3"));
        let mut m = wall();
        m.outline = vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        assert!(message(&m).contains("degenerate"));
        let mut m = wall();
        m.outline[2].z += 0.3;
        assert!(message(&m).contains("not planar"));
        let mut m = wall();
        m.outline = vec![
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 0.4, 0.0),
            Vec3::new(2.0, 2.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ];
        assert!(message(&m).contains("not convex"));
        let mut m = wall();
        m.absorption = 1.5;
        assert!(message(&m).contains("absorption"));
        let mut m = wall();
        m.outline[0].x = f32::NAN;
        assert!(message(&m).contains("not finite"));
    }
}
