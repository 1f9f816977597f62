//! A procedural daylight sky, Preetham, Shirley and Smits' analytic model ("A practical
//! analytic model for daylight", 1999): the Perez distribution of luminance and chromaticity
//! with coefficients from the atmosphere's turbidity, scaled to the zenith values of the
//! paper's fits, converted from CIE Yxy to linear sRGB. It is the default environment of a
//! glTF file that brings none (see [`crate::scene::gltf`]), as an equirectangular texture.
//! The sun itself is left out (a point light lights the model instead), and below the
//! horizon lies a grey ground.

use glam::{Vec2, Vec3, Vec4};

use super::{Texture, TextureEncoding, TexturePixels};

/// Perez's distribution: `(1 + A e^(B/cos θ))(1 + C e^(Dγ) + E cos² γ)`.
fn perez(c: [f32; 5], cos_theta: f32, gamma: f32) -> f32 {
    let [a, b, cc, d, e] = c;
    (1.0 + a * (b / cos_theta.max(0.01)).exp()) * (1.0 + cc * (d * gamma).exp() + e * gamma.cos().powi(2))
}

/// Linear sRGB radiance of the sky in direction `d` (unit) with the sun towards `sun`
/// (unit, above the horizon) and turbidity `t` (2: very clear to 10: hazy); the zenith has
/// luminance 1.
pub fn preetham(d: Vec3, sun: Vec3, t: f32) -> Vec3 {
    let theta_s = sun.y.clamp(0.0, 1.0).acos();
    let coefficients_y = [
        0.1787 * t - 1.4630,
        -0.3554 * t + 0.4275,
        -0.0227 * t + 5.3251,
        0.1206 * t - 2.5771,
        -0.0670 * t + 0.3703,
    ];
    let coefficients_x = [
        -0.0193 * t - 0.2592,
        -0.0665 * t + 0.0008,
        -0.0004 * t + 0.2125,
        -0.0641 * t - 0.8989,
        -0.0033 * t + 0.0452,
    ];
    let coefficients_yy = [
        -0.0167 * t - 0.2608,
        -0.0950 * t + 0.0092,
        -0.0079 * t + 0.2102,
        -0.0441 * t - 1.6537,
        -0.0109 * t + 0.0529,
    ];
    let (s, s2, s3) = (theta_s, theta_s * theta_s, theta_s * theta_s * theta_s);
    let xz = t * t * (0.00166 * s3 - 0.00375 * s2 + 0.00209 * s)
        + t * (-0.02903 * s3 + 0.06377 * s2 - 0.03202 * s + 0.00394)
        + (0.11693 * s3 - 0.21196 * s2 + 0.06052 * s + 0.25886);
    let yz = t * t * (0.00275 * s3 - 0.00610 * s2 + 0.00317 * s)
        + t * (-0.04214 * s3 + 0.08970 * s2 - 0.04153 * s + 0.00516)
        + (0.15346 * s3 - 0.26756 * s2 + 0.06670 * s + 0.26688);
    let cos_theta = d.y.max(0.001);
    let gamma = d.dot(sun).clamp(-1.0, 1.0).acos();
    let relative = |c: [f32; 5]| perez(c, cos_theta, gamma) / perez(c, 1.0, theta_s);
    let luminance = relative(coefficients_y);
    let x = xz * relative(coefficients_x);
    let y = yz * relative(coefficients_yy);
    // CIE Yxy to XYZ to linear sRGB (D65).
    let big_x = x * luminance / y;
    let big_z = (1.0 - x - y) * luminance / y;
    Vec3::new(
        3.2406 * big_x - 1.5372 * luminance - 0.4986 * big_z,
        -0.9689 * big_x + 1.8758 * luminance + 0.0415 * big_z,
        0.0557 * big_x - 0.2040 * luminance + 1.0570 * big_z,
    )
    .max(Vec3::ZERO)
}

/// The sky as a `width`×`width/2` equirectangular texture (the layout of
/// [`crate::reference::environment::equirect_uv`]), scaled by `exposure`; below the horizon
/// a ground of `ground` reflectance under the sky's average.
pub fn preetham_sky(width: u32, sun: Vec3, turbidity: f32, exposure: f32, ground: f32) -> Texture {
    let height = width / 2;
    let sun = sun.normalize();
    let direction = |x: u32, y: u32| {
        crate::reference::environment::equirect_direction(Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        ))
    };
    let mut sum = Vec3::ZERO;
    let mut weight = 0.0;
    let mut sky = vec![Vec3::ZERO; (width * height) as usize];
    for y in 0..height / 2 {
        for x in 0..width {
            let d = direction(x, y);
            let c = preetham(d, sun, turbidity) * exposure;
            sky[(y * width + x) as usize] = c;
            let w = d.y.max(0.0);
            sum += c * w;
            weight += w;
        }
    }
    let ground_colour = Vec3::splat((sum / weight.max(1e-6)).element_sum() / 3.0 * ground);
    let image = image::Rgba32FImage::from_fn(width, height, |x, y| {
        let c = if y < height / 2 {
            sky[(y * width + x) as usize]
        } else {
            ground_colour
        };
        image::Rgba(Vec4::from((c, 1.0)).to_array())
    });
    Texture {
        name: "Preetham sky".into(),
        pixels: TexturePixels::Rgba32F(std::sync::Arc::new(image)),
        encoding: TextureEncoding::Linear,
        sampler: crate::scene::DEFAULT_SAMPLER,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_zenith_has_unit_luminance_and_the_sky_is_blue_away_from_the_sun() {
        let sun = Vec3::new(0.3, 0.6, -0.74).normalize();
        let zenith = preetham(Vec3::Y, sun, 3.0);
        let luminance = 0.2126 * zenith.x + 0.7152 * zenith.y + 0.0722 * zenith.z;
        assert!((luminance - 1.0).abs() < 0.05, "zenith luminance {luminance}");
        let away = preetham(Vec3::new(-0.3, 0.4, 0.86).normalize(), sun, 3.0);
        assert!(away.z > away.x, "blue away from the sun: {away}");
        let near_sun = preetham((sun + Vec3::new(0.05, 0.0, 0.0)).normalize(), sun, 3.0);
        let l = |c: Vec3| 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
        assert!(l(near_sun) > l(away), "brighter around the sun");
    }

    #[test]
    fn the_texture_is_two_to_one_with_ground_below() {
        let t = preetham_sky(64, Vec3::new(0.0, 1.0, -1.0), 3.0, 1.0, 0.3);
        let TexturePixels::Rgba32F(img) = &t.pixels else {
            panic!("float")
        };
        assert_eq!(img.dimensions(), (64, 32));
        assert_eq!(img.get_pixel(3, 30), img.get_pixel(40, 20), "uniform ground");
        assert!(img.get_pixel(10, 2)[2] > 0.0);
    }
}
