//! Soil parameters (Bekker pressure-sinkage, Mohr-Coulomb strength, Janosi shear deformation)
//! and the soil presets of MODEL.md section 6.

/// Parameters of a deformable soil, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Soil {
    /// Cohesive modulus of deformation kc, N/m^(n+1)
    pub kc: f64,
    /// Frictional modulus of deformation kphi, N/m^(n+2)
    pub kphi: f64,
    /// Sinkage exponent n, dimensionless (0 < n <= 2)
    pub n: f64,
    /// Cohesion c, Pa
    pub cohesion: f64,
    /// Internal friction angle phi, rad
    pub phi: f64,
    /// Janosi-Hanamoto shear deformation modulus K (the paper's j0), m
    pub shear_modulus: f64,
}

impl Soil {
    /// Checks every field against its allowed range; the error names the parameter, its value and
    /// the range. `ks > 0` depends on the wheel width and is checked by `WheelSoil::try_new`.
    pub fn validate(&self) -> Result<(), String> {
        let finite = [
            ("kc", self.kc),
            ("kphi", self.kphi),
            ("n", self.n),
            ("cohesion", self.cohesion),
            ("phi", self.phi),
            ("shear_modulus", self.shear_modulus),
        ];
        for (name, value) in finite {
            if !value.is_finite() {
                return Err(format!("soil parameter {name} = {value} must be finite"));
            }
        }
        if !(self.n > 0.0 && self.n <= 2.0) {
            return Err(format!(
                "soil sinkage exponent n = {} out of range, allowed 0 < n <= 2",
                self.n
            ));
        }
        if self.cohesion < 0.0 {
            return Err(format!(
                "soil cohesion = {} Pa out of range, allowed cohesion >= 0",
                self.cohesion
            ));
        }
        if !(self.phi >= 0.0 && self.phi < std::f64::consts::FRAC_PI_2) {
            return Err(format!(
                "soil friction angle phi = {} rad out of range, allowed 0 <= phi < pi/2",
                self.phi
            ));
        }
        if self.shear_modulus <= 0.0 {
            return Err(format!(
                "soil shear_modulus K = {} m out of range, allowed K > 0",
                self.shear_modulus
            ));
        }
        Ok(())
    }
}

/// Equivalent sinkage modulus `ks = kc/b + kphi`, N/m^(n+2), for kc in N/m^(n+1), kphi in
/// N/m^(n+2) and wheel width b in m.
pub fn sinkage_modulus(kc: f64, kphi: f64, b: f64) -> f64 {
    kc / b + kphi
}

/// Named soils of MODEL.md section 6, and `Custom` for the parameters as given (generated from
/// the FMU's enumeration type `SoilPreset`).
pub use crate::model_description::enums::SoilPreset;

impl SoilPreset {
    /// The named presets (every item but `Custom`), in declaration order.
    pub const NAMED: [SoilPreset; 7] = [
        SoilPreset::LunarNominal,
        SoilPreset::LunarSimulant,
        SoilPreset::LeteSand,
        SoilPreset::DrySand,
        SoilPreset::SandyLoam,
        SoilPreset::ClayeySoil,
        SoilPreset::Snow,
    ];

    /// Table values (n, kc kN/m^(n+1), kphi kN/m^(n+2), c kPa, phi deg) as listed in MODEL.md;
    /// `None` for `Custom`.
    fn table(self) -> Option<(f64, f64, f64, f64, f64)> {
        Some(match self {
            SoilPreset::Custom => return None,
            SoilPreset::LunarNominal => (1.0, 1.4, 820.0, 0.17, 35.0),
            SoilPreset::LunarSimulant => (1.0, 1.37, 814.0, 0.8, 37.2),
            SoilPreset::LeteSand => (0.79, 102.0, 5301.0, 1.3, 31.1),
            SoilPreset::DrySand => (1.1, 0.99, 1528.43, 1.04, 28.0),
            SoilPreset::SandyLoam => (0.7, 5.27, 1515.04, 1.72, 29.0),
            SoilPreset::ClayeySoil => (0.5, 13.19, 692.15, 4.14, 13.0),
            SoilPreset::Snow => (1.6, 4.37, 196.72, 1.03, 19.7),
        })
    }

    /// kc, kphi, n, cohesion, phi of a named preset (MODEL.md section 6, converted to SI: kN to
    /// N, kPa to Pa, deg to rad); the Janosi shear modulus K (m) is given by the caller. `None`
    /// for `Custom`, whose soil is the parameters as given.
    pub fn soil(self, shear_modulus: f64) -> Option<Soil> {
        let (n, kc, kphi, c, phi_deg) = self.table()?;
        Some(Soil {
            kc: kc * 1e3,
            kphi: kphi * 1e3,
            n,
            cohesion: c * 1e3,
            phi: phi_deg.to_radians(),
            shear_modulus,
        })
    }

    /// The soil in effect: this preset's values with the `explicit` soil's shear modulus, or
    /// the `explicit` soil itself for `Custom`.
    pub fn resolve(self, explicit: Soil) -> Soil {
        self.soil(explicit.shear_modulus).unwrap_or(explicit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lunar_nominal_in_si_and_ks() {
        let s = SoilPreset::LunarNominal.soil(0.0178).expect("named");
        assert_eq!(s.kc, 1400.0);
        assert_eq!(s.kphi, 8.2e5);
        assert_eq!(s.n, 1.0);
        assert!((s.cohesion - 170.0).abs() < 1e-9);
        assert!((s.phi - 35f64.to_radians()).abs() < 1e-15);
        assert_eq!(s.shear_modulus, 0.0178);
        let ks = sinkage_modulus(s.kc, s.kphi, 0.23);
        assert!((ks - 826_087.0).abs() < 0.5, "ks = {ks}");
    }

    #[test]
    fn presets_are_valid_and_named_uniquely() {
        for (i, p) in SoilPreset::NAMED.iter().enumerate() {
            let s = p.soil(0.0178).expect("named");
            assert!(s.validate().is_ok(), "{p:?}: {:?}", s.validate());
            assert_eq!(SoilPreset::from_name(p.name()), Some(*p));
            for q in &SoilPreset::NAMED[i + 1..] {
                assert_ne!(p.name(), q.name());
                assert_ne!(p.soil(0.0178), q.soil(0.0178));
            }
        }
        assert_eq!(SoilPreset::LeteSand.soil(0.01).unwrap().kphi, 5.301e6);
        assert_eq!(SoilPreset::Snow.soil(0.01).unwrap().n, 1.6);
        assert_eq!(SoilPreset::Custom.soil(0.01), None);
        assert_eq!(SoilPreset::from_name("mud"), None);
        assert_eq!(
            SoilPreset::ALL.len(),
            SoilPreset::NAMED.len() + 1,
            "every item but custom is named"
        );
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        let good = SoilPreset::LunarNominal.soil(0.0178).expect("named");
        let cases = [
            (Soil { n: 0.0, ..good }, "n"),
            (Soil { n: 2.5, ..good }, "n"),
            (
                Soil {
                    cohesion: -1.0,
                    ..good
                },
                "cohesion",
            ),
            (Soil { phi: 2.0, ..good }, "phi"),
            (
                Soil {
                    shear_modulus: 0.0,
                    ..good
                },
                "shear_modulus",
            ),
            (
                Soil {
                    kc: f64::NAN,
                    ..good
                },
                "kc",
            ),
        ];
        for (soil, name) in cases {
            let err = soil.validate().unwrap_err();
            assert!(err.contains(name), "{err} should name {name}");
        }
    }
}
