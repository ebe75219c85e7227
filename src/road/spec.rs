//! What a road is made of, in the physics' own types: how its height is produced, its
//! spectrum, its seed and its grid, with the rule between the method and the spectrum. A
//! model's adapter converts its FMI parameters into a [`RoadSpec`]; the terrain
//! (`crate::terrain::Terrain::new`) and the profile roads are built from it.

use super::{RoadSpectrum, W_ISO};
use crate::error::ParamError;
use crate::params::RoadMethod;

/// A road.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadSpec {
    /// How the height is produced.
    pub method: RoadMethod,
    /// The displacement spectrum (an ISO class already resolved into its values).
    pub spectrum: RoadSpectrum,
    /// Seed of the random road.
    pub seed: i32,
    /// Grid spacing of the profile roads and of the rigid wheel's envelope, m.
    pub dx_road: f64,
}

impl RoadSpec {
    /// The rule between the method and the spectrum: the Ornstein-Uhlenbeck roads (`ar1`,
    /// `time_filter`) have the slope -2 of the ISO classes and no other; the error names `w`,
    /// its value and what is allowed.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.spectrum.w != W_ISO
            && matches!(self.method, RoadMethod::Ar1 | RoadMethod::TimeFilter)
        {
            return Err(ParamError::new(
                "w",
                self.spectrum.w,
                format!(
                    "w = 2 with road_method {} (an Ornstein-Uhlenbeck profile has slope -2; use harmonic for other exponents)",
                    self.method.name()
                ),
            ));
        }
        Ok(())
    }

    /// The same road from another seed.
    pub fn with_seed(&self, seed: i32) -> RoadSpec {
        RoadSpec { seed, ..*self }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_ornstein_uhlenbeck_roads_need_the_iso_slope_and_the_error_names_the_method() {
        let road = |method, w| RoadSpec {
            method,
            spectrum: RoadSpectrum {
                gd_n0: 1e-4,
                w,
                n00: 0.011,
            },
            seed: 1,
            dx_road: 0.01,
        };
        for method in [RoadMethod::Ar1, RoadMethod::TimeFilter] {
            road(method, W_ISO).validate().expect("slope -2");
            let e = road(method, 2.5).validate().unwrap_err().to_string();
            assert!(e.contains("w = 2.5"), "{e}");
            assert!(
                e.contains(&format!("w = 2 with road_method {}", method.name())),
                "{e}"
            );
        }
        for method in [RoadMethod::Harmonic, RoadMethod::External] {
            road(method, 2.5).validate().expect("any slope");
        }
        assert_eq!(road(RoadMethod::Ar1, 2.0).with_seed(9).seed, 9);
    }
}
