//! [`WheelSoil`]: a rigid wheel (radius r, width b) on a soil with one load law. This is what the
//! integrator's right-hand side calls: every constant is precomputed in [`WheelSoil::new`] and the
//! closed-form laws cost one `powf` (none for n = 1) per call, without allocation.

use crate::math;
use std::cell::Cell;

use super::dual::Dual;
use super::load_law::{
    LoadLaw, bekker_load_factor, wong_reece_load_factor, wong_reece_load_factor_dc,
};
use super::sinkage::solve_increasing;
use super::soil::{Soil, sinkage_modulus};
use super::wong_reece::{StressParams, WongReeceForces, stress_integral, stress_integral_dual};

/// Relative finite-difference step of the quadrature law's stiffness, dimensionless.
const FD_STEP: f64 = 1e-4;

/// A rigid wheel on a deformable soil with a load law and the Wong-Reece coefficients c1, c2.
///
/// For sinkage z > r (deeper than the axle, outside the model) the quadrature law is continued
/// linearly with its slope at z = r, so the load stays finite and non-decreasing; the power laws
/// are used as they are (finite and increasing for every z).
///
/// The type caches the Wong-Reece load factor of the last |slip| seen (a `Cell`), so it is `Send`
/// but not `Sync`: give each thread its own copy (`clone`).
#[derive(Clone, Debug)]
pub struct WheelSoil {
    r: f64,
    b: f64,
    soil: Soil,
    c1: f64,
    c2: f64,
    law: LoadLaw,
    /// ks = kc/b + kphi, N/m^(n+2)
    ks: f64,
    n_is_one: bool,
    /// n + 1/2
    exponent: f64,
    /// sqrt(2r)*b*ks, N/m^(n+1/2)
    geometric: f64,
    /// Bekker load factor for this n
    bekker_f: f64,
    /// F*sqrt(2r)*b*ks for the slip-independent laws (Paper, Bekker), N/m^(n+1/2)
    power_coef: f64,
    stress: StressParams,
    /// [|slip| of the last Wong-Reece factor computed, that factor]
    wr_cache: Cell<[f64; 2]>,
}

impl WheelSoil {
    /// A wheel of radius r (m) and width b (m) on `soil`, with Wong-Reece coefficients c1, c2
    /// (thetaM = (c1 + c2*|s|)*theta1, dimensionless) and load law `law`. Does not validate (see
    /// [`WheelSoil::try_new`]); never panics, out-of-range parameters give meaningless numbers.
    pub fn new(r: f64, b: f64, soil: Soil, c1: f64, c2: f64, law: LoadLaw) -> Self {
        let ks = sinkage_modulus(soil.kc, soil.kphi, b);
        let n = soil.n;
        let geometric = (2.0 * r).sqrt() * b * ks;
        let bekker_f = bekker_load_factor(n);
        let power_coef = match law {
            LoadLaw::Paper => geometric,
            _ => bekker_f * geometric,
        };
        let wr0 = wong_reece_load_factor(n, c1);
        WheelSoil {
            r,
            b,
            soil,
            c1,
            c2,
            law,
            ks,
            n_is_one: n == 1.0,
            exponent: n + 0.5,
            geometric,
            bekker_f,
            power_coef,
            stress: StressParams {
                r,
                b,
                n,
                ks_rn: ks * math::powf(r, n),
                cohesion: soil.cohesion,
                tan_phi: math::tan(soil.phi),
                shear_modulus: soil.shear_modulus,
                c1,
                c2,
            },
            wr_cache: Cell::new([0.0, wr0]),
        }
    }

