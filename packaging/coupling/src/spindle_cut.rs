//! The cut at the wheel spindle (Project Chrono's vehicle co-simulation): the vehicle (body,
//! four suspensions, four wheel masses, [`Vehicle`]) in one model, and one terrain node per
//! wheel with the contact and the soil: the spindle's height and velocity in, the contact force
//! out. What crosses the interface is the design ([`SpindleDesign`]): held values; rates (the
//! vehicle also gives the spindle's acceleration, the node the force's time derivative, the
//! receiver extrapolates); and the contact's partials dFz/dy2, dFz/dv2 passed as signals so that
//! the vehicle predicts the contact force over the step from the spindle motion the node
//! echoes it computed with.
//!
//! The soil of the corners has no memory (the elastic Bekker soil; the hysteretic one is
//! refused by the corners), so a node has no state but its distance along the road; it
//! evaluates [`Corner::contact_at`], the contact of the monolithic rover.

use crate::case::Case;
use crate::master::{Motion, Order, Record, SAMPLE_EVERY, schedule};
use crate::suspension_cut::{DIFF_V, DIFF_Y};
use crate::vehicle::{Vehicle, VehicleState, WHEELS, X};
use lunar_rover::rover::corner::Corner;
use lunar_rover::rover::rk4;
use std::time::Instant;

/// A design of the spindle cut.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SpindleDesign {
    /// Rates as signals: the spindle's acceleration and the contact force's rate, extrapolated.
    pub rates: bool,
    /// The contact's partials as signals, the vehicle predicting the force from the echoed
    /// spindle motion.
    pub partials: bool,
    /// Impulse correction: the node also outputs the integral of its force, and the vehicle
    /// adds over the next step what its prediction from the node's signals fell short of it.
    pub impulse: bool,
}

/// Step of the central difference of the contact force in time before any step is known, s.
const DIFF_T: f64 = 1e-6;

/// What a terrain node outputs.
#[derive(Clone, Copy, Debug, Default)]
struct NodeSignals {
    /// Contact force, N, and its rate along the node's input over the coming step, N/s.
    fz: f64,
    dfz: f64,
    /// dFz/dy2, N/m, and dFz/dv2, N*s/m.
    dfz_dy: f64,
    dfz_dv: f64,
    /// The spindle motion the force was computed with.
    used: Motion,
    /// The integral of the force since the start, N*s.
    impulse: f64,
}

/// One wheel's terrain.
#[derive(Clone, Debug)]
struct Node {
    i: usize,
    case: Case,
    corner: Corner,
    speed: f64,
    slip: f64,
    x_start: f64,
    t: f64,
    input: Motion,
    /// The integral of the force since the start, N*s (with the impulse correction).
    impulse: f64,
    /// Largest sub-step of that integral, s.
    h_max: f64,
    /// The last step, s (0 before the first).
    last_step: f64,
}

impl Node {
    /// The contact force at `t` with the spindle at (`y2` m, `v2` m/s), N.
    fn contact(&mut self, t: f64, y2: f64, v2: f64) -> f64 {
        // The front axle's distance: the node integrates nothing else.
        let x = self.x_start + self.speed * t;
        self.case
            .prepare_road(&mut self.corner, self.i, t, x, self.speed);
        self.corner
            .contact_at(t, (y2, v2), x, self.speed, self.slip)
            .fz
    }

    /// The contact force's rate at `t`: the secant over the coming step (as long as the last
    /// one) along the tangent of the input, the road's own change over the step included. A
    /// secant, not a derivative: on a rough road (the rigid wheel's envelope has corners) the
    /// derivative at an instant says little about the step, and a stiff contact turns that
    /// into large forces.
    fn rate(&mut self, t: f64) -> f64 {
        let d = if self.last_step > 0.0 {
            self.last_step
        } else {
            DIFF_T
        };
        let line = self.input.tangent();
        let (y1, v1) = line.at(t + d);
        let (y0, v0) = line.at(t);
        (self.contact(t + d, y1, v1) - self.contact(t, y0, v0)) / d
    }

    fn along(&mut self, t: f64) -> f64 {
        let (y, v) = self.input.at(t);
        self.contact(t, y, v)
    }

