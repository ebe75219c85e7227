//! One corner of the rover: a wheel on its suspension and its contact with the terrain, the
//! quarter car's wheel with the body replaced by the suspension's attachment point on the
//! chassis. Shared by the monolithic rover ([`super::Rover`]) and the corner FMU: both call
//! [`Corner::wheel`] for every evaluation, so the two differ only in how the attachment point
//! moves (integrated with the body, or given by the chassis as an input).
//!
//! The suspension works as in the quarter car (MODEL.md section 1). Its force on the wheel,
//! up, is `k*(y2s + z_a - y2) + c*(v_a - v2)`, with `z_a`, `v_a` the attachment point's
//! height and velocity as deviations from static and `y2s` the wheel's static height: the
//! static preload that carries the corner's share of the body, `m1*g`, is built into the
//! wheel's equation `m2*y2'' = F - (m1 + m2)*g + Fz`. So the force on the chassis, `-F`, is a
//! deviation from its static value, and zero at rest. Each corner is set up at its own static
//! equilibrium (the suspension's length is that of the ground it starts on), so a body at zero
//! heave, pitch and roll rests on four corners at rest whatever the four road heights.
//!
//! Roads: the wheel is at `X + x_offset` on its track, with `X` the distance of the vehicle's
//! reference point (the front axle) and `x_offset` the wheel's position from it (minus the
//! wheelbase for a rear wheel, which so crosses the front wheel's road a wheelbase later).
//! The right track is the same spectrum from the seed `seed + RIGHT_SEED_OFFSET`.

use crate::contact::{Contact, ContactForce, WheelState};
use crate::error::SimError;
use crate::params::{ContactModel, RoadMethod};
use crate::road::RoadSpec;
use crate::terrain::{Terrain, TerrainUndo, TimeGrid};

/// What a corner is made of ([`crate::vehicle::CornerSpec`]).
pub use crate::vehicle::CornerSpec;

/// Seed offset of the right track: its road is the left track's spectrum from another seed
/// (independent tracks).
pub const RIGHT_SEED_OFFSET: i32 = 1_000_003;

/// The track a wheel rolls on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Track {
    /// The left track: the road of `seed`.
    Left,
    /// The right track: the road of `seed + RIGHT_SEED_OFFSET`.
    Right,
}

impl Track {
    /// The road seed of this track for the vehicle's `seed`.
    pub fn seed(self, seed: i32) -> i32 {
        match self {
            Track::Left => seed,
            Track::Right => seed.wrapping_add(RIGHT_SEED_OFFSET),
        }
    }

    /// This track's road of the vehicle's `road`.
    pub fn road(self, road: &RoadSpec) -> RoadSpec {
        road.with_seed(self.seed(road.seed))
    }
}

/// What one evaluation of the wheel gives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelEvaluation {
    /// The wheel's vertical acceleration, m/s^2.
    pub acceleration: f64,
    /// The suspension force on the wheel (minus that on the chassis), deviation from static,
    /// N.
    pub suspension: f64,
    /// The contact.
    pub contact: ContactForce,
}

/// A corner's wheel, suspension and terrain.
#[derive(Clone, Debug)]
pub struct Corner {
    /// What it is made of (with its track's road).
    spec: CornerSpec,
    x_offset: f64,
    contact: Contact,
    terrain: Terrain,
    grid: TimeGrid,
    /// The wheel's static height, m.
    static_height: f64,
    /// The static sinkage (the rigid contact's static penetration), m.
    static_sinkage: f64,
    /// The external road height (m) and the slip it was set up with.
    start_inputs: (f64, f64),
}

