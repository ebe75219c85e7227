//! What a contact is made of, in the physics' own types: the wheel, the rigid road's penalty
//! contact, the point soil law and the hysteretic soil's node grid, each with the rules that
//! tie its values together. A model's adapter converts its FMI parameters into a
//! [`ContactSpec`]; [`super::Contact::new`] builds the contact law from it.

use crate::error::ParamError;
use crate::params::ContactModel;
use crate::terramechanics::{LoadLaw, Soil, sinkage_modulus};

/// The rigid wheel and the mass that moves with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheel {
    /// Wheel radius, m.
    pub r: f64,
    /// Wheel width, m.
    pub b: f64,
    /// Unsprung mass (the wheel, its hub and the suspension's moving parts), kg.
    pub m2: f64,
}

/// The penalty contact of the rigid wheel on a rigid road.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidTyre {
    /// Contact stiffness, N/m.
    pub kt: f64,
    /// Contact damping ratio on the unsprung mass, -.
    pub zeta_t: f64,
}

impl RigidTyre {
    /// Contact damping `ct = 2*zeta_t*sqrt(kt*m2)` on the unsprung mass `m2` kg, N*s/m.
    pub fn ct(&self, m2: f64) -> f64 {
        2.0 * self.zeta_t * (self.kt * m2).sqrt()
    }
}

/// The point contact of the wheel on elastic soil (the paper's model under any load law).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSoil {
    /// The soil (a preset already resolved into its values).
    pub soil: Soil,
    /// Wong-Reece coefficient c1 of `thetaM = (c1 + c2*|s|)*theta1`, -.
    pub c1: f64,
    /// Wong-Reece coefficient c2, -.
    pub c2: f64,
    /// The load law.
    pub load_law: LoadLaw,
    /// Soil damping, N*s/m.
    pub c_s: f64,
}

impl PointSoil {
    /// Equivalent sinkage modulus `ks = kc/b + kphi` under a wheel of width `b` m,
    /// N/m^(n+2).
    pub fn ks(&self, b: f64) -> f64 {
        sinkage_modulus(self.soil.kc, self.soil.kphi, b)
    }

    /// The rules between the soil's values and the wheel: the angle of the largest stress
    /// must lie inside the contact (`c1 + c2 < 1`) and the soil must carry load (`ks > 0`).
    pub fn validate(&self, wheel: &Wheel) -> Result<(), ParamError> {
        let c12 = self.c1 + self.c2;
        if c12 >= 1.0 {
            return Err(ParamError::new(
                "c1 + c2",
                c12,
                format!("0 <= c1 + c2 < 1 (c1 = {}, c2 = {})", self.c1, self.c2),
            ));
        }
        let ks = self.ks(wheel.b);
        if !(ks.is_finite() && ks > 0.0) {
            return Err(ParamError::new(
                "ks",
                ks,
                format!(
                    "ks = kc/b + kphi > 0 (kc = {}, kphi = {}, b = {})",
                    self.soil.kc, self.soil.kphi, wheel.b
                ),
            ));
        }
        Ok(())
    }
}

/// The node grid of the hysteretic soil.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoilNodes {
    /// Node spacing, m.
    pub dx_soil: f64,
    /// Elastic unloading/reloading modulus, N/m^3.
    pub k_e: f64,
}

impl SoilNodes {
    /// The grid must resolve the contact patch: at least four nodes per wheel radius
    /// (`dx_soil <= r/4`).
    pub fn validate(&self, wheel: &Wheel) -> Result<(), ParamError> {
        if self.dx_soil > wheel.r / 4.0 {
            return Err(ParamError::new(
                "dx_soil",
                self.dx_soil,
                format!("0 < dx_soil <= r/4 = {} m", wheel.r / 4.0),
            ));
        }
        Ok(())
    }
}

/// Everything the contact law of a wheel needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    /// The contact model in use.
    pub model: ContactModel,
    /// The wheel.
    pub wheel: Wheel,
    /// The rigid road's penalty contact.
    pub tyre: RigidTyre,
    /// The point soil law.
    pub soil: PointSoil,
    /// The hysteretic soil's grid (None where a model offers no hysteretic soil).
    pub nodes: Option<SoilNodes>,
}

impl ContactSpec {
    /// The rules of every part this spec has, whichever model is in use (so that choosing
    /// another model never turns an accepted parameter set into a refused one); the error
    /// names the first offending parameter, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.soil.validate(&self.wheel)?;
        if let Some(nodes) = &self.nodes {
            nodes.validate(&self.wheel)?;
        }
        Ok(())
    }

    /// The rigid contact's damping on this wheel, N*s/m.
    pub fn ct(&self) -> f64 {
        self.tyre.ct(self.wheel.m2)
    }

    /// The point soil's equivalent sinkage modulus under this wheel, N/m^(n+2).
    pub fn ks(&self) -> f64 {
        self.soil.ks(self.wheel.b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> ContactSpec {
        crate::params::Params::default().contact()
    }

    #[test]
    fn the_soils_rules_hold_whichever_model_is_in_use() {
        for model in [ContactModel::Rigid, ContactModel::Soil] {
            let mut s = ContactSpec { model, ..spec() };
            s.validate().expect("the defaults");
            s.soil.c2 = 1.0 - s.soil.c1;
            let e = s.validate().unwrap_err().to_string();
            assert!(
                e.contains("c1 + c2 = 1") && e.contains("0 <= c1 + c2 < 1"),
                "{e}"
            );
            s.soil.c2 = 0.0;
            s.soil.soil.kphi = -s.soil.soil.kc / s.wheel.b;
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("ks = kc/b + kphi > 0"), "{e}");
        }
    }

    #[test]
    fn the_node_grid_is_checked_only_where_there_is_one() {
        let mut s = spec();
        let nodes = s.nodes.as_mut().expect("the quarter car has a node grid");
        nodes.dx_soil = s.wheel.r / 4.0 * (1.0 + 1e-12);
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("dx_soil") && e.contains("r/4"), "{e}");
        let corner = ContactSpec { nodes: None, ..s };
        corner.validate().expect("no grid, no rule");
        let hysteretic = ContactSpec {
            model: ContactModel::SoilHysteretic,
            ..corner
        };
        assert!(crate::contact::Contact::new(&hysteretic).is_err());
    }

    #[test]
    fn the_rigid_damping_is_the_ratio_on_the_unsprung_mass() {
        let s = spec();
        let ct = 2.0 * s.tyre.zeta_t * (s.tyre.kt * s.wheel.m2).sqrt();
        assert_eq!(s.ct(), ct);
    }
}