    fn outputs(&mut self) -> NodeSignals {
        let t = self.t;
        let (y, v) = self.input.at(t);
        NodeSignals {
            fz: self.contact(t, y, v),
            dfz: self.rate(t),
            dfz_dy: (self.contact(t, y + DIFF_Y, v) - self.contact(t, y - DIFF_Y, v))
                / (2.0 * DIFF_Y),
            dfz_dv: (self.contact(t, y, v + DIFF_V) - self.contact(t, y, v - DIFF_V))
                / (2.0 * DIFF_V),
            used: self.input.rebased(t),
            impulse: self.impulse,
        }
    }

    /// Advances by `h` s: the integral of the force along the input (RK4 sub-steps of at most
    /// `h_max`), when the design needs it.
    fn advance(&mut self, h: f64, integrate: bool) {
        if integrate {
            let i = rk4::advance(self.t, &[self.impulse], h, self.h_max, |t, _| {
                [self.along(t)]
            });
            self.impulse = i[0];
        }
        self.t += h;
        self.last_step = h;
    }
}

/// The vehicle side.
#[derive(Clone, Debug)]
struct VehicleSide {
    design: SpindleDesign,
    vehicle: Vehicle,
    h_max: f64,
    t: f64,
    x: VehicleState,
    inputs: [Held; 4],
}

/// What the vehicle holds of one node's signals over a step: since when, the signals and the
/// impulse correction (N).
#[derive(Clone, Copy, Debug, Default)]
struct Held {
    t0: f64,
    s: NodeSignals,
    correction: f64,
}

impl VehicleSide {
    fn derivative(&mut self, t: f64, x: &VehicleState) -> VehicleState {
        let me = self.clone_inputs();
        self.vehicle
            .derivative(x, |_, i, y2, v2, _| me.contact(i, t, y2, v2))
    }

    /// The part of the side the prediction reads (so that the vehicle can be borrowed).
    fn clone_inputs(&self) -> Predictor {
        Predictor {
            design: self.design,
            inputs: self.inputs,
        }
    }

    fn outputs(&mut self) -> [Motion; 4] {
        let (t, x) = (self.t, self.x);
        let dx = self.derivative(t, &x);
        std::array::from_fn(|i| Motion {
            t0: t,
            z: x[WHEELS + 2 * i],
            dz: x[WHEELS + 2 * i + 1],
            v: x[WHEELS + 2 * i + 1],
            a: dx[WHEELS + 2 * i + 1],
            extrapolated: self.design.rates,
            curved: self.design.rates,
        })
    }

    fn advance(&mut self, h: f64) {
        let x = self.x;
        self.x = rk4::advance(self.t, &x, h, self.h_max, |t, x| self.derivative(t, x));
        self.t += h;
    }
}

/// The prediction's data, apart from the vehicle.
#[derive(Clone, Copy, Debug)]
struct Predictor {
    design: SpindleDesign,
    inputs: [Held; 4],
}

impl Predictor {
    /// The predicted contact force of wheel `i` at `t` with the spindle at (`y2` m, `v2`
    /// m/s), N.
    fn contact(&self, i: usize, t: f64, y2: f64, v2: f64) -> f64 {
        let Held { t0, s, correction } = &self.inputs[i];
        let mut f = s.fz;
        if self.design.rates {
            f += s.dfz * (t - t0);
        }
        if self.design.partials {
            let (yu, vu) = s.used.tangent().at(t);
            f += s.dfz_dy * (y2 - yu) + s.dfz_dv * (v2 - vu);
        }
        // The contact pushes, never pulls (the correction is momentum owed, added after).
        f.max(0.0) + correction
    }
}