    /// As [`WheelSoil::new`], after checking r > 0, b > 0 (m), the soil ranges
    /// ([`Soil::validate`]), ks > 0, c1 >= 0 and 0 <= c1 + c2 < 1, all finite; the error names the
    /// parameter, its value and the allowed range.
    pub fn try_new(
        r: f64,
        b: f64,
        soil: Soil,
        c1: f64,
        c2: f64,
        law: LoadLaw,
    ) -> Result<Self, String> {
        for (name, value) in [("r", r), ("b", b), ("c1", c1), ("c2", c2)] {
            if !value.is_finite() {
                return Err(format!("{name} = {value} must be finite"));
            }
        }
        if r <= 0.0 {
            return Err(format!(
                "wheel radius r = {r} m out of range, allowed r > 0"
            ));
        }
        if b <= 0.0 {
            return Err(format!("wheel width b = {b} m out of range, allowed b > 0"));
        }
        soil.validate()?;
        let ks = sinkage_modulus(soil.kc, soil.kphi, b);
        if !(ks > 0.0 && ks.is_finite()) {
            return Err(format!(
                "sinkage modulus ks = kc/b + kphi = {ks} N/m^(n+2) out of range, allowed ks > 0"
            ));
        }
        if !(0.0..1.0).contains(&c1) {
            return Err(format!("c1 = {c1} out of range, allowed 0 <= c1 < 1"));
        }
        if !(0.0..1.0).contains(&(c1 + c2)) {
            return Err(format!(
                "c1 + c2 = {} out of range, allowed 0 <= c1 + c2 < 1",
                c1 + c2
            ));
        }
        Ok(WheelSoil::new(r, b, soil, c1, c2, law))
    }

    /// Wheel radius r, m
    pub fn r(&self) -> f64 {
        self.r
    }

    /// Wheel width b, m
    pub fn b(&self) -> f64 {
        self.b
    }

    /// The soil.
    pub fn soil(&self) -> Soil {
        self.soil
    }

    /// Wong-Reece coefficient c1, dimensionless
    pub fn c1(&self) -> f64 {
        self.c1
    }

    /// Wong-Reece coefficient c2, dimensionless
    pub fn c2(&self) -> f64 {
        self.c2
    }

    /// The load law.
    pub fn law(&self) -> LoadLaw {
        self.law
    }

    /// Equivalent sinkage modulus ks = kc/b + kphi, N/m^(n+2)
    pub fn ks(&self) -> f64 {
        self.ks
    }

    /// Wong-Reece closed-form factor for slip s (|s| clamped to 1), cached for the last |s|.
    fn wong_reece_factor(&self, slip: f64) -> f64 {
        let a = slip.abs().min(1.0);
        let c = self.c1 + self.c2 * a;
        if self.n_is_one {
            return if c < 1.0 {
                (1.0 - c) * (2.0 + c) / 3.0
            } else {
                0.0
            };
        }
        let [cached_a, cached_f] = self.wr_cache.get();
        if cached_a == a {
            return cached_f;
        }
        let f = wong_reece_load_factor(self.soil.n, c);
        self.wr_cache.set([a, f]);
        f
    }

    /// Load factor F of the closed-form laws for slip s, dimensionless: Paper 1, Bekker
    /// `integral_0^1 (1-u^2)^n du`, WongReece `[integral_c^1 (1-u^2)^n du]/(1-c)`,
    /// `c = c1 + c2*|s|`; for WongReeceQuadrature the WongReece closed form (used only as a
    /// starting guess).
    pub fn load_factor(&self, slip: f64) -> f64 {
        match self.law {
            LoadLaw::Paper => 1.0,
            LoadLaw::Bekker => self.bekker_f,
            LoadLaw::WongReece | LoadLaw::WongReeceQuadrature => self.wong_reece_factor(slip),
        }
    }

    /// z^(n + 1/2) for z > 0.
    #[inline]
    fn z_pow(&self, z: f64) -> f64 {
        if self.n_is_one {
            z * z.sqrt()
        } else {
            math::powf(z, self.exponent)
        }
    }

    /// Coefficient A of the closed form Fz = A*z^(n+1/2) for slip s, N/m^(n+1/2).
    fn closed_form_coef(&self, slip: f64) -> f64 {
        match self.law {
            LoadLaw::Paper | LoadLaw::Bekker => self.power_coef,
            LoadLaw::WongReece | LoadLaw::WongReeceQuadrature => {
                self.geometric * self.wong_reece_factor(slip)
            }
        }
    }

    /// Stress-integral vertical load for 0 < z <= r, N.
    fn integral_load(&self, z: f64, slip: f64, shear: bool) -> f64 {
        stress_integral(&self.stress, z, slip, shear).vertical_load
    }

    /// Stress-integral vertical load at z = r (N) and its left slope there (N/m, >= 0), by a
    /// second-order backward difference: the linear continuation used for z > r.
    fn integral_at_radius(&self, slip: f64, shear: bool) -> (f64, f64) {
        let r = self.r;
        let h = FD_STEP * r;
        let f0 = self.integral_load(r, slip, shear);
        let f1 = self.integral_load(r - h, slip, shear);
        let f2 = self.integral_load(r - 2.0 * h, slip, shear);
        (f0, ((3.0 * f0 - 4.0 * f1 + f2) / (2.0 * h)).max(0.0))
    }

