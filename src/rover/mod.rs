//! The whole rover in one piece (the monolithic reference): a rigid body in
//! heave, pitch and roll ([`body::Body`]) on four corners ([`corner::Corner`]), each a wheel
//! with its suspension and its contact with the terrain with the quarter car's physics
//! (`crate::contact`, `crate::terrain`), integrated by the classical RK4 at a fixed step. It is
//! the reference the system co-simulation of a chassis FMU and four corner FMUs is measured
//! against: the FMUs integrate the same [`body`] and [`corner`] equations, so the two differ
//! by the coupling (the inputs held over each communication step) alone.
//!
//! Axes and signs are those of [`body`] (ISO 8855: pitch positive nose down, roll positive
//! left side up); the body's state is a deviation from static equilibrium, and each corner is
//! set up at its own static equilibrium ([`corner`]).
//!
//! Roads: the front wheels are at X (the distance travelled by the front axle), the rear ones
//! at X - wheelbase, so a rear wheel rolls over the road the front one crossed, a wheelbase
//! later. Left and right tracks are identical (one road) or independent (the right track from
//! another seed of the same spectrum, [`corner::Track`]). The hysteretic soil and the
//! time-domain roads are not provided (the node memory of one wheel, a white noise per grid
//! step).

pub mod body;
pub mod chassis;
pub mod corner;
pub mod corner_run;
pub mod rk4;
pub mod system;

use crate::error::SimError;
use body::{Body, BodyState};
use corner::{Corner, CornerSpec, Track};

pub use body::CORNERS;

/// Left and right tracks of the road.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tracks {
    /// Both tracks are the same road.
    Identical,
    /// The right track is the same spectrum from another seed ([`corner::RIGHT_SEED_OFFSET`]).
    Independent,
}

/// The rover's parameters.
#[derive(Clone, Debug)]
pub struct RoverParams {
    /// The corners' wheel, suspension, contact and road (its `m1` is replaced by a quarter of
    /// the body's mass, its `x0` is the front axle's start position), its values within
    /// the ranges of the table it came from.
    pub corner: CornerSpec,
    /// The body.
    pub body: Body,
    /// Left and right tracks.
    pub tracks: Tracks,
    /// Forward speed, m/s.
    pub speed: f64,
    /// Wheel slip.
    pub slip: f64,
}

impl RoverParams {
    /// The rover whose every corner is `corner` on the decoupled body of [`Body::decoupled`]
    /// with four times its m1: each corner moves as its quarter car when the left and right
    /// roads are the same.
    pub fn decoupled(corner: CornerSpec, tracks: Tracks) -> RoverParams {
        RoverParams {
            body: Body {
                mass: 4.0 * corner.m1,
                ..Body::default()
            }
            .decoupled(),
            corner,
            tracks,
            speed: crate::params::Inputs::default().v,
            slip: 0.0,
        }
    }

    /// Every corner of the rover (its share of the body as m1).
    pub fn corner_spec(&self) -> CornerSpec {
        CornerSpec {
            m1: self.body.mass / 4.0,
            ..self.corner
        }
    }

    /// Position of corner `i`'s wheel from the front axle, m, and its track.
    pub fn corner_placement(&self, i: usize) -> (f64, Track) {
        let x_offset = if i < 2 { 0.0 } else { -self.body.wheelbase };
        let track = match (self.tracks, i % 2) {
            (Tracks::Independent, 1) => Track::Right,
            _ => Track::Left,
        };
        (x_offset, track)
    }
}

/// Index of the first wheel state (y2, v2 per corner).
pub const WHEELS: usize = 6;
/// Index of X, the distance travelled by the front axle, m.
pub const X: usize = WHEELS + 8;
/// Length of the state vector.
pub const N: usize = X + 1;

/// The state vector: `[z, vz, theta, omega_theta, phi, omega_phi, (y2_i, v2_i) x 4, X]`, the
/// body's part as [`BodyState`].
pub type RoverState = [f64; N];

