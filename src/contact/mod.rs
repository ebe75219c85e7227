//! The three contact models between the wheel and the ground, behind one evaluation:
//! given the wheel's state and the terrain, the one-sided vertical force `Fz >= 0`.

pub mod hysteretic;
pub mod partials;
pub mod spec;

use crate::error::SimError;
use crate::params::ContactModel;
use crate::terrain::{Terrain, TimeGrid};
use crate::terramechanics::WheelSoil;
use hysteretic::HystereticSoil;
pub use spec::{ContactSpec, PointSoil, RigidTyre, SoilNodes, Wheel};

/// Nodes of the hysteretic soil kept behind the wheel (its rut memory), m.
pub const RUT_MEMORY_BEHIND: f64 = 20.0;
/// Nodes of the hysteretic soil kept ahead of the wheel, m.
pub const RUT_MEMORY_AHEAD: f64 = 2.0;

/// The contact law in use, with its precomputed constants and (for the hysteretic soil) memory.
#[derive(Clone, Debug)]
pub enum Contact {
    /// Rigid wheel on a rigid road: penalty stiffness kt N/m and damping ct N*s/m.
    Rigid {
        /// Contact stiffness, N/m.
        kt: f64,
        /// Contact damping, N*s/m.
        ct: f64,
    },
    /// Point contact on elastic soil (the paper's model, any load law).
    Soil {
        /// The wheel-soil load law.
        wheel: WheelSoil,
        /// Soil damping, N*s/m.
        c_s: f64,
    },
    /// The 1-D soil node grid with plastic memory.
    Hysteretic {
        /// The node grid.
        soil: HystereticSoil,
        /// Soil damping, N*s/m.
        c_s: f64,
    },
}

/// The wheel's kinematic state as the contact sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelState {
    /// Distance travelled, m.
    pub x: f64,
    /// Wheel-centre height, m.
    pub y2: f64,
    /// Wheel-centre vertical velocity, m/s.
    pub v2: f64,
    /// Forward speed, m/s.
    pub v: f64,
    /// Slip, dimensionless.
    pub s: f64,
    /// Time, s.
    pub t: f64,
}

/// The result of one contact evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Vertical force on the wheel, N (never negative).
    pub fz: f64,
    /// Penetration of the rim below the (undeformed) ground, m; negative when airborne.
    pub sinkage: f64,
    /// Rate of change of the penetration seen at the wheel centre (ground rate minus wheel
    /// velocity), m/s: with `sinkage`, the slope of the contact event indicator.
    pub rate: f64,
    /// Height of the ground used, m.
    pub ground: f64,
    /// Compaction / motion resistance, N.
    pub resistance: f64,
}

impl ContactForce {
    /// True when the wheel carries load.
    pub fn in_contact(&self) -> bool {
        self.fz > 0.0
    }
}

impl Contact {
    /// Builds the contact law of `spec` (not validated: see [`ContactSpec::validate`]); an
    /// error for the hysteretic soil without its node grid.
    pub fn new(spec: &ContactSpec) -> Result<Contact, SimError> {
        Ok(match spec.model {
            ContactModel::Rigid => Contact::Rigid {
                kt: spec.tyre.kt,
                ct: spec.ct(),
            },
            ContactModel::Soil => Contact::Soil {
                wheel: wheel_soil(spec),
                c_s: spec.soil.c_s,
            },
            ContactModel::SoilHysteretic => {
                let nodes = spec.nodes.ok_or_else(|| {
                    SimError::Unsupported(
                        "the hysteretic soil without its node grid (dx_soil, k_e)".into(),
                    )
                })?;
                Contact::Hysteretic {
                    soil: HystereticSoil::new(
                        nodes.dx_soil,
                        spec.ks(),
                        spec.soil.soil.n,
                        spec.wheel.b,
                        nodes.k_e,
                    ),
                    c_s: spec.soil.c_s,
                }
            }
        })
    }

    /// The vertical force for wheel radius `r` m in state `w` on `terrain`, with every field of
    /// the result. Pure with respect to the soil memory (it is committed by `commit` only at
    /// accepted steps).
    #[inline]
    pub fn force(
        &self,
        r: f64,
        w: &WheelState,
        terrain: &mut Terrain,
        grid: &TimeGrid,
    ) -> ContactForce {
        self.evaluate::<true>(r, w, terrain, grid)
    }

    /// Like [`Contact::force`] but without the outputs the right-hand side does not need: the
    /// motion resistance is left at 0 (the integrator's inner stages call this).
    #[inline]
    pub fn load(
        &self,
        r: f64,
        w: &WheelState,
        terrain: &mut Terrain,
        grid: &TimeGrid,
    ) -> ContactForce {
        self.evaluate::<false>(r, w, terrain, grid)
    }