    /// Stress-integral vertical load (N) for any z > 0, continued linearly beyond z = r.
    fn integral_load_extended(&self, z: f64, slip: f64, shear: bool) -> f64 {
        if z <= self.r {
            self.integral_load(z, slip, shear)
        } else {
            let (f_r, k_r) = self.integral_at_radius(slip, shear);
            f_r + k_r * (z - self.r)
        }
    }

    /// Elastic vertical load Fz(z) for sinkage z (m) and slip s, N; 0 for z <= 0. Closed form
    /// `F*sqrt(2r)*b*ks*z^(n+1/2)`, or eq. 8 by quadrature (shear included) for
    /// WongReeceQuadrature (continued linearly beyond z = r).
    #[inline]
    pub fn vertical_load(&self, z: f64, slip: f64) -> f64 {
        if z <= 0.0 {
            return 0.0;
        }
        match self.law {
            LoadLaw::Paper | LoadLaw::Bekker => self.power_coef * self.z_pow(z),
            LoadLaw::WongReece => self.geometric * self.wong_reece_factor(slip) * self.z_pow(z),
            LoadLaw::WongReeceQuadrature => self.integral_load_extended(z, slip, true),
        }
    }

    /// Vertical load from the normal stress alone (the paper's eq. 9 with sigma1/sigma2 on their
    /// correct ranges, no shear) for sinkage z (m) and slip s, N; 0 for z <= 0, continued
    /// linearly beyond z = r. Independent of the load law.
    pub fn normal_vertical_load(&self, z: f64, slip: f64) -> f64 {
        if z <= 0.0 {
            return 0.0;
        }
        self.integral_load_extended(z, slip, false)
    }

    /// Fz and dFz/dz (N, N/m) at sinkage z (m) and slip s, for linearisation and Newton; (0, 0)
    /// for z <= 0. Closed forms: dFz/dz = (n + 1/2)*Fz/z. Quadrature: central difference with
    /// step 1e-4*z (backward, second order, next to z = r).
    pub fn vertical_load_and_stiffness(&self, z: f64, slip: f64) -> (f64, f64) {
        if z <= 0.0 {
            return (0.0, 0.0);
        }
        if self.law != LoadLaw::WongReeceQuadrature {
            let f = self.vertical_load(z, slip);
            return (f, self.exponent * f / z);
        }
        if z > self.r {
            let (f_r, k_r) = self.integral_at_radius(slip, true);
            return (f_r + k_r * (z - self.r), k_r);
        }
        let h = FD_STEP * z;
        let f = self.integral_load(z, slip, true);
        let k = if z + h <= self.r {
            let up = self.integral_load(z + h, slip, true);
            let down = self.integral_load(z - h, slip, true);
            (up - down) / (2.0 * h)
        } else {
            let f1 = self.integral_load(z - h, slip, true);
            let f2 = self.integral_load(z - 2.0 * h, slip, true);
            (3.0 * f - 4.0 * f1 + f2) / (2.0 * h)
        };
        (f, k)
    }

    /// Compaction (motion) resistance `Rc = b*ks*z^(n+1)/(n+1)` for sinkage z (m), N; 0 for z <= 0.
    pub fn compaction_resistance(&self, z: f64) -> f64 {
        if z <= 0.0 {
            return 0.0;
        }
        let n1 = self.soil.n + 1.0;
        let zn1 = if self.n_is_one {
            z * z
        } else {
            math::powf(z, n1)
        };
        self.b * self.ks * zn1 / n1
    }

    /// Full Wong-Reece stress integral (MODEL.md 2.1, 16-point Gauss-Legendre per region) for
    /// sinkage z (m) and slip s (clamped to [-1, 1]), independent of the load law. Zero for
    /// z <= 0. For z > r the drawbar pull and torque are those at z = r and the vertical load is
    /// continued linearly (finite, non-decreasing).
    pub fn wong_reece_forces(&self, z: f64, slip: f64) -> WongReeceForces {
        if z <= 0.0 {
            return WongReeceForces::ZERO;
        }
        if z <= self.r {
            return stress_integral(&self.stress, z, slip, true);
        }
        let at_r = stress_integral(&self.stress, self.r, slip, true);
        WongReeceForces {
            vertical_load: self.integral_load_extended(z, slip, true),
            ..at_r
        }
    }

