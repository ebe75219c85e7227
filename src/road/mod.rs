//! Terrain roughness `q(X)` (MODEL.md section 4).
//!
//! ISO 8608 displacement spectra and four ways to turn them into a road:
//!
//! - [`Ar1Road`]: exact Ornstein-Uhlenbeck (AR(1)) profile on a distance grid (the default);
//! - [`HarmonicRoad`]: sum of ~1000 jittered cosines, tabulated lazily;
//! - [`TimeFilterRoad`]: the paper's eq. 18 (corrected), a filter in time that depends on the step;
//! - [`WheelEnvelope`]: the road seen by a rigid wheel of finite radius, over any [`Profile`].
//!
//! [`welch_psd`] estimates a one-sided displacement PSD to verify the generators.
//!
//! Every generator is keyed by a seed through the counter-based [`gaussian`] generator, so the
//! same seed gives the same terrain bit for bit at any speed, step or access order.
//!
//! Non-finite distances never panic: every `height(x)` returns `f64::NAN` for a non-finite `x`
//! (and for `|x|` beyond the documented grid range), so a bad input shows up downstream.

mod ar1;
mod block_cache;
mod envelope;
mod harmonic;
mod rng;
pub mod spec;
mod time_filter;
mod welch;

pub use ar1::{Ar1Road, MAX_NODE};
pub use envelope::WheelEnvelope;
pub use harmonic::{HARMONIC_N_MAX, HARMONIC_N_MIN, HarmonicRoad};
pub use rng::{gaussian, uniform};
pub use spec::RoadSpec;
pub use time_filter::TimeFilterRoad;
pub use welch::welch_psd;

/// Reference spatial frequency of ISO 8608, cycle/m.
pub const N0: f64 = 0.1;

/// Default lower cut-off frequency of the AR(1)/OU profile (MODEL.md), cycle/m.
pub const N00_DEFAULT: f64 = 0.011;

/// ISO 8608 waviness exponent of the standard classes, -.
pub const W_ISO: f64 = 2.0;

/// ISO 8608 road class (geometric-mean `Gd(n0)` of each class), or a user-defined spectrum
/// (generated from the FMU's enumeration type `RoadClass`).
pub use crate::model_description::enums::RoadClass;

impl RoadClass {
    /// Geometric-mean `Gd(n0)` of the class in m^3 (A 16e-6 ... H 262144e-6), `None` for `Custom`.
    pub fn gd_n0(self) -> Option<f64> {
        let k = match self {
            RoadClass::A => 0,
            RoadClass::B => 1,
            RoadClass::C => 2,
            RoadClass::D => 3,
            RoadClass::E => 4,
            RoadClass::F => 5,
            RoadClass::G => 6,
            RoadClass::H => 7,
            RoadClass::Custom => return None,
        };
        Some(16e-6 * f64::from(4u32.pow(k)))
    }
}

/// ISO 8608 displacement spectrum `Gd(n) = gd_n0*(n/N0)^(-w)` with the OU lower cut-off `n00`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadSpectrum {
    /// Displacement PSD at the reference frequency `N0`, m^3.
    pub gd_n0: f64,
    /// Waviness exponent, - (2 for the ISO classes).
    pub w: f64,
    /// Lower cut-off spatial frequency of the AR(1)/OU profile and time filter, cycle/m.
    pub n00: f64,
}

impl RoadSpectrum {
    /// Spectrum of an ISO class with `w = 2` and cut-off `n00` (cycle/m); `None` for `Custom`.
    pub fn iso(class: RoadClass, n00: f64) -> Option<Self> {
        class.gd_n0().map(|gd_n0| RoadSpectrum {
            gd_n0,
            w: W_ISO,
            n00,
        })
    }

    /// Spectrum of `class` with cut-off `n00` (cycle/m); for `Custom`, the given `gd_n0` (m^3)
    /// and `w`.
    pub fn of_class(class: RoadClass, gd_n0: f64, w: f64, n00: f64) -> Self {
        Self::iso(class, n00).unwrap_or(RoadSpectrum { gd_n0, w, n00 })
    }

    /// Target one-sided displacement PSD `Gd(n) = gd_n0*(n/N0)^(-w)` at `n` cycle/m, m^3.
    /// Defined for finite `n > 0`; any other `n` returns `f64::NAN`.
    pub fn psd(&self, n: f64) -> f64 {
        if n > 0.0 && n.is_finite() {
            self.gd_n0 * crate::math::powf(n / N0, -self.w)
        } else {
            f64::NAN
        }
    }

    /// Stationary standard deviation of the AR(1)/OU profile, m: `sqrt(pi*gd_n0*N0^2/(2*n00))`.
    ///
    /// The OU profile with correlation `exp(-2*pi*n00*|dx|)` has the one-sided PSD
    /// `4*a*sigma^2/(a^2 + (2*pi*n)^2)`, `a = 2*pi*n00`, which tends to `gd_n0*N0^2/n^2` for
    /// `n >> n00` exactly when `sigma^2 = pi*gd_n0*N0^2/(2*n00)` (the `w = 2` law; `w` is not used).
    pub fn ou_sigma(&self) -> f64 {
        (std::f64::consts::PI * self.gd_n0 * N0 * N0 / (2.0 * self.n00)).sqrt()
    }
}

/// Any road defined along distance.
pub trait Profile {
    /// Undeformed terrain height at distance `x` m, m. Deterministic: the same `x` always gives
    /// the same bits whatever was evaluated before. Non-finite `x` gives `f64::NAN`.
    fn height(&mut self, x: f64) -> f64;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_values() {
        assert_eq!(RoadClass::A.gd_n0(), Some(16e-6));
        assert_eq!(RoadClass::B.gd_n0(), Some(64e-6));
        assert_eq!(RoadClass::E.gd_n0(), Some(4096e-6));
        assert_eq!(RoadClass::H.gd_n0(), Some(262144e-6));
        assert_eq!(RoadClass::Custom.gd_n0(), None);
    }

    #[test]
    fn psd_and_sigma_formulas() {
        let s = RoadSpectrum::iso(RoadClass::E, N00_DEFAULT).expect("iso class");
        assert!((s.psd(N0) - 4096e-6).abs() < 1e-18);
        assert!((s.psd(1.0) - 4096e-6 * 0.01).abs() < 1e-15);
        assert!(s.psd(0.0).is_nan() && s.psd(-1.0).is_nan() && s.psd(f64::NAN).is_nan());
        // MODEL.md section 7: class A 4.8 mm, C 19.1 mm, E 76.5 mm.
        let sig = |c| RoadSpectrum::iso(c, N00_DEFAULT).map(|s| s.ou_sigma() * 1e3);
        assert!((sig(RoadClass::A).unwrap_or(0.0) - 4.78).abs() < 0.01);
        assert!((sig(RoadClass::C).unwrap_or(0.0) - 19.12).abs() < 0.01);
        assert!((sig(RoadClass::E).unwrap_or(0.0) - 76.5).abs() < 0.05);
    }
}
