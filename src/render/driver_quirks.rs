//! Production defaults a driver's known defects change. Each quirk names the defect in the
//! conformance suite's known-defects list that measured it (`lightshow-conform` checks that
//! the two agree on driver and versions, and its `texture_anisotropy_quality` case checks the
//! resulting choice on every device it runs on).

use crate::gpu::DeviceInfo;

/// A driver whose filtering is measured to be worse than the alternative.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DriverQuirk {
    /// The known defect's id in the conformance suite's list.
    pub defect: &'static str,
    /// `driverID` without its prefix, e.g. `MESA_LLVMPIPE`.
    pub driver_id: &'static str,
    /// Driver versions (a semver requirement over the version in `driverInfo`).
    pub versions: &'static str,
}

impl DriverQuirk {
    /// Whether `device`'s driver is one this quirk is known on.
    pub fn applies(&self, device: &DeviceInfo) -> bool {
        let version_matches = match (semver::VersionReq::parse(self.versions), device.driver_version()) {
            (Ok(req), Some(version)) => req.matches(&version),
            _ => false,
        };
        device.driver_id == self.driver_id && version_matches
    }
}

/// Drivers whose anisotropic filtering is worse than plain trilinear: on lavapipe 22.3 it is
/// blurrier on round footprints (22.4 codes from trilinear where the two should agree) and
/// further from the spec's scheme at grazing angles (18.4 codes against trilinear's 8.4).
pub const ANISOTROPY_WORSE_THAN_TRILINEAR: &[DriverQuirk] = &[
    DriverQuirk {
        defect: "lavapipe-anisotropy-round-footprint",
        driver_id: "MESA_LLVMPIPE",
        versions: ">=22.3.0, <22.4.0",
    },
    DriverQuirk {
        defect: "lavapipe-anisotropy-grazing-blur",
        driver_id: "MESA_LLVMPIPE",
        versions: ">=22.3.0, <22.4.0",
    },
];

/// The anisotropy to use unless told: 16, or 1 (plain trilinear) on a driver of
/// [`ANISOTROPY_WORSE_THAN_TRILINEAR`] (there it is also nearer the plane supersampled on the
/// CPU, 10.6 codes against 11.6, for 1/1.6 of the frame time). Returns the value and the
/// defect that chose it.
pub fn default_anisotropy(device: &DeviceInfo) -> (f32, Option<&'static str>) {
    match ANISOTROPY_WORSE_THAN_TRILINEAR.iter().find(|q| q.applies(device)) {
        Some(quirk) => (1.0, Some(quirk.defect)),
        None => (16.0, None),
    }
}
