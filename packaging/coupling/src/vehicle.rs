//! The vehicle as one model: the body ([`Body`]) on four suspensions and four wheel masses
//! (the corners' [`Corner`]), with the contact force of each wheel either evaluated in place
//! (the monolithic rover, the reference) or given from outside (the vehicle side of the
//! spindle cut). The state is the monolithic rover's, `[z, z', theta, theta', phi, phi', (y2_i,
//! v2_i) x 4, X]`, and with the contact in place the right-hand side is
//! `lunar_rover::rover::Rover`'s (a test checks it to the last bit).

use crate::case::Case;
use lunar_rover::rover::body::{Body, BodyState, HEAVE, PITCH, ROLL};
use lunar_rover::rover::corner::Corner;
use lunar_rover::rover::rk4;

/// Index of the first wheel state (y2, v2 per corner).
pub const WHEELS: usize = 6;
/// Index of X, the distance of the front axle along the road, m.
pub const X: usize = WHEELS + 8;
/// Length of the state.
pub const N: usize = X + 1;
/// The vehicle's state.
pub type VehicleState = [f64; N];

/// The quantities a sample of a run records: heave (m), pitch, roll (rad), the suspension
/// force on the body of each corner (N, deviation from static) and each wheel's contact force
/// (N).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Heave, pitch, roll.
    pub hpr: [f64; 3],
    /// Suspension force on the body, FL FR RL RR, N.
    pub force: [f64; 4],
    /// Contact force, FL FR RL RR, N.
    pub fz: [f64; 4],
}

/// The vehicle of a case.
#[derive(Clone, Debug)]
pub struct Vehicle {
    /// The case (its road).
    pub case: Case,
    /// The body.
    pub body: Body,
    /// The corners (suspension, wheel; their contact for the monolithic rover and samples).
    pub corners: [Corner; 4],
    /// Forward speed, m/s.
    pub speed: f64,
    /// Slip.
    pub slip: f64,
}

/// The body's part of a state.
pub fn body_state(x: &VehicleState) -> BodyState {
    std::array::from_fn(|i| x[i])
}

impl Vehicle {
    /// The vehicle of `case` and its state at static equilibrium at t = 0.
    pub fn start(case: Case) -> (Vehicle, VehicleState) {
        let corners = case.corners();
        let (speed, slip) = case.drive();
        let mut x = [0.0; N];
        for (i, c) in corners.iter().enumerate() {
            x[WHEELS + 2 * i] = c.static_height();
        }
        x[X] = corners[0].spec().x0;
        let body = case.setup().body();
        (
            Vehicle {
                case,
                body,
                corners,
                speed,
                slip,
            },
            x,
        )
    }

    /// The contact of wheel `i` at (`y2` m, `v2` m/s) at time `t` s with the front axle at `x`
    /// m (the case's road prepared first).
    pub fn contact(&mut self, i: usize, t: f64, y2: f64, v2: f64, x: f64) -> f64 {
        let (v, s) = (self.speed, self.slip);
        let c = &mut self.corners[i];
        self.case.prepare_road(c, i, t, x, v);
        c.contact_at(t, (y2, v2), x, v, s).fz
    }

    /// The right-hand side in state `x` with the contact force of wheel i given by
    /// `contact(self, i, y2, v2, X)` (the time enters through it alone); returns dx/dt.
    pub fn derivative(
        &mut self,
        x: &VehicleState,
        mut contact: impl FnMut(&mut Vehicle, usize, f64, f64, f64) -> f64,
    ) -> VehicleState {
        let s = body_state(x);
        let attachments = self.body.attachments(&s);
        let mut dx = [0.0; N];
        let mut forces = [0.0; 4];
        for (i, &(z_a, v_a)) in attachments.iter().enumerate() {
            let (y2, v2) = (x[WHEELS + 2 * i], x[WHEELS + 2 * i + 1]);
            let fz = contact(self, i, y2, v2, x[X]);
            let c = &self.corners[i];
            let suspension = c.suspension(z_a, v_a, y2, v2);
            forces[i] = -suspension;
            dx[WHEELS + 2 * i] = v2;
            // The wheel's equation of `Corner::wheel`.
            dx[WHEELS + 2 * i + 1] =
                (suspension - c.static_load() + fz) / c.spec().contact.wheel.m2;
        }
        let acc = self.body.accelerations(&forces, 0.0);
        dx[..WHEELS].copy_from_slice(&Body::derivative(&s, &acc));
        dx[X] = self.speed;
        dx
    }

    /// One RK4 step of the monolithic rover (the contact in place) of `h` s from `t`.
    pub fn monolithic_step(&mut self, t: f64, x: &VehicleState, h: f64) -> VehicleState {
        rk4::step(t, x, h, |t, x| {
            self.derivative(x, |v, i, y2, v2, xf| v.contact(i, t, y2, v2, xf))
        })
    }

    /// The sample of state `x` at `t`: the body's motion, the suspension forces and the
    /// contact forces at the wheels' states.
    pub fn sample(&mut self, t: f64, x: &VehicleState) -> Sample {
        let s = body_state(x);
        let attachments = self.body.attachments(&s);
        let mut out = Sample {
            hpr: [s[HEAVE], s[PITCH], s[ROLL]],
            ..Sample::default()
        };
        for (i, &(z_a, v_a)) in attachments.iter().enumerate() {
            let (y2, v2) = (x[WHEELS + 2 * i], x[WHEELS + 2 * i + 1]);
            out.force[i] = -self.corners[i].suspension(z_a, v_a, y2, v2);
            out.fz[i] = self.contact(i, t, y2, v2, x[X]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{BodyKind, ContactKind, Road};
    use lunar_rover::rover::Rover;

    #[test]
    fn with_the_contact_in_place_it_is_the_monolithic_rover() {
        for contact in [ContactKind::Soil, ContactKind::Rigid] {
            let case = Case {
                road: Road::ClassC,
                body: BodyKind::Lrv,
                contact,
                standing: false,
            };
            let mut rover = Rover::start(case.setup().monolithic()).expect("rover");
            let (mut v, mut x) = Vehicle::start(case);
            assert_eq!(&x[..], &rover.state()[..]);
            let h = 1e-4;
            for k in 0..5000 {
                x = v.monolithic_step(k as f64 * h, &x, h);
                rover.step(h);
            }
            assert_eq!(&x[..], &rover.state()[..], "{contact:?}");
            assert!(x[PITCH].abs() > 1e-5, "it moved: {}", x[PITCH]);
        }
    }

    #[test]
    fn the_start_is_static_on_every_case() {
        for case in Case::all() {
            let (mut v, x) = Vehicle::start(case);
            let s = v.sample(0.0, &x);
            assert_eq!(s.hpr, [0.0; 3], "{}", case.label());
            assert_eq!(s.force, [0.0; 4], "{}", case.label());
            let dx = v.derivative(&x, |v, i, y2, v2, xf| v.contact(i, 0.0, y2, v2, xf));
            assert!(dx[..WHEELS].iter().all(|d| *d == 0.0), "{}", case.label());
        }
    }
}