/// The instant quantities of one evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RoverInstant {
    /// Contact force of each corner, N.
    pub fz: [f64; 4],
    /// Suspension force of each corner on its wheel (minus that on the body), deviation from
    /// static, N.
    pub suspension: [f64; 4],
    /// Body heave, pitch and roll accelerations, m/s^2, rad/s^2, rad/s^2.
    pub body_acceleration: [f64; 3],
}

/// A run of the whole rover.
#[derive(Clone, Debug)]
pub struct Rover {
    params: RoverParams,
    corners: [Corner; 4],
    /// Current time, s.
    t: f64,
    /// Current state.
    x: RoverState,
}

/// The body's part of a rover state.
pub fn body_state(x: &RoverState) -> BodyState {
    let mut s = [0.0; 6];
    s.copy_from_slice(&x[..WHEELS]);
    s
}

impl Rover {
    /// The rover at static equilibrium at t = 0 with the front axle at `corner.x0`.
    pub fn start(params: RoverParams) -> Result<Rover, SimError> {
        params
            .body
            .validate()
            .map_err(|e| SimError::Step(e.to_string()))?;
        if !(params.speed.is_finite() && params.speed >= 0.0 && params.slip.abs() <= 1.0) {
            return Err(SimError::Step(format!(
                "speed = {} m/s, slip = {} (allowed: speed >= 0, |slip| <= 1)",
                params.speed, params.slip
            )));
        }
        let p = params.corner_spec();
        if p.road.method == crate::params::RoadMethod::External {
            return Err(SimError::Unsupported(
                "the monolithic rover has no road input: its roads are ar1 or harmonic".into(),
            ));
        }
        let corner = |i: usize| {
            let (x_offset, track) = params.corner_placement(i);
            Corner::new(&p, x_offset, track, (0.0, params.slip))
        };
        let corners = [corner(0)?, corner(1)?, corner(2)?, corner(3)?];
        let mut x = [0.0; N];
        for (i, c) in corners.iter().enumerate() {
            x[WHEELS + 2 * i] = c.static_height();
        }
        x[X] = p.x0;
        Ok(Rover {
            params,
            corners,
            t: 0.0,
            x,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &RoverParams {
        &self.params
    }

    /// The corners.
    pub fn corners(&self) -> &[Corner; 4] {
        &self.corners
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn state(&self) -> &RoverState {
        &self.x
    }

    /// Height and vertical velocity of corner `i`'s attachment point in state `x`, deviations
    /// from static, m, m/s.
    pub fn attachment(&self, i: usize, x: &RoverState) -> (f64, f64) {
        Body::point(self.params.body.corner_positions()[i], &body_state(x))
    }

    /// The right-hand side at time `t` and state `x`: writes dx/dt, returns the instant.
    pub fn derivatives(&mut self, t: f64, x: &RoverState, dx: &mut RoverState) -> RoverInstant {
        let body = self.params.body;
        let s = body_state(x);
        let attachments = body.attachments(&s);
        let mut out = RoverInstant::default();
        let mut forces = [0.0; 4];
        for (i, corner) in self.corners.iter_mut().enumerate() {
            let (y2, v2) = (x[WHEELS + 2 * i], x[WHEELS + 2 * i + 1]);
            let e = corner.wheel(
                t,
                attachments[i],
                (y2, v2),
                x[X],
                self.params.speed,
                self.params.slip,
            );
            out.fz[i] = e.contact.fz;
            out.suspension[i] = e.suspension;
            forces[i] = -e.suspension;
            dx[WHEELS + 2 * i] = v2;
            dx[WHEELS + 2 * i + 1] = e.acceleration;
        }
        out.body_acceleration = body.accelerations(&forces, 0.0);
        dx[..WHEELS].copy_from_slice(&Body::derivative(&s, &out.body_acceleration));
        dx[X] = self.params.speed;
        out
    }

    /// One classical RK4 step of `h` s.
    pub fn step(&mut self, h: f64) {
        let (t, x) = (self.t, self.x);
        self.x = rk4::step(t, &x, h, |t, x| {
            let mut dx = [0.0; N];
            self.derivatives(t, x, &mut dx);
            dx
        });
        self.t = t + h;
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;

#[cfg(test)]
#[path = "corner_tests.rs"]
mod corner_tests;