impl Corner {
    /// The corner of `spec` at `x_offset` m from the vehicle's reference point on `track`,
    /// set up at its static equilibrium under the start inputs (`q_ext` m: the external road
    /// height with road method `External`; `slip`: the wheel slip, which the Wong-Reece load
    /// laws' sinkage depends on). The hysteretic soil and the time filter road are refused:
    /// the first keeps a node memory per wheel that the rover's corners would not share, the
    /// second draws white noise per time step.
    pub fn new(
        spec: &CornerSpec,
        x_offset: f64,
        track: Track,
        (q_ext, slip): (f64, f64),
    ) -> Result<Corner, SimError> {
        spec.validate()?;
        if spec.contact.model == ContactModel::SoilHysteretic
            || spec.road.method == RoadMethod::TimeFilter
        {
            return Err(SimError::Unsupported(
                "a rover corner provides the rigid and soil contacts on the ar1, harmonic and external roads"
                    .into(),
            ));
        }
        if !(q_ext.is_finite() && slip.abs() <= 1.0) {
            return Err(SimError::Step(format!(
                "q_ext = {q_ext} m, s = {slip} (allowed: finite, |s| <= 1)"
            )));
        }
        if !x_offset.is_finite() {
            return Err(SimError::Step(format!(
                "x_offset = {x_offset} (allowed: finite)"
            )));
        }
        let spec = CornerSpec {
            road: track.road(&spec.road),
            ..*spec
        };
        let rigid = spec.contact.model == ContactModel::Rigid;
        let mut corner = Corner {
            contact: Contact::new(&spec.contact)?,
            terrain: Terrain::new(&spec.road, spec.contact.wheel.r, q_ext, rigid),
            grid: TimeGrid {
                t0: 0.0,
                h: spec.h_max,
            },
            x_offset,
            static_height: 0.0,
            static_sinkage: 0.0,
            start_inputs: (q_ext, slip),
            spec,
        };
        (corner.static_height, corner.static_sinkage) = corner.settle()?;
        Ok(corner)
    }

    /// The wheel's static height at the start, the ground under it plus the radius less the
    /// sinkage under the corner's weight `(m1 + m2)*g`, and that sinkage, m.
    fn settle(&mut self) -> Result<(f64, f64), SimError> {
        let load = self.static_load();
        let x = self.wheel_position(self.spec.x0);
        let (height, z0) = match &self.contact {
            Contact::Rigid { kt, .. } => {
                let g = self.terrain.rigid_surface(x, 0.0, 0.0, &self.grid);
                (g.height, load / kt)
            }
            Contact::Soil { wheel, .. } => {
                let g = self.terrain.ground(x, 0.0, 0.0, &self.grid);
                let z0 = wheel
                    .static_sinkage(load, self.start_inputs.1)
                    .map_err(SimError::Equilibrium)?;
                (g.height, z0)
            }
            Contact::Hysteretic { .. } => {
                return Err(SimError::Unsupported(
                    "the hysteretic soil (refused in Corner::new)".into(),
                ));
            }
        };
        Ok((height + self.spec.contact.wheel.r - z0, z0))
    }

    /// What this corner is made of (with its track's road).
    pub fn spec(&self) -> &CornerSpec {
        &self.spec
    }

    /// The wheel's static height, m.
    pub fn static_height(&self) -> f64 {
        self.static_height
    }

    /// The static sinkage under the corner's weight (the rigid contact's static penetration),
    /// m.
    pub fn static_sinkage(&self) -> f64 {
        self.static_sinkage
    }

    /// The start inputs the corner was set up with: the external road height (road method
    /// `External`), m, and the slip.
    pub fn start_inputs(&self) -> (f64, f64) {
        self.start_inputs
    }

    /// The wheel's static contact load `(m1 + m2)*g`, N.
    pub fn static_load(&self) -> f64 {
        self.spec.static_load()
    }

    /// The wheel's distance along its track when the vehicle's reference point is at `x`, m.
    pub fn wheel_position(&self, x: f64) -> f64 {
        x + self.x_offset
    }

    /// The suspension force on the wheel (up, deviation from static) for the attachment
    /// point at (`z_a` m, `v_a` m/s) from static and the wheel at (`y2` m, `v2` m/s), N.
    pub fn suspension(&self, z_a: f64, v_a: f64, y2: f64, v2: f64) -> f64 {
        self.spec
            .suspension
            .force(self.static_height + z_a - y2, v_a - v2)
    }

    /// Suspension deflection from static (attachment point minus wheel: positive when the
    /// suspension is extended beyond static), m.
    pub fn deflection(&self, z_a: f64, y2: f64) -> f64 {
        self.static_height + z_a - y2
    }

