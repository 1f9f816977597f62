//! Environment mapping and refraction: Snell's law in vector form, Schlick's Fresnel, the
//! classic sphere map's two directions, and the equirectangular layout. Twins of
//! `glsl/include/environment.glsl`, `glsl/sphere_map.frag` and `glsl/equirect_to_cube.comp`.

use glam::{Vec2, Vec3};

/// Snell's law in vector form with GLSL `refract`'s conventions: `incident` points towards
/// the surface (unit), `n` is the unit normal on the incident side, `eta` = η1/η2. Returns
/// `None` under total internal reflection. The chapter writes the same with s pointing away
/// from the surface: `t = −n·sqrt(1 − η²(1 − (n·s)²)) − η(s − (n·s)n)`, which with
/// s = −incident is this formula.
pub fn refract(incident: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -n.dot(incident);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    (k >= 0.0).then(|| eta * incident + (eta * cos_i - k.sqrt()) * n)
}

/// The chapter's form, s pointing away from the surface (towards the viewer).
pub fn refract_chapter(s: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let ns = n.dot(s);
    let k = 1.0 - eta * eta * (1.0 - ns * ns);
    (k >= 0.0).then(|| -n * k.sqrt() - eta * (s - ns * n))
}

/// Schlick's approximation of the Fresnel reflectance at an interface between indices `n1`
/// and `n2`, for `cos_theta` the cosine of the angle of incidence (on the denser side's
/// transmitted angle when going from dense to thin, as the caller chooses).
pub fn schlick(cos_theta: f32, n1: f32, n2: f32) -> f32 {
    let r0 = ((n1 - n2) / (n1 + n2)).powi(2);
    r0 + (1.0 - r0) * (1.0 - cos_theta.clamp(0.0, 1.0)).powi(5)
}

/// What a refractive surface shows along `incident` at normal `n` entering a material of
/// index `ior` from air: the reflected and refracted directions and the Fresnel weight of the
/// reflection (1 under total internal reflection). Twin of `environment_refraction` in
/// `glsl/include/environment.glsl`.
pub fn refraction_split(incident: Vec3, n: Vec3, ior: f32) -> (Vec3, Option<Vec3>, f32) {
    let reflected = incident - 2.0 * n.dot(incident) * n;
    match refract(incident, n, 1.0 / ior) {
        None => (reflected, None, 1.0),
        Some(t) => {
            // Past the critical angle going into a thinner medium, Schlick takes the
            // transmitted angle's cosine.
            let cos = if ior >= 1.0 { -n.dot(incident) } else { -n.dot(t) };
            (reflected, Some(t), schlick(cos, 1.0, ior))
        }
    }
}

/// The classic sphere map's texture coordinates of reflection direction `r` (view space,
/// the viewer looking down −z): `m = 2·sqrt(rx² + ry² + (rz + 1)²)`, `(rx/m + ½, ry/m + ½)`,
/// with t growing downwards in the image as Vulkan's does.
pub fn sphere_map_uv(r: Vec3) -> Vec2 {
    let m = 2.0 * (r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)).sqrt();
    Vec2::new(r.x / m + 0.5, 0.5 - r.y / m)
}

/// The reflection direction a sphere map stores at `uv` (inside the unit disc), the inverse
/// of [`sphere_map_uv`]: the normal of a mirrored sphere seen from +z reflects the view
/// direction (0, 0, −1). `None` outside the disc.
pub fn sphere_map_direction(uv: Vec2) -> Option<Vec3> {
    let x = 2.0 * uv.x - 1.0;
    let y = 1.0 - 2.0 * uv.y;
    let r2 = x * x + y * y;
    if r2 > 1.0 {
        return None;
    }
    let n = Vec3::new(x, y, (1.0 - r2).sqrt());
    let v = Vec3::new(0.0, 0.0, -1.0);
    Some(v - 2.0 * n.dot(v) * n)
}

/// The equirectangular (latitude-longitude) coordinates of direction `d`: u runs with the
/// longitude from −Z (u = 0.5) through +X (0.75), v from straight up (0) to straight down (1).
pub fn equirect_uv(d: Vec3) -> Vec2 {
    let d = d.normalize();
    let longitude = d.x.atan2(-d.z);
    let latitude = d.y.clamp(-1.0, 1.0).asin();
    Vec2::new(
        0.5 + longitude / std::f32::consts::TAU,
        0.5 - latitude / std::f32::consts::PI,
    )
}

/// The unit direction at equirectangular coordinates `uv`: the inverse of [`equirect_uv`].
pub fn equirect_direction(uv: Vec2) -> Vec3 {
    let longitude = (uv.x - 0.5) * std::f32::consts::TAU;
    let latitude = (0.5 - uv.y) * std::f32::consts::PI;
    Vec3::new(
        latitude.cos() * longitude.sin(),
        latitude.sin(),
        -latitude.cos() * longitude.cos(),
    )
}

