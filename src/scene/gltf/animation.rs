//! glTF animation sampling on the CPU: translation, rotation, scale and morph-weight
//! channels, with STEP, LINEAR (slerp for rotations) and CUBICSPLINE (Hermite, with the
//! tangents scaled by the key interval) interpolation. Before the first key a channel holds
//! its first value; after the last, its last.

use glam::{Quat, Vec3};

/// What a channel drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Property {
    /// The node's translation.
    Translation,
    /// The node's rotation (a unit quaternion x, y, z, w).
    Rotation,
    /// The node's scale.
    Scale,
    /// The node's mesh's morph weights.
    Weights,
}

/// How a channel interpolates between keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// The previous key's value.
    Step,
    /// Linear (spherical for rotations).
    Linear,
    /// Hermite spline with in and out tangents per key.
    CubicSpline,
}

/// One animated property of one node.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Index of the node.
    pub node: usize,
    /// What it drives.
    pub property: Property,
    /// How it interpolates.
    pub interpolation: Interpolation,
    /// Key times in seconds, increasing.
    pub times: Vec<f32>,
    /// Key values: `width` per key (three `width`-wide groups per key for CUBICSPLINE: the
    /// in-tangent, the value, the out-tangent).
    pub values: Vec<f32>,
    /// Values per key (3, 4, 3 or the number of morph targets).
    pub width: usize,
}

impl Channel {
    /// Key `k`'s value.
    fn value(&self, k: usize) -> &[f32] {
        let w = self.width;
        match self.interpolation {
            Interpolation::CubicSpline => &self.values[(3 * k + 1) * w..(3 * k + 2) * w],
            _ => &self.values[k * w..(k + 1) * w],
        }
    }

    /// The value at `time`.
    pub fn sample(&self, time: f32) -> Vec<f32> {
        let last = self.times.len() - 1;
        if time <= self.times[0] || last == 0 {
            return self.normalized(self.value(0).to_vec());
        }
        if time >= self.times[last] {
            return self.normalized(self.value(last).to_vec());
        }
        let k = self.times.partition_point(|&t| t <= time) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let s = (time - t0) / dt;
        let (a, b) = (self.value(k), self.value(k + 1));
        let out = match self.interpolation {
            Interpolation::Step => a.to_vec(),
            Interpolation::Linear if self.property == Property::Rotation => {
                let qa = Quat::from_xyzw(a[0], a[1], a[2], a[3]);
                let qb = Quat::from_xyzw(b[0], b[1], b[2], b[3]);
                qa.slerp(qb, s).to_array().to_vec()
            }
            Interpolation::Linear => a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect(),
            Interpolation::CubicSpline => {
                let w = self.width;
                let out_tangent = &self.values[(3 * k + 2) * w..(3 * k + 3) * w];
                let in_tangent = &self.values[(3 * (k + 1)) * w..(3 * (k + 1) + 1) * w];
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                (0..w)
                    .map(|c| h00 * a[c] + h10 * dt * out_tangent[c] + h01 * b[c] + h11 * dt * in_tangent[c])
                    .collect()
            }
        };
        self.normalized(out)
    }

    /// Rotations come out as unit quaternions.
    fn normalized(&self, mut v: Vec<f32>) -> Vec<f32> {
        if self.property == Property::Rotation {
            let q = Quat::from_xyzw(v[0], v[1], v[2], v[3]).normalize();
            v = q.to_array().to_vec();
        }
        v
    }
}

/// One animation: channels that play together.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Its name (may be empty).
    pub name: String,
    /// The channels.
    pub channels: Vec<Channel>,
}

impl Animation {
    /// The last key time of any channel.
    pub fn duration(&self) -> f32 {
        self.channels
            .iter()
            .filter_map(|c| c.times.last().copied())
            .fold(0.0, f32::max)
    }
}

/// A node's local transform, as an animation leaves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(
        interpolation: Interpolation,
        property: Property,
        times: Vec<f32>,
        values: Vec<f32>,
        width: usize,
    ) -> Channel {
        Channel {
            node: 0,
            property,
            interpolation,
            times,
            values,
            width,
        }
    }

    #[test]
    fn step_holds_and_linear_blends() {
        let step = channel(
            Interpolation::Step,
            Property::Translation,
            vec![0.0, 1.0],
            vec![0.0, 0.0, 0.0, 2.0, 4.0, 6.0],
            3,
        );
        assert_eq!(step.sample(0.9), vec![0.0, 0.0, 0.0]);
        assert_eq!(step.sample(1.0), vec![2.0, 4.0, 6.0]);
        let linear = Channel {
            interpolation: Interpolation::Linear,
            ..step.clone()
        };
        assert_eq!(linear.sample(0.25), vec![0.5, 1.0, 1.5]);
        assert_eq!(
            linear.sample(-1.0),
            vec![0.0, 0.0, 0.0],
            "before the first key: the first value"
        );
        assert_eq!(
            linear.sample(9.0),
            vec![2.0, 4.0, 6.0],
            "after the last: the last"
        );
    }

    #[test]
    fn rotations_slerp_along_the_arc() {
        let q0 = Quat::IDENTITY;
        // 270° one way is 90° the other: the short way is taken, through −45° at half time.
        let q1 = Quat::from_rotation_y(1.5 * std::f32::consts::PI);
        let values: Vec<f32> = q0.to_array().into_iter().chain(q1.to_array()).collect();
        let c = channel(
            Interpolation::Linear,
            Property::Rotation,
            vec![0.0, 2.0],
            values,
            4,
        );
        let half = c.sample(1.0);
        let q = Quat::from_xyzw(half[0], half[1], half[2], half[3]);
        let expected = Quat::from_rotation_y(-std::f32::consts::FRAC_PI_4);
        assert!(q.dot(expected).abs() > 1.0 - 1e-5, "{q}");
    }

    #[test]
    fn cubic_splines_pass_through_keys_with_their_tangents() {
        // One scalar: keys 0 → 1 over 2 s, out-tangent 1 at the first, in-tangent 0 at the
        // second: p(s) = h00·0 + h10·2·1 + h01·1 + h11·2·0.
        let c = channel(
            Interpolation::CubicSpline,
            Property::Weights,
            vec![0.0, 2.0],
            vec![9.0, 0.0, 1.0, 0.0, 1.0, 9.0],
            1,
        );
        assert_eq!(c.sample(0.0), vec![0.0]);
        assert_eq!(c.sample(2.0), vec![1.0]);
        let s = 0.5f32;
        let expected = (s * s * s - 2.0 * s * s + s) * 2.0 + (-2.0 * s * s * s + 3.0 * s * s);
        assert!((c.sample(1.0)[0] - expected).abs() < 1e-6);
    }
}
