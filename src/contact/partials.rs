//! Exact partial derivatives of the contact evaluation ([`Contact::force`]) with respect to the
//! wheel state (y2, v2, X), the inputs (v, q_ext, s) and time, for the Jacobian of the right-hand
//! side (`crate::jacobian`). Analytic for the terrain and the closed-form load laws,
//! forward-mode automatic differentiation through the Wong-Reece quadrature; never a finite
//! difference. The derivatives are those of the model as implemented: where the model takes a
//! profile slope as a central difference of the height over `2e` (harmonic road, rigid
//! envelope), the derivative of that difference is the difference of the exact slopes,
//! `(h'(X + e) - h'(X - e))/(2e)`.
//!
//! One-sided contact: in the region where `Fz = 0` (airborne, or the damped force clipped at 0)
//! every partial of `Fz` is zero. On the switch itself (penetration exactly 0, or the unclipped
//! force exactly 0) the model evaluates `Fz = 0`, and the partials are those of that side: zero.
//! The penetration, its rate and the ground height are smooth through the switch and keep their
//! partials in flight too.
//!
//! The hysteretic soil is not covered: its load depends on the node memory, a path-dependent
//! state outside the state vector, and [`Contact::partials`] returns [`NotProvided`] for it.

use super::{Contact, ContactForce, WheelState};
use crate::road::WheelEnvelope;
use crate::terrain::{ProfileRoad, Terrain, TimeGrid};
use crate::terramechanics::{LoadLaw, SoilPartials, WheelSoil};

/// Half-width of the central difference of profile slopes in the model, as a fraction of the
/// road grid: the value `crate::terrain` uses (a test checks that the two agree).
pub const SLOPE_FRACTION: f64 = 1e-3;

/// Explicit "not provided" answer: the derivative asked for is not available for this
/// configuration, with the reason (for the FMI layer's message).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotProvided {
    /// Why, in one sentence.
    pub reason: &'static str,
}

impl std::fmt::Display for NotProvided {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.reason)
    }
}

impl std::error::Error for NotProvided {}

/// The reason given for the hysteretic soil.
pub const HYSTERETIC_NOT_PROVIDED: NotProvided = NotProvided {
    reason: "derivatives are not provided for contact_model = soil_hysteretic: its load depends \
             on the soil node memory, a path-dependent state outside the continuous states",
};

/// Partial derivatives of one contact quantity `f` (unit U) with respect to the wheel state, the
/// inputs and time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Partials {
    /// df/dy2, U/m.
    pub y2: f64,
    /// df/dv2, U*s/m.
    pub v2: f64,
    /// df/dX, U/m.
    pub x: f64,
    /// df/dv (forward speed input), U*s/m.
    pub v: f64,
    /// df/dq_ext (external road height input), U/m.
    pub q_ext: f64,
    /// df/ds (slip input), U.
    pub s: f64,
    /// Explicit df/dt at fixed state and inputs (time-domain roads), U/s.
    pub t: f64,
}

impl Partials {
    /// `a*p + b*q`, entry by entry.
    #[inline]
    pub fn combine(a: f64, p: &Partials, b: f64, q: &Partials) -> Partials {
        Partials {
            y2: a * p.y2 + b * q.y2,
            v2: a * p.v2 + b * q.v2,
            x: a * p.x + b * q.x,
            v: a * p.v + b * q.v,
            q_ext: a * p.q_ext + b * q.q_ext,
            s: a * p.s + b * q.s,
            t: a * p.t + b * q.t,
        }
    }

    /// `a*p`.
    #[inline]
    pub fn scaled(&self, a: f64) -> Partials {
        Partials::combine(a, self, 0.0, &Partials::default())
    }
}