    /// Static sinkage z0 (m) with Fz(z0) = weight (N) at slip s: closed form
    /// `(W/A)^(1/(n+1/2))` for the power laws, safeguarded Newton on [0, r] otherwise. Errors
    /// for a negative or non-finite weight, slip outside [-1, 1], or a weight not carried before
    /// the sinkage reaches the wheel radius r.
    pub fn static_sinkage(&self, weight: f64, slip: f64) -> Result<f64, String> {
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(format!(
                "wheel load weight = {weight} N out of range, allowed finite weight >= 0"
            ));
        }
        if !(-1.0..=1.0).contains(&slip) {
            return Err(format!(
                "slip s = {slip} out of range, allowed -1 <= s <= 1"
            ));
        }
        if weight == 0.0 {
            return Ok(0.0);
        }
        let coef = self.closed_form_coef(slip);
        let closed = math::powf(weight / coef, 1.0 / self.exponent);
        let r = self.r;
        if self.law != LoadLaw::WongReeceQuadrature {
            if !(closed.is_finite() && closed > 0.0) {
                return Err(format!(
                    "load law {} gives no static sinkage for weight {weight} N \
                     (load coefficient {coef} N/m^(n+1/2))",
                    self.law.name()
                ));
            }
            if closed >= r {
                return Err(format!(
                    "weight {weight} N not carried before the sinkage reaches the wheel radius \
                     r = {r} m (load law {}: z0 = {closed} m)",
                    self.law.name()
                ));
            }
            return Ok(closed);
        }
        let f_r = self.integral_load(r, slip, true);
        if f_r.is_nan() || f_r < weight {
            return Err(format!(
                "weight {weight} N not carried before the sinkage reaches the wheel radius \
                 r = {r} m (load law {}: Fz(r) = {f_r} N)",
                self.law.name()
            ));
        }
        solve_increasing(
            |z| self.vertical_load_and_stiffness(z, slip),
            weight,
            0.0,
            r,
            closed,
        )
    }
}

/// A quantity of the wheel-soil law with its exact partial derivatives with respect to the
/// sinkage z and the slip s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SoilPartials {
    /// The value (N for forces, N*m for the torque).
    pub value: f64,
    /// Partial with respect to the sinkage z, value units per m.
    pub dz: f64,
    /// Partial with respect to the slip s, value units (s is dimensionless).
    pub ds: f64,
}

impl SoilPartials {
    /// Zero value and partials.
    pub const ZERO: SoilPartials = SoilPartials {
        value: 0.0,
        dz: 0.0,
        ds: 0.0,
    };

    fn of(d: Dual) -> SoilPartials {
        SoilPartials {
            value: d.v,
            dz: d.partial(0),
            ds: d.partial(1),
        }
    }
}

/// [`WheelSoil::wong_reece_forces`] with the exact partials of each force.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WongReecePartials {
    /// Vertical load, N.
    pub vertical_load: SoilPartials,
    /// Drawbar pull, N.
    pub drawbar_pull: SoilPartials,
    /// Driving torque, N*m.
    pub torque: SoilPartials,
}

impl WheelSoil {
    /// Exact derivative `d|s|_1/ds` of the clamped slip magnitude `min(|s|, 1)` that the
    /// Wong-Reece factor uses: `sign(s)` inside, 0 at `s = 0` (mean of both sides), the inside
    /// derivative on the bounds `|s| = 1`, 0 beyond them.
    fn clamped_abs_slope(slip: f64) -> f64 {
        if slip.abs() > 1.0 || slip == 0.0 {
            0.0
        } else {
            slip.signum()
        }
    }

    /// d(z^(n + 1/2))/dz for z > 0, 1/m^(1/2) times m^n.
    #[inline]
    fn z_pow_slope(&self, z: f64) -> f64 {
        if self.n_is_one {
            1.5 * z.sqrt()
        } else {
            self.exponent * math::powf(z, self.exponent - 1.0)
        }
    }

