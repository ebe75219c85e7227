//! Parameters and inputs of the quarter car, their defaults (MODEL.md section 6) and validation.

use crate::contact::{ContactSpec, PointSoil, RigidTyre, SoilNodes, Wheel};
use crate::error::ParamError;
use crate::road::{RoadSpec, RoadSpectrum};
use crate::suspension::Suspension;
use crate::terramechanics::Soil;
use crate::vehicle::{CornerSpec, QuarterCarSpec};

/// How the wheel meets the ground, how the terrain height is produced (generated from the FMU's
/// enumeration types `ContactModel` and `RoadMethod`).
pub use crate::model_description::enums::{ContactModel, RoadMethod};
/// Every parameter and every input of the model, in SI units, with their start values as
/// `Default` (generated from the variable table: one field per FMI variable).
pub use crate::model_description::quarter_car::{Inputs, Params};

/// Largest speed magnitude accepted, m/s (108 km/h: far beyond any rover).
pub const V_LIMIT: f64 = 30.0;
/// Largest external road height magnitude accepted, m.
pub const Q_EXT_LIMIT: f64 = 100.0;
/// Largest external force magnitude accepted, N: five times the weight of the heaviest corner
/// the parameter ranges allow (2e6 kg at 100 m/s^2), so any load or lift a coupled model can
/// apply fits, while on the lightest sprung mass (0.01 kg) the acceleration (1e11 m/s^2) and its
/// fourth power in the vibration dose stay far from overflow.
pub const F_EXT_LIMIT: f64 = 1e9;
/// Smallest road cut-off frequency n00 accepted, cycle/m (a 10 km wavelength): the stationary
/// road height grows as `n00^(-1/2)` (class E: 0.8 m at this bound, and without limit below it:
/// a subnormal n00 gives an infinite sigma); lower cut-offs describe topography, not roughness.
pub const N00_MIN: f64 = 1e-4;

impl Params {
    /// The soil in effect: the preset if one is chosen, else the explicit parameters.
    pub fn soil(&self) -> Soil {
        self.soil_preset.resolve(Soil {
            kc: self.kc,
            kphi: self.kphi,
            n: self.n,
            cohesion: self.cohesion,
            phi: self.phi,
            shear_modulus: self.shear_k,
        })
    }

    /// The wheel.
    pub fn wheel(&self) -> Wheel {
        Wheel {
            r: self.r,
            b: self.b,
            m2: self.m2,
        }
    }

    /// The suspension (as the parameters set it; a run's tuned suspension is its own).
    pub fn suspension(&self) -> Suspension {
        Suspension {
            k: self.k,
            c: self.c,
        }
    }

    /// The contact: the wheel, the rigid road's penalty contact, the point soil law and the
    /// hysteretic soil's grid.
    pub fn contact(&self) -> ContactSpec {
        ContactSpec {
            model: self.contact_model,
            wheel: self.wheel(),
            tyre: RigidTyre {
                kt: self.kt,
                zeta_t: self.zeta_t,
            },
            soil: PointSoil {
                soil: self.soil(),
                c1: self.c1,
                c2: self.c2,
                load_law: self.load_law,
                c_s: self.c_s,
            },
            nodes: Some(SoilNodes {
                dx_soil: self.dx_soil,
                k_e: self.k_e,
            }),
        }
    }

    /// The road.
    pub fn road(&self) -> RoadSpec {
        RoadSpec {
            method: self.road_method,
            spectrum: RoadSpectrum::of_class(self.road_class, self.gd_n0, self.w, self.n00),
            seed: self.seed,
            dx_road: self.dx_road,
        }
    }

    /// The quarter car's wheel, suspension, contact and road as a rover corner carrying the
    /// sprung mass `m1` (the rover runs the hysteretic soil's grid and the time filter road
    /// in no corner: the corner refuses them).
    pub fn corner(&self) -> CornerSpec {
        CornerSpec {
            m1: self.m1,
            g: self.g,
            suspension: self.suspension(),
            contact: self.contact(),
            road: self.road(),
            x0: self.x0,
            h_max: self.h_max,
        }
    }

    /// The quarter car of these parameters, once they are checked ([`Params::validate`]).
    pub fn quarter_car(&self) -> Result<QuarterCarSpec, ParamError> {
        self.validate()?;
        Ok(self.spec())
    }