    /// The contact evaluation; `FULL` also computes the motion resistance.
    #[inline(always)]
    fn evaluate<const FULL: bool>(
        &self,
        r: f64,
        w: &WheelState,
        terrain: &mut Terrain,
        grid: &TimeGrid,
    ) -> ContactForce {
        match self {
            Contact::Rigid { kt, ct } => {
                let g = terrain.rigid_surface(w.x, w.v, w.t, grid);
                let delta = g.height - (w.y2 - r);
                let rate = g.rate - w.v2;
                let fz = if delta > 0.0 {
                    clamp_positive(kt * delta + ct * rate)
                } else {
                    0.0
                };
                ContactForce {
                    fz,
                    sinkage: delta,
                    rate,
                    ground: g.height,
                    resistance: 0.0,
                }
            }
            Contact::Soil { wheel, c_s } => {
                let g = terrain.ground(w.x, w.v, w.t, grid);
                let z = g.height - (w.y2 - r);
                let rate = g.rate - w.v2;
                let fz = if z > 0.0 {
                    clamp_positive(wheel.vertical_load(z, w.s) + c_s * rate)
                } else {
                    0.0
                };
                ContactForce {
                    fz,
                    sinkage: z,
                    rate,
                    ground: g.height,
                    resistance: if FULL && z > 0.0 {
                        wheel.compaction_resistance(z)
                    } else {
                        0.0
                    },
                }
            }
            Contact::Hysteretic { soil, c_s } => {
                let offset = terrain.offset(w.t, grid);
                let f = if FULL {
                    soil.forces(w.x, w.y2, r, offset)
                } else {
                    soil.load(w.x, w.y2, r, offset)
                };
                let g = terrain.ground(w.x, w.v, w.t, grid);
                let rate = g.rate - w.v2;
                let fz = if f.vertical_load > 0.0 {
                    clamp_positive(f.vertical_load + c_s * rate)
                } else {
                    0.0
                };
                // No node under the rim (only before the grid is prepared): the rim's geometric
                // penetration of the undeformed ground, so the output stays finite.
                let sinkage = if f.max_sinkage.is_finite() {
                    f.max_sinkage
                } else {
                    g.height - (w.y2 - r)
                };
                ContactForce {
                    fz,
                    sinkage,
                    rate,
                    ground: g.height,
                    resistance: f.resistance,
                }
            }
        }
    }

    /// Makes sure the hysteretic soil has nodes under the wheel for a step that may move it from
    /// `x` by up to `reach` m either way (no-op for the other models).
    pub fn prepare(&mut self, r: f64, x: f64, reach: f64, terrain: &mut Terrain) {
        if let Contact::Hysteretic { soil, .. } = self {
            let margin = reach.abs() + 0.05;
            soil.ensure_nodes(x - r - margin, x + r + margin, &mut |xi| {
                terrain.surface(xi)
            });
        }
    }

    /// Commits the soil memory at an accepted step end (no-op for the elastic models).
    pub fn commit(&mut self, r: f64, w: &WheelState, terrain: &Terrain, grid: &TimeGrid) {
        if let Contact::Hysteretic { soil, .. } = self {
            let offset = terrain.offset(w.t, grid);
            soil.commit(w.x, w.y2, r, offset);
            soil.trim(w.x, RUT_MEMORY_BEHIND, RUT_MEMORY_AHEAD);
        }
    }

    /// Marks the soil memory as the one [`Contact::rollback`] returns to (no-op for the elastic
    /// models).
    pub fn checkpoint(&mut self) {
        if let Contact::Hysteretic { soil, .. } = self {
            soil.checkpoint();
        }
    }

    /// Returns the soil memory to the last [`Contact::checkpoint`], bit for bit (no-op for the
    /// elastic models).
    pub fn rollback(&mut self) {
        if let Contact::Hysteretic { soil, .. } = self {
            soil.rollback();
        }
    }

    /// Height m of the ground the contact indicator of the point soil and of the rigid road
    /// measures from (the rim's penetration is this minus `y2 - r`) at distance `x` m, speed
    /// `v` m/s and time `t` s; None for the hysteretic soil, whose load comes from its node grid.
    #[inline]
    pub fn ground_height(
        &self,
        x: f64,
        v: f64,
        t: f64,
        terrain: &mut Terrain,
        grid: &TimeGrid,
    ) -> Option<f64> {
        match self {
            Contact::Rigid { .. } => Some(terrain.rigid_surface(x, v, t, grid).height),
            Contact::Soil { .. } => Some(terrain.ground(x, v, t, grid).height),
            Contact::Hysteretic { .. } => None,
        }
    }

    /// The wheel-soil law of the point contact, if that is the model in use.
    pub fn wheel_soil(&self) -> Option<&WheelSoil> {
        match self {
            Contact::Soil { wheel, .. } => Some(wheel),
            _ => None,
        }
    }
}

/// `max(f, 0)` as one compare-select. A NaN stays NaN: a contact law that fails must not look
/// like a wheel in flight (the integrator refuses the step instead).
#[inline(always)]
fn clamp_positive(f: f64) -> f64 {
    if f <= 0.0 { 0.0 } else { f }
}

/// The point-contact wheel-soil law of `spec`.
pub fn wheel_soil(spec: &ContactSpec) -> WheelSoil {
    let (w, s) = (&spec.wheel, &spec.soil);
    WheelSoil::new(w.r, w.b, s.soil, s.c1, s.c2, s.load_law)
}