    /// The wheel's acceleration, the suspension force and the contact at time `t` s, with
    /// the attachment point at (`z_a`, `v_a`), the wheel at (`y2`, `v2`), the vehicle's
    /// reference point at `x` m, forward speed `v` m/s and slip `s`.
    #[allow(clippy::too_many_arguments)]
    pub fn wheel(
        &mut self,
        t: f64,
        (z_a, v_a): (f64, f64),
        (y2, v2): (f64, f64),
        x: f64,
        v: f64,
        s: f64,
    ) -> WheelEvaluation {
        let w = WheelState {
            x: self.wheel_position(x),
            y2,
            v2,
            v,
            s,
            t,
        };
        let wheel = self.spec.contact.wheel;
        let contact = self
            .contact
            .force(wheel.r, &w, &mut self.terrain, &self.grid);
        self.loaded(contact, (z_a, v_a), (y2, v2))
    }

    /// The wheel's evaluation under the contact `contact` with the attachment point at
    /// (`z_a` m, `v_a` m/s) and the wheel at (`y2` m, `v2` m/s): the part of
    /// [`Corner::wheel`] that depends on the attachment point (the contact does not), so a
    /// new attachment point needs no new contact.
    #[inline]
    pub fn loaded(
        &self,
        contact: ContactForce,
        (z_a, v_a): (f64, f64),
        (y2, v2): (f64, f64),
    ) -> WheelEvaluation {
        let suspension = self.suspension(z_a, v_a, y2, v2);
        WheelEvaluation {
            acceleration: (suspension - self.static_load() + contact.fz)
                / self.spec.contact.wheel.m2,
            suspension,
            contact,
        }
    }

    /// The contact part of [`Corner::wheel`] alone: the contact of the wheel at (`y2` m, `v2`
    /// m/s) at time `t` s, the vehicle's reference point at `x` m, forward speed `v` m/s and
    /// slip `s`. For a cut of the vehicle at the wheel spindle: the terrain's side, which takes
    /// the spindle's motion and gives the contact force.
    pub fn contact_at(
        &mut self,
        t: f64,
        (y2, v2): (f64, f64),
        x: f64,
        v: f64,
        s: f64,
    ) -> ContactForce {
        let w = WheelState {
            x: self.wheel_position(x),
            y2,
            v2,
            v,
            s,
            t,
        };
        let r = self.spec.contact.wheel.r;
        self.contact.force(r, &w, &mut self.terrain, &self.grid)
    }

    /// Sets the external road (road method `External`; ignored otherwise) to the height `q`
    /// m at time `t` s, changing at `rate` m/s: a road the caller knows as a function of
    /// distance sampled exactly at an evaluation (with `rate` its slope times the speed), so
    /// that the contact's damping sees the road's rate as on a profile road.
    pub fn set_road_sample(&mut self, q: f64, rate: f64, t: f64) {
        self.terrain.set_external(q);
        self.terrain.set_external_rate(rate, t);
    }

    /// Sets the external road height (road method `External`; ignored otherwise), m, held
    /// until the next call.
    pub fn set_road_input(&mut self, q_ext: f64) {
        self.terrain.set_external(q_ext);
    }

    /// The road height under the wheel at the vehicle position `x`, m.
    pub fn road_height(&mut self, x: f64) -> f64 {
        let xw = self.wheel_position(x);
        self.terrain.ground(xw, 0.0, 0.0, &self.grid).height
    }

    /// The discrete state of the corner's terrain (the held road input, the road's held
    /// segment and `ahead` flag), to return to with [`Corner::undo`]. The contact keeps no
    /// state of its own: the corner has no hysteretic soil.
    #[inline]
    pub fn undo_point(&self) -> TerrainUndo {
        self.terrain.undo_point()
    }

    /// Returns to a [`Corner::undo_point`] of this corner, bit for bit (the road caches, pure
    /// memoisation, stay as they are).
    #[inline]
    pub fn undo(&mut self, point: TerrainUndo) {
        self.terrain.undo(point);
    }
}