/// The ground under the wheel (height m, rate m/s, as [`Terrain::ground`] or
/// [`Terrain::rigid_surface`] give them) with the exact partials of both.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundPartials {
    /// Height, m.
    pub height: f64,
    /// Rate of the height seen by the moving wheel, m/s.
    pub rate: f64,
    /// d height / dX, dimensionless.
    pub height_x: f64,
    /// d height / d q_ext, dimensionless (1 on the external road).
    pub height_q_ext: f64,
    /// Explicit d height / dt, m/s (time-filter road).
    pub height_t: f64,
    /// d rate / dX, 1/s.
    pub rate_x: f64,
    /// d rate / dv, dimensionless (the slope the rate is made of).
    pub rate_v: f64,
}

/// Half-width `e` m of the model's slope difference for road grid `dx` m.
#[inline]
fn slope_step(dx: f64) -> f64 {
    (dx * SLOPE_FRACTION).max(1e-9)
}

/// Partials of [`Terrain::ground`] at distance `x` m, speed `v` m/s, time `t` s (values from
/// `Terrain::ground` itself). The held AR(1) segment, the `ahead` rule at nodes and the
/// external height are honoured as the model evaluates them: on the AR(1) road the slope is
/// that of the segment the model uses (its rate has no X-dependence); on the external road
/// `q = q_ext` (the terrain holds the input) with rate 0; on the time-filter road the height is
/// linear in time inside the grid interval (the inside derivative on its ends).
pub fn ground_partials(
    terrain: &mut Terrain,
    x: f64,
    v: f64,
    t: f64,
    grid: &TimeGrid,
) -> GroundPartials {
    let g = terrain.ground(x, v, t, grid);
    let mut p = GroundPartials {
        height: g.height,
        rate: g.rate,
        ..GroundPartials::default()
    };
    match terrain {
        Terrain::Profile {
            segment: Some(seg), ..
        } => {
            p.height_x = seg.slope;
            p.rate_v = seg.slope;
        }
        Terrain::Profile {
            road, dx, ahead, ..
        } => match road {
            ProfileRoad::Ar1(r) => {
                let (_, slope) = if *ahead {
                    r.height_and_slope_ahead(x)
                } else {
                    r.height_and_slope(x)
                };
                p.height_x = slope;
                p.rate_v = slope;
            }
            ProfileRoad::Harmonic(r) => {
                let e = slope_step(*dx);
                let (_, slope) = r.height_and_slope(x);
                let (hp, gp) = r.height_and_slope(x + e);
                let (hm, gm) = r.height_and_slope(x - e);
                p.height_x = slope;
                p.rate_v = (hp - hm) / (2.0 * e);
                p.rate_x = (gp - gm) / (2.0 * e) * v;
            }
        },
        Terrain::TimeFilter(tf) => {
            if tf.interval >= 0 {
                let u = (t - grid.time(tf.interval)) / grid.h;
                if (0.0..=1.0).contains(&u) {
                    p.height_t = (tf.q_end - tf.q_start) / grid.h;
                }
            }
        }
        Terrain::External(_) => p.height_q_ext = 1.0,
    }
    p
}

/// Partials of [`Terrain::rigid_surface`] (the rigid wheel's envelope on profile roads, else
/// the ground): the envelope is linear between its nodes, its rate the central difference
/// `(h(X + e) - h(X - e))/(2e)*v`, so `d rate/dX = (h'(X + e) - h'(X - e))/(2e)*v`, zero unless
/// `X` lies within `e` of an envelope node.
pub fn rigid_surface_partials(
    terrain: &mut Terrain,
    x: f64,
    v: f64,
    t: f64,
    grid: &TimeGrid,
) -> GroundPartials {
    if let Terrain::Profile {
        road,
        envelope: Some(env),
        dx,
        ..
    } = terrain
    {
        let e = slope_step(*dx);
        let (height, slope) = envelope_slope(env, road, x);
        let (hp, gp) = envelope_slope(env, road, x + e);
        let (hm, gm) = envelope_slope(env, road, x - e);
        let cd = (hp - hm) / (2.0 * e);
        return GroundPartials {
            height,
            rate: cd * v,
            height_x: slope,
            rate_v: cd,
            rate_x: (gp - gm) / (2.0 * e) * v,
            ..GroundPartials::default()
        };
    }
    ground_partials(terrain, x, v, t, grid)
}