    /// Stress-integral vertical load (as `integral_load_extended`) with its partials, by
    /// forward-mode differentiation through the quadrature; beyond z = r the linear
    /// continuation `Fz(r) + k_r*(z - r)`, whose slope k_r (the model's backward difference at
    /// r, a function of the slip only) is its exact z-derivative, and whose slip-derivative
    /// differentiates both Fz(r) and k_r (0 where k_r is clipped at 0).
    fn integral_load_partials(&self, z: f64, slip: f64) -> SoilPartials {
        if z <= self.r {
            return SoilPartials::of(
                stress_integral_dual(&self.stress, z, slip, true).vertical_load,
            );
        }
        let r = self.r;
        let h = FD_STEP * r;
        let f0 = stress_integral_dual(&self.stress, r, slip, true).vertical_load;
        let f1 = stress_integral_dual(&self.stress, r - h, slip, true).vertical_load;
        let f2 = stress_integral_dual(&self.stress, r - 2.0 * h, slip, true).vertical_load;
        let raw = (3.0 * f0.v - 4.0 * f1.v + f2.v) / (2.0 * h);
        let k_r = raw.max(0.0);
        let dk_ds = if raw > 0.0 {
            (3.0 * f0.partial(1) - 4.0 * f1.partial(1) + f2.partial(1)) / (2.0 * h)
        } else {
            0.0
        };
        SoilPartials {
            value: f0.v + k_r * (z - r),
            dz: k_r,
            ds: f0.partial(1) + dk_ds * (z - r),
        }
    }

    /// [`WheelSoil::vertical_load`] with its exact partials dFz/dz (N/m) and dFz/ds (N); all zero
    /// for z <= 0 (at z = 0 the load's side: no contact). Closed forms analytically (the
    /// Wong-Reece factor through `c = c1 + c2*min(|s|, 1)`, see
    /// [`wong_reece_load_factor_dc`]); the quadrature law by forward-mode automatic
    /// differentiation ([`stress_integral_dual`]). The value equals `vertical_load(z, s)`.
    pub fn vertical_load_partials(&self, z: f64, slip: f64) -> SoilPartials {
        if z <= 0.0 {
            return SoilPartials::ZERO;
        }
        let value = self.vertical_load(z, slip);
        match self.law {
            LoadLaw::Paper | LoadLaw::Bekker => SoilPartials {
                value,
                dz: self.power_coef * self.z_pow_slope(z),
                ds: 0.0,
            },
            LoadLaw::WongReece => {
                let a = slip.abs().min(1.0);
                let c = self.c1 + self.c2 * a;
                let df_dc = wong_reece_load_factor_dc(self.soil.n, c);
                SoilPartials {
                    value,
                    dz: self.geometric * self.wong_reece_factor(slip) * self.z_pow_slope(z),
                    ds: self.geometric
                        * df_dc
                        * self.c2
                        * Self::clamped_abs_slope(slip)
                        * self.z_pow(z),
                }
            }
            LoadLaw::WongReeceQuadrature => SoilPartials {
                value,
                ..self.integral_load_partials(z, slip)
            },
        }
    }

    /// dRc/dz of [`WheelSoil::compaction_resistance`], N/m: `b*ks*z^n` for z > 0, else 0.
    pub fn compaction_resistance_slope(&self, z: f64) -> f64 {
        if z <= 0.0 {
            return 0.0;
        }
        let zn = if self.n_is_one {
            z
        } else {
            math::powf(z, self.soil.n)
        };
        self.b * self.ks * zn
    }

    /// [`WheelSoil::wong_reece_forces`] with the exact partials of the three forces (forward-mode
    /// automatic differentiation through the quadrature); zero for z <= 0. Beyond z = r the
    /// drawbar pull and torque are those at r (no z-dependence) and the vertical load is the
    /// linear continuation (see [`WheelSoil::vertical_load_partials`]).
    pub fn wong_reece_forces_partials(&self, z: f64, slip: f64) -> WongReecePartials {
        if z <= 0.0 {
            return WongReecePartials::default();
        }
        if z <= self.r {
            let f = stress_integral_dual(&self.stress, z, slip, true);
            return WongReecePartials {
                vertical_load: SoilPartials::of(f.vertical_load),
                drawbar_pull: SoilPartials::of(f.drawbar_pull),
                torque: SoilPartials::of(f.torque),
            };
        }
        let at_r = stress_integral_dual(&self.stress, self.r, slip, true);
        let no_z = |d: Dual| SoilPartials {
            value: d.v,
            dz: 0.0,
            ds: d.partial(1),
        };
        WongReecePartials {
            vertical_load: self.integral_load_partials(z, slip),
            drawbar_pull: no_z(at_r.drawbar_pull),
            torque: no_z(at_r.torque),
        }
    }
}

#[cfg(test)]
#[path = "wheel_tests.rs"]
mod tests;