/// The direction of cube-map face `face` (Vulkan's layer order) at texture coordinates
/// `(s, t)` in [0, 1]: the inverse of the spec's face selection.
pub fn cube_direction(face: usize, s: f32, t: f32) -> Vec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    }
    .normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirect_direction_inverts_equirect_uv() {
        for (x, y) in [(0.1, 0.2), (0.5, 0.5), (0.75, 0.9), (0.3, 0.05)] {
            let uv = Vec2::new(x, y);
            let d = equirect_direction(uv);
            assert!((d.length() - 1.0).abs() < 1e-5);
            assert!((equirect_uv(d) - uv).length() < 1e-5, "{uv} -> {d}");
        }
    }
    use crate::reference::texture::cube_face;

    fn directions() -> impl Iterator<Item = Vec3> {
        (0..400).map(|i| {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / 400.0;
            let phi = i as f32 * 2.399_963;
            let r = (1.0 - y * y).sqrt();
            Vec3::new(r * phi.cos(), y, r * phi.sin())
        })
    }

    #[test]
    fn refraction_obeys_snells_law() {
        let n = Vec3::Y;
        for (n1, n2) in [(1.0, 1.5), (1.0, 4.0 / 3.0), (1.5, 1.0), (1.33, 1.0)] {
            let eta = n1 / n2;
            for k in 0..90 {
                let theta1 = (k as f32).to_radians();
                let incident = Vec3::new(theta1.sin(), -theta1.cos(), 0.0);
                match refract(incident, n, eta) {
                    Some(t) => {
                        assert!((t.length() - 1.0).abs() < 1e-5);
                        let sin2 = t.cross(-n).length();
                        assert!(
                            (n1 * theta1.sin() - n2 * sin2).abs() < 1e-5,
                            "η1 sin θ1 = η2 sin θ2 at {k}° ({n1} → {n2})"
                        );
                        assert!(t.dot(n) < 0.0, "the ray goes on through the surface");
                    }
                    None => {
                        let critical = (n2 / n1).asin();
                        assert!(
                            n1 > n2 && theta1 >= critical - 1e-4,
                            "TIR only past the critical angle"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn total_internal_reflection_begins_at_the_critical_angle() {
        let (n1, n2) = (1.5f32, 1.0f32);
        let critical = (n2 / n1).asin();
        let at = |theta: f32| refract(Vec3::new(theta.sin(), -theta.cos(), 0.0), Vec3::Y, n1 / n2);
        assert!(at(critical - 1e-3).is_some());
        assert!(at(critical + 1e-3).is_none());
        let (_, t, fresnel) = refraction_split(Vec3::new(0.9, -0.43589, 0.0), Vec3::Y, 1.0 / 1.5);
        assert!(t.is_none() && fresnel == 1.0, "TIR falls back to reflection");
    }

    #[test]
    fn the_chapters_signs_match_glsl_refract() {
        for d in directions() {
            let n = Vec3::new(0.2, 1.0, -0.3).normalize();
            if d.dot(n) >= 0.0 {
                continue;
            }
            let a = refract(d, n, 0.75);
            let b = refract_chapter(-d, n, 0.75);
            match (a, b) {
                (Some(a), Some(b)) => assert!((a - b).length() < 1e-5, "{d}"),
                (None, None) => {}
                _ => panic!("one form refracts {d} and the other does not"),
            }
        }
    }

    #[test]
    fn schlick_runs_from_r0_to_one() {
        let r0 = schlick(1.0, 1.0, 1.5);
        assert!((r0 - 0.04).abs() < 1e-6);
        assert!((schlick(0.0, 1.0, 1.5) - 1.0).abs() < 1e-6);
        assert!(schlick(0.5, 1.0, 1.5) > r0);
    }

    #[test]
    fn sphere_map_coordinates_invert() {
        for d in directions() {
            if d.z < -0.999 {
                continue; // the single point at the disc's rim
            }
            let uv = sphere_map_uv(d);
            let back = sphere_map_direction(uv).expect("inside the disc");
            assert!((back - d).length() < 1e-3, "{d} → {uv} → {back}");
        }
        assert_eq!(
            sphere_map_uv(Vec3::Z),
            Vec2::new(0.5, 0.5),
            "straight back at the viewer: the centre"
        );
        assert!(sphere_map_direction(Vec2::new(0.0, 0.0)).is_none());
    }

    #[test]
    fn cube_directions_invert_the_face_table() {
        for face in 0..6 {
            for (s, t) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7), (0.3, 0.95)] {
                let d = cube_direction(face, s, t);
                let (f, s2, t2) = cube_face(d).expect("a direction");
                assert_eq!(f, face);
                assert!(
                    (s2 - s).abs() < 1e-5 && (t2 - t).abs() < 1e-5,
                    "face {face} ({s}, {t})"
                );
            }
        }
    }

    #[test]
    fn equirect_axes() {
        assert!((equirect_uv(-Vec3::Z) - Vec2::new(0.5, 0.5)).length() < 1e-6);
        assert!((equirect_uv(Vec3::X) - Vec2::new(0.75, 0.5)).length() < 1e-6);
        assert!((equirect_uv(Vec3::Y).y).abs() < 1e-6);
        assert!((equirect_uv(-Vec3::Y).y - 1.0).abs() < 1e-6);
    }
}