fn envelope_slope(env: &mut WheelEnvelope, road: &mut ProfileRoad, x: f64) -> (f64, f64) {
    env.height_and_slope(road, x)
}

/// The contact evaluation with the exact partials of each of its quantities and of the
/// Wong-Reece traction outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactPartials {
    /// The values, as [`Contact::force`] gives them (bit for bit).
    pub force: ContactForce,
    /// Partials of the vertical force Fz, N per unit of each variable.
    pub fz: Partials,
    /// Partials of the penetration (sinkage) z, m per unit.
    pub sinkage: Partials,
    /// Partials of the penetration rate, m/s per unit.
    pub rate: Partials,
    /// Partials of the ground height q, m per unit.
    pub ground: Partials,
    /// Partials of the compaction resistance Rc, N per unit.
    pub resistance: Partials,
    /// Drawbar pull DP, N: that of the full Wong-Reece integral where it is the point soil's
    /// load law and the sinkage is positive, else 0 (the FMU's output `DP`).
    pub drawbar_pull: f64,
    /// Partials of DP, N per unit.
    pub drawbar_pull_partials: Partials,
    /// Driving torque T, N*m (same rule as DP; the FMU's output `T`).
    pub torque: f64,
    /// Partials of T, N*m per unit.
    pub torque_partials: Partials,
}

/// Partials of z and of its rate from those of the ground: `z = q - (y2 - r)`,
/// `rate = q_rate - v2`.
fn gap_partials(g: &GroundPartials) -> (Partials, Partials) {
    let z = Partials {
        y2: -1.0,
        x: g.height_x,
        q_ext: g.height_q_ext,
        t: g.height_t,
        ..Partials::default()
    };
    let rate = Partials {
        v2: -1.0,
        x: g.rate_x,
        v: g.rate_v,
        ..Partials::default()
    };
    (z, rate)
}

/// Partials of a soil quantity `f(z, s)` through the sinkage.
fn through_sinkage(p: &SoilPartials, z: &Partials) -> Partials {
    let mut out = z.scaled(p.dz);
    out.s += p.ds;
    out
}

impl Contact {
    /// [`Contact::force`] for wheel radius `r` m in state `w` on `terrain`, with the exact
    /// partial derivatives of Fz, z, its rate, q, Rc, DP and T with respect to y2, v2, X, the
    /// inputs v, q_ext, s and time (units in [`Partials`]). `q_ext` is the height the external
    /// road holds (the caller keeps it equal to the input, as the simulation does).
    /// [`NotProvided`] for the hysteretic soil.
    pub fn partials(
        &self,
        r: f64,
        w: &WheelState,
        terrain: &mut Terrain,
        grid: &TimeGrid,
    ) -> Result<ContactPartials, NotProvided> {
        let force = self.force(r, w, terrain, grid);
        match self {
            Contact::Rigid { kt, ct } => {
                let g = rigid_surface_partials(terrain, w.x, w.v, w.t, grid);
                let (z, rate) = gap_partials(&g);
                let delta = force.sinkage;
                let on = delta > 0.0 && kt * delta + ct * force.rate > 0.0;
                Ok(ContactPartials {
                    force,
                    fz: if on {
                        Partials::combine(*kt, &z, *ct, &rate)
                    } else {
                        Partials::default()
                    },
                    sinkage: z,
                    rate,
                    ground: ground_only(&g),
                    ..ContactPartials::default()
                })
            }
            Contact::Soil { wheel, c_s } => {
                let g = ground_partials(terrain, w.x, w.v, w.t, grid);
                let (zp, rate) = gap_partials(&g);
                let z = force.sinkage;
                let load = wheel.vertical_load_partials(z, w.s);
                let on = z > 0.0 && load.value + c_s * force.rate > 0.0;
                let fz = if on {
                    let mut f = through_sinkage(&load, &zp);
                    f = Partials::combine(1.0, &f, *c_s, &rate);
                    f
                } else {
                    Partials::default()
                };
                let resistance = if z > 0.0 {
                    zp.scaled(wheel.compaction_resistance_slope(z))
                } else {
                    Partials::default()
                };
                let mut out = ContactPartials {
                    force,
                    fz,
                    sinkage: zp,
                    rate,
                    ground: ground_only(&g),
                    resistance,
                    ..ContactPartials::default()
                };
                traction(wheel, z, w.s, &zp, &mut out);
                Ok(out)
            }
            Contact::Hysteretic { .. } => Err(HYSTERETIC_NOT_PROVIDED),
        }
    }
}