/// The system of `case` under `design` at communication step `h` s in transfer order `order`.
pub fn run(case: Case, design: SpindleDesign, order: Order, h: f64) -> Record {
    let clock = Instant::now();
    let setup = case.setup();
    let (vehicle, x) = Vehicle::start(case);
    let mut nodes: Vec<Node> = case
        .corners()
        .into_iter()
        .enumerate()
        .map(|(i, corner)| Node {
            i,
            case,
            x_start: x[X],
            corner,
            speed: vehicle.speed,
            slip: vehicle.slip,
            t: 0.0,
            input: Motion::default(),
            impulse: 0.0,
            h_max: setup.corner.h_max,
            last_step: 0.0,
        })
        .collect();
    let mut side = VehicleSide {
        design,
        vehicle,
        h_max: setup.corner.h_max,
        t: 0.0,
        x,
        inputs: [Held::default(); 4],
    };
    let transfer = |side: &mut VehicleSide, nodes: &mut [Node]| {
        let read = |nodes: &mut [Node]| -> [NodeSignals; 4] {
            std::array::from_fn(|i| nodes[i].outputs())
        };
        let give = |nodes: &mut [Node], m: [Motion; 4]| {
            for (n, m) in nodes.iter_mut().zip(m) {
                n.input = m;
            }
        };
        let set = |side: &mut VehicleSide, f: [NodeSignals; 4]| {
            let (t, d) = (side.t, side.design);
            for (u, s) in side.inputs.iter_mut().zip(f) {
                let h = t - u.t0;
                let correction = if d.impulse && h > 0.0 {
                    let rate = if d.rates { u.s.dfz } else { 0.0 };
                    let mut said = positive_integral(u.s.fz, rate, h);
                    if d.partials && u.s.used.curved {
                        // The prediction from the tangent gave the curve's part too:
                        // dFz/dy2 (a tau^2 / 2) over the step.
                        said += u.s.dfz_dy * u.s.used.a * h * h * h / 6.0;
                    }
                    (s.impulse - u.s.impulse - said) / h
                } else {
                    0.0
                };
                *u = Held {
                    t0: t,
                    s,
                    correction,
                };
            }
        };
        match order {
            Order::Jacobi => {
                let m = side.outputs();
                let f = read(nodes);
                set(side, f);
                give(nodes, m);
            }
            Order::MotionFirst => {
                let m = side.outputs();
                give(nodes, m);
                let f = read(nodes);
                set(side, f);
            }
            Order::ForceFirst => {
                let f = read(nodes);
                set(side, f);
                let m = side.outputs();
                give(nodes, m);
            }
        }
    };
    let mut record = Record::default();
    // Both sides start at the static equilibrium (their FMUs' start values): the nodes with
    // the static spindle height, the vehicle with the static contact forces. A vehicle whose
    // force inputs started at zero would, in Jacobi order, send the wheels' free fall as the
    // first step's spindle acceleration.
    for (i, n) in nodes.iter_mut().enumerate() {
        n.input.z = x[WHEELS + 2 * i];
        side.inputs[i].s.fz = side.vehicle.corners[i].static_load();
        side.inputs[i].s.used.z = x[WHEELS + 2 * i];
    }
    transfer(&mut side, &mut nodes);
    record.push(0.0, side.vehicle.sample(0.0, &side.x));
    let (per, n) = schedule(h, case.stop());
    for k in 1..=n {
        for _ in 0..per {
            side.advance(h);
            for node in nodes.iter_mut() {
                node.advance(h, design.impulse);
            }
            transfer(&mut side, &mut nodes);
        }
        let t = k as f64 * SAMPLE_EVERY;
        let s = side.vehicle.sample(side.t, &side.x);
        if !record.push(t, s) {
            break;
        }
    }
    record.wall = clock.elapsed().as_secs_f64();
    record
}

/// The integral over `[0, h]` of `max(0, f + r tau)` (N*s for `f` N, `r` N/s, `h` s): the
/// impulse of a clamped linear force.
fn positive_integral(f: f64, r: f64, h: f64) -> f64 {
    let end = f + r * h;
    if f >= 0.0 && end >= 0.0 {
        0.5 * (f + end) * h
    } else if f <= 0.0 && end <= 0.0 {
        0.0
    } else {
        // One sign change, at tau0 = -f / r: the positive triangle.
        let tau0 = -f / r;
        if f > 0.0 {
            0.5 * f * tau0
        } else {
            0.5 * end * (h - tau0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::positive_integral;

    #[test]
    fn the_clamped_impulse_is_the_positive_part() {
        assert_eq!(positive_integral(2.0, 1.0, 2.0), 6.0);
        assert_eq!(positive_integral(-2.0, -1.0, 2.0), 0.0);
        // 2 - 2 tau over [0, 2]: the triangle up to tau = 1.
        assert_eq!(positive_integral(2.0, -2.0, 2.0), 1.0);
        assert_eq!(positive_integral(-2.0, 2.0, 2.0), 1.0);
    }
}