    /// The quarter car of these parameters, unchecked.
    fn spec(&self) -> QuarterCarSpec {
        QuarterCarSpec {
            corner: self.corner(),
            rms_window: self.rms_window,
        }
    }

    /// Checks every parameter; the error names the first offending parameter, its value and
    /// the allowed range. Nothing is clamped. First the declared ranges of the variable table
    /// (every Real finite and within its declared `[min, max]`: generated from the table),
    /// then the quarter car's rules, where the physics defines them
    /// ([`QuarterCarSpec::validate`]: its contact's, its road's, the running RMS's window).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_declared_ranges()?;
        self.spec().validate()
    }
}

impl Inputs {
    /// Writes the four inputs (v, q_ext, F_ext, s) for a saved state.
    pub fn save(&self, w: &mut crate::codec::ByteWriter) {
        for v in [self.v, self.q_ext, self.f_ext, self.s] {
            w.f64(v);
        }
    }

    /// Reads inputs written by `save` and validates them.
    pub fn load(r: &mut crate::codec::ByteReader<'_>) -> Result<Inputs, String> {
        let inputs = Inputs {
            v: r.f64()?,
            q_ext: r.f64()?,
            f_ext: r.f64()?,
            s: r.f64()?,
        };
        inputs.validate().map_err(|e| e.to_string())?;
        Ok(inputs)
    }

    /// Checks every input against its declared range (the variable table's); the error names
    /// the input, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_declared_ranges()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::RoadClass;

    fn err_of(p: &Params) -> ParamError {
        p.validate().expect_err("must be rejected")
    }

    #[test]
    fn defaults_are_valid_and_match_model_md() {
        let p = Params::default();
        p.validate().unwrap();
        Inputs::default().validate().unwrap();
        assert!((p.corner().static_load() - 267.3).abs() < 1e-9);
        assert!((p.contact().ks() - 826_086.956_521_739).abs() < 1e-3);
        assert!((p.contact().ct() - 0.6 * (2e6f64 * 15.0).sqrt()).abs() < 1e-9);
        assert!((p.road().spectrum.gd_n0 - 4096e-6).abs() < 1e-15);
    }