/// Partials of the ground height alone.
fn ground_only(g: &GroundPartials) -> Partials {
    Partials {
        x: g.height_x,
        q_ext: g.height_q_ext,
        t: g.height_t,
        ..Partials::default()
    }
}

/// DP and T (and partials) where the FMU reports them: the quadrature law at positive sinkage.
fn traction(wheel: &WheelSoil, z: f64, s: f64, zp: &Partials, out: &mut ContactPartials) {
    if wheel.law() != LoadLaw::WongReeceQuadrature || z <= 0.0 {
        return;
    }
    let f = wheel.wong_reece_forces_partials(z, s);
    out.drawbar_pull = f.drawbar_pull.value;
    out.drawbar_pull_partials = through_sinkage(&f.drawbar_pull, zp);
    out.torque = f.torque.value;
    out.torque_partials = through_sinkage(&f.torque, zp);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ContactModel, Params, RoadMethod};
    use crate::road::Profile;

    /// The slope half-width mirrored here is the model's: the harmonic road's rate at v = 1 is
    /// the central difference over `SLOPE_FRACTION*dx_road`, bit for bit.
    #[test]
    fn slope_fraction_is_the_models() {
        let params = Params {
            road_method: RoadMethod::Harmonic,
            contact_model: ContactModel::Rigid,
            ..Params::default()
        };
        let grid = TimeGrid { t0: 0.0, h: 1e-3 };
        let mut raw = Terrain::new(&params.road(), params.r, 0.0, false);
        let mut with_env = Terrain::new(&params.road(), params.r, 0.0, true);
        for k in 0..50 {
            let x = 0.3 + 0.0137 * k as f64;
            let e = slope_step(params.dx_road);
            if let Terrain::Profile { road, .. } = &mut raw.clone() {
                let cd = (road.height(x + e) - road.height(x - e)) / (2.0 * e);
                assert_eq!(raw.ground(x, 1.0, 0.0, &grid).rate.to_bits(), cd.to_bits());
            }
            let p = rigid_surface_partials(&mut with_env, x, 1.0, 0.0, &grid);
            let s = with_env.rigid_surface(x, 1.0, 0.0, &grid);
            assert_eq!(
                (p.height.to_bits(), p.rate.to_bits()),
                (s.height.to_bits(), s.rate.to_bits())
            );
        }
    }

    #[test]
    fn hysteretic_is_refused_explicitly() {
        let params = Params {
            contact_model: ContactModel::SoilHysteretic,
            ..Params::default()
        };
        let contact = Contact::new(&params.contact()).expect("contact");
        let mut terrain = Terrain::new(&params.road(), params.r, 0.0, false);
        let grid = TimeGrid { t0: 0.0, h: 1e-3 };
        let w = WheelState {
            x: 0.0,
            y2: 0.4,
            v2: 0.0,
            v: 1.0,
            s: 0.0,
            t: 0.0,
        };
        let e = contact.partials(0.41, &w, &mut terrain, &grid).unwrap_err();
        assert_eq!(e, HYSTERETIC_NOT_PROVIDED);
        assert!(e.to_string().contains("soil_hysteretic"));
    }
}