    /// Every validation rule, with its message.
    #[test]
    fn every_rule_names_parameter_value_and_range() {
        type Case = (fn(&mut Params), &'static str, &'static str);
        let cases: Vec<Case> = vec![
            (|p| p.r = 0.0, "r = 0 is out of range", "0.01 <= r <= 5"),
            (|p| p.b = -0.1, "b = -0.1", "0.01 <= b <= 5"),
            (|p| p.m1 = 0.0, "m1 = 0", "0.01 <= m1 <= 1000000"),
            (|p| p.m2 = -15.0, "m2 = -15", "0.01 <= m2 <= 1000000"),
            (|p| p.k = 0.0, "k = 0", "1 <= k <= 100000000"),
            (|p| p.c = -1.0, "c = -1", "0 <= c <= 10000000"),
            (|p| p.g = 0.0, "g = 0", "0.01 <= g <= 100"),
            (|p| p.kc = f64::NAN, "kc = NaN", "a finite number"),
            (|p| p.kphi = f64::INFINITY, "kphi = inf", "a finite number"),
            (|p| p.kphi = -1.0, "kphi = -1", "0 <= kphi <= 10000000000"),
            (|p| p.m1 = 1e300, "m1 = 1e300", "0.01 <= m1 <= 1000000"),
            (|p| p.k = 1e-50, "k = 1e-50", "1 <= k <= 100000000"),
            (|p| p.n = 0.0, "n = 0", "0.1 <= n <= 2"),
            (|p| p.n = 2.5, "n = 2.5", "0.1 <= n <= 2"),
            (
                |p| p.cohesion = -1.0,
                "cohesion = -1",
                "0 <= cohesion <= 10000000",
            ),
            (|p| p.phi = 2.0, "phi = 2", "0 <= phi <= 1.5"),
            (|p| p.shear_k = 0.0, "K = 0", "0.00001 <= K <= 10"),
            (|p| p.c1 = -0.1, "c1 = -0.1", "0 <= c1 <= 1"),
            (|p| p.c2 = -0.1, "c2 = -0.1", "0 <= c2 <= 1"),
            (
                |p| {
                    p.c1 = 0.6;
                    p.c2 = 0.4
                },
                "c1 + c2 = 1",
                "0 <= c1 + c2 < 1",
            ),
            (|p| p.k_e = 0.0, "K_e = 0", "1000 <= K_e <= 1000000000000"),
            (|p| p.c_s = -2.0, "c_s = -2", "0 <= c_s <= 10000000"),
            (|p| p.kt = 0.0, "kt = 0", "100 <= kt <= 10000000000"),
            (|p| p.zeta_t = -0.1, "zeta_t = -0.1", "0 <= zeta_t <= 10"),
            (
                |p| {
                    p.road_class = RoadClass::Custom;
                    p.gd_n0 = 0.0
                },
                "Gd_n0 = 0",
                "0.000000001 <= Gd_n0 <= 1",
            ),
            (
                |p| {
                    p.road_class = RoadClass::Custom;
                    p.w = 5.0
                },
                "w = 5",
                "0.5 <= w <= 4",
            ),
            (
                |p| {
                    p.road_class = RoadClass::Custom;
                    p.w = 2.5
                },
                "w = 2.5",
                "w = 2 with road_method ar1",
            ),
            (|p| p.gd_n0 = f64::NAN, "Gd_n0 = NaN", "a finite number"),
            (|p| p.dx_road = 0.0, "dx_road = 0", "0.001 <= dx_road <= 1"),
            (|p| p.n00 = 0.2, "n00 = 0.2", "0.0001 <= n00 <= 0.05"),
            (|p| p.n00 = 5e-324, "n00 = 5e-324", "0.0001 <= n00 <= 0.05"),
            (
                |p| p.dx_soil = 0.0,
                "dx_soil = 0",
                "0.0001 <= dx_soil <= 1.25",
            ),
            (|p| p.dx_soil = 0.2, "dx_soil = 0.2", "dx_soil <= r/4"),
            (
                |p| p.h_max = 0.1,
                "h_max = 0.1",
                "0.000001 <= h_max <= 0.01",
            ),
            (
                |p| p.rms_window = 0.0,
                "rms_window = 0",
                "0.01 <= rms_window <= 100",
            ),
            (
                |p| {
                    p.kc = -1e6;
                    p.kphi = 0.0
                },
                "ks = ",
                "ks = kc/b + kphi > 0",
            ),
        ];
        for (i, (mutate, head, range)) in cases.iter().enumerate() {
            let mut p = Params::default();
            mutate(&mut p);
            let msg = err_of(&p).to_string();
            assert!(msg.contains(head), "case {i}: '{msg}' lacks '{head}'");
            assert!(msg.contains(range), "case {i}: '{msg}' lacks '{range}'");
        }
    }

    #[test]
    fn inputs_are_validated() {
        let cases: [(Inputs, &str, &str); 6] = [
            (
                Inputs {
                    v: 40.0,
                    ..Inputs::default()
                },
                "v = 40",
                "0 <= v <= 30",
            ),
            (
                Inputs {
                    v: f64::NAN,
                    ..Inputs::default()
                },
                "v = NaN",
                "a finite number",
            ),
            (
                Inputs {
                    q_ext: 1e3,
                    ..Inputs::default()
                },
                "q_ext = 1000",
                "-100 <= q_ext <= 100",
            ),
            (
                Inputs {
                    f_ext: f64::NEG_INFINITY,
                    ..Inputs::default()
                },
                "F_ext = -inf",
                "a finite number",
            ),
            (
                Inputs {
                    f_ext: -2e9,
                    ..Inputs::default()
                },
                "F_ext = -2e9",
                "-1000000000 <= F_ext <= 1000000000",
            ),
            (
                Inputs {
                    s: 1.5,
                    ..Inputs::default()
                },
                "s = 1.5",
                "-1 <= s <= 1",
            ),
        ];
        for (inp, head, range) in cases {
            let msg = inp.validate().unwrap_err().to_string();
            assert!(msg.contains(head) && msg.contains(range), "{msg}");
        }
    }

    #[test]
    fn preset_replaces_soil_parameters() {
        let p = Params {
            soil_preset: crate::terramechanics::SoilPreset::Snow,
            ..Params::default()
        };
        let s = p.soil();
        assert_eq!(s.n, 1.6);
        assert!((s.kc - 4370.0).abs() < 1e-9);
        p.validate().unwrap();
    }
}
