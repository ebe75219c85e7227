//! The cut at the suspension (today's `LunarRover.ssp`): one chassis (the body) and four
//! corners (wheel, suspension, contact), the chassis giving each corner its attachment point's
//! motion, each corner giving the chassis its suspension's force. What crosses the interface
//! is the design ([`SuspensionDesign`]): held values; rates as ordinary signals (the chassis
//! also gives the attachment's acceleration, the corner the force's time derivative, and the
//! receiver extrapolates); and the chassis' prediction of the force over the step from the
//! corner's stiffness and damping, fixed (`k_coupling`, `c_coupling`) or passed as signals, with
//! or without the corner's linearised wheel.
//!
//! Both sides integrate as the FMUs do (classical RK4 at sub-steps of at most `h_max`, the
//! corner through [`Corner::wheel`], the chassis through [`Body`]); the chassis leaves out its
//! ride metrics (the Wk filters), which do not act on the motion.

use crate::case::Case;
use crate::master::{Motion, Order, Record, schedule};
use crate::vehicle::Sample;
use lunar_rover::rover::body::{Body, BodyState, HEAVE, PITCH, ROLL};
use lunar_rover::rover::corner::Corner;
use lunar_rover::rover::rk4;
use std::time::Instant;

/// How the chassis predicts a corner's force over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Prediction {
    /// The force as received (held, or extrapolated with its rate).
    Off,
    /// Corrected by fixed stiffness `k` N/m and damping `c` N*s/m on the attachment's motion
    /// since the anchor (today's `k_coupling`, `c_coupling`).
    Fixed {
        /// Stiffness, N/m.
        k: f64,
        /// Damping, N*s/m.
        c: f64,
    },
    /// Corrected by the corner's own dF/dz_a and dF/dv_a, passed as signals.
    Partials,
    /// Corrected through the corner's linearised wheel, passed as signals (the suspension's
    /// k and c, the wheel mass, the contact's dFz/dy2 and dFz/dv2): the chassis integrates the
    /// wheel's deviation under the attachment's deviation over the step, so that the predicted
    /// force includes the wheel's response.
    Wheel,
}

/// Which attachment motion the prediction corrects from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The chassis' own attachment motion at the step's start (today's chassis).
    Own,
    /// The attachment motion the corner computed its force with, which the corner echoes as
    /// outputs: right in any transfer order.
    Echo,
}

/// A design of the suspension cut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuspensionDesign {
    /// Rates as signals: the attachment's acceleration and the force's rate, extrapolated.
    pub rates: bool,
    /// The chassis' force prediction.
    pub prediction: Prediction,
    /// Its anchor.
    pub anchor: Anchor,
    /// Impulse correction: the corner also outputs the integral of its force, and the
    /// chassis adds, over the next step, what the force it applied from the corner's signals
    /// fell short of that impulse over the last step (so that the momentum given to the body
    /// is the corner's, one step late).
    pub impulse: bool,
    /// The chassis' effective mass at each attachment point as a signal: the corner moves its
    /// attachment, over the step, as that mass under its force's departure from its own
    /// prediction (the chassis' response to the corner, seen from the corner).
    pub interface_mass: bool,
}

/// What a corner outputs.
#[derive(Clone, Copy, Debug, Default)]
struct CornerSignals {
    /// Force on the chassis, N, and its time derivative, N/s.
    f: f64,
    df: f64,
    /// The suspension's stiffness (N/m) and damping (N*s/m): minus dF/dz_a, dF/dv_a.
    k: f64,
    c: f64,
    /// The wheel's mass, kg, and the contact's dFz/dy2 (N/m) and dFz/dv2 (N*s/m).
    m2: f64,
    dfz_dy: f64,
    dfz_dv: f64,
    /// The attachment motion the force was computed with (the corner's input now).
    used: Motion,
    /// The integral of the force since the start, N*s.
    impulse: f64,
}

/// One corner as its FMU runs it.
#[derive(Clone, Debug)]
struct CornerSide {
    i: usize,
    case: Case,
    corner: Corner,
    speed: f64,
    slip: f64,
    t: f64,
    /// `[y2, v2, X, integral of the force on the chassis, the attachment's deviation from
    /// its input (m, m/s)]`.
    x: [f64; 6],
    input: Motion,
    /// The chassis' effective mass at the attachment point, kg, when the design passes it.
    interface_mass: Option<f64>,
    /// The force (N) and its rate (N/s) the corner predicts for itself over the step, from
    /// its start: what the chassis will push back against.
    reference: (f64, f64),
}

/// Steps of the central differences of the contact force: in y2, m, and v2, m/s.
pub const DIFF_Y: f64 = 1e-7;
/// See [`DIFF_Y`].
pub const DIFF_V: f64 = 1e-5;

impl CornerSide {
    fn derivative(&mut self, t: f64, x: &[f64; 6]) -> [f64; 6] {
        let (z, v) = self.input.at(t);
        self.case
            .prepare_road(&mut self.corner, self.i, t, x[2], self.speed);
        let e = self.corner.wheel(
            t,
            (z + x[4], v + x[5]),
            (x[0], x[1]),
            x[2],
            self.speed,
            self.slip,
        );
        let f = -e.suspension;
        // The attachment as the chassis' effective mass under what the corner's force does
        // beyond its own prediction.
        let dv = match self.interface_mass {
            Some(m) => (f - self.reference.0 - self.reference.1 * (t - self.t)) / m,
            None => 0.0,
        };
        [x[1], e.acceleration, self.speed, f, x[5], dv]
    }

    fn advance(&mut self, h: f64) {
        self.x[4] = 0.0;
        self.x[5] = 0.0;
        if self.interface_mass.is_some() {
            let s = self.outputs();
            self.reference = (s.f, s.df);
        }
        let h_max = self.corner.spec().h_max;
        let x = self.x;
        self.x = rk4::advance(self.t, &x, h, h_max, |t, x| self.derivative(t, x));
        self.t += h;
    }

    fn contact(&mut self, y2: f64, v2: f64) -> f64 {
        let (t, x) = (self.t, self.x[2]);
        self.case
            .prepare_road(&mut self.corner, self.i, t, x, self.speed);
        self.corner
            .contact_at(t, (y2, v2), x, self.speed, self.slip)
            .fz
    }

    fn outputs(&mut self) -> CornerSignals {
        let (t, [y2, v2, _, impulse, _, _]) = (self.t, self.x);
        let at_input = [self.x[0], self.x[1], self.x[2], self.x[3], 0.0, 0.0];
        let a2 = self.derivative(t, &at_input)[1];
        let (z, v) = self.input.at(t);
        let (dz, dv) = self.input.rates(t);
        let p = self.corner.spec();
        let (k, c, m2) = (p.suspension.k, p.suspension.c, p.contact.wheel.m2);
        let dfz_dy =
            (self.contact(y2 + DIFF_Y, v2) - self.contact(y2 - DIFF_Y, v2)) / (2.0 * DIFF_Y);
        let dfz_dv =
            (self.contact(y2, v2 + DIFF_V) - self.contact(y2, v2 - DIFF_V)) / (2.0 * DIFF_V);
        CornerSignals {
            f: -self.corner.suspension(z, v, y2, v2),
            // d/dt of -(k (y2s + z_a - y2) + c (v_a - v2)).
            df: -(k * (dz - v2) + c * (dv - a2)),
            k,
            c,
            m2,
            dfz_dy,
            dfz_dv,
            used: self.input.rebased(t),
            impulse,
        }
    }
}

/// What the chassis holds of one corner's signals over a step.
#[derive(Clone, Copy, Debug, Default)]
struct ForceInput {
    t0: f64,
    s: CornerSignals,
    /// The impulse correction over this step, N.
    correction: f64,
}

/// The chassis' state: the body and the deviation (m, m/s) of each corner's linearised wheel
/// ([`Prediction::Wheel`]).
type ChassisState = [f64; 14];

/// The chassis as its FMU runs it (without its ride metrics).
#[derive(Clone, Debug)]
struct ChassisSide {
    design: SuspensionDesign,
    body: Body,
    h_max: f64,
    t: f64,
    x: ChassisState,
    inputs: [ForceInput; 4],
    /// The attachment motions the prediction corrects from over the current step.
    anchor: [Motion; 4],
}

fn body_of(x: &ChassisState) -> BodyState {
    std::array::from_fn(|i| x[i])
}

impl ChassisSide {
    /// The predicted forces at `t` in state `x` corrected from the attachment motions
    /// `anchor` (none without an anchor), and the derivatives of the wheel deviations.
    fn forces(
        &self,
        t: f64,
        x: &ChassisState,
        anchor: Option<&[Motion; 4]>,
    ) -> ([f64; 4], [f64; 8]) {
        let at = self.body.attachments(&body_of(x));
        let mut f = [0.0; 4];
        let mut dd = [0.0; 8];
        for i in 0..4 {
            let u = &self.inputs[i];
            let tau = t - u.t0;
            let mut fi = u.s.f + u.correction;
            if self.design.rates {
                fi += u.s.df * tau;
            }
            let Some(anchor) = anchor else {
                f[i] = fi;
                continue;
            };
            let (za, va) = anchor[i].at(t);
            let (dz, dv) = (at[i].0 - za, at[i].1 - va);
            match self.design.prediction {
                Prediction::Off => {}
                Prediction::Fixed { k, c } => fi -= k * dz + c * dv,
                Prediction::Partials => fi -= u.s.k * dz + u.s.c * dv,
                Prediction::Wheel => {
                    let (dy, dyv) = (x[6 + 2 * i], x[7 + 2 * i]);
                    let spring = u.s.k * (dz - dy) + u.s.c * (dv - dyv);
                    fi -= spring;
                    dd[2 * i] = dyv;
                    dd[2 * i + 1] = (spring + u.s.dfz_dy * dy + u.s.dfz_dv * dyv) / u.s.m2;
                }
            }
            f[i] = fi;
        }
        (f, dd)
    }

    fn derivative(&self, t: f64, x: &ChassisState) -> ChassisState {
        let (f, dd) = self.forces(t, x, Some(&self.anchor));
        let s = body_of(x);
        let acc = self.body.accelerations(&f, 0.0);
        let mut dx = [0.0; 14];
        dx[..6].copy_from_slice(&Body::derivative(&s, &acc));
        dx[6..].copy_from_slice(&dd);
        dx
    }

    /// The attachment motions now: heights, velocities and (under the current forces)
    /// accelerations, given as extrapolated when the design passes rates. The forces now are
    /// the inputs corrected from the corners' echoed motion; from its own motion (today's
    /// chassis) the correction is zero now.
    fn outputs(&self) -> [Motion; 4] {
        let s = body_of(&self.x);
        let echo = self.inputs.map(|u| u.s.used.tangent());
        let anchor = (self.design.anchor == Anchor::Echo).then_some(&echo);
        let (f, _) = self.forces(self.t, &self.x, anchor);
        let acc = self.body.accelerations(&f, 0.0);
        let pos = self.body.corner_positions();
        std::array::from_fn(|i| {
            let (z, v) = Body::point(pos[i], &s);
            Motion {
                t0: self.t,
                z,
                dz: v,
                v,
                a: Body::point_acceleration(pos[i], &acc),
                extrapolated: self.design.rates,
                curved: self.design.rates,
            }
        })
    }

    /// The body's effective mass at each attachment point, kg: `1/(1/M + x^2/I_pitch +
    /// y^2/I_roll)`, the mass a force there alone accelerates (a signal of the design that
    /// passes it; constant for this rigid body).
    fn effective_masses(&self) -> [f64; 4] {
        let b = &self.body;
        b.corner_positions()
            .map(|(x, y)| 1.0 / (1.0 / b.mass + x * x / b.pitch_inertia + y * y / b.roll_inertia))
    }

    fn set_inputs(&mut self, s: [CornerSignals; 4]) {
        for (u, s) in self.inputs.iter_mut().zip(s) {
            let h = self.t - u.t0;
            let correction = if self.design.impulse && h > 0.0 {
                // What the corner pushed over the last step against what its signals said.
                let mut said = h
                    * (u.s.f
                        + if self.design.rates {
                            0.5 * u.s.df * h
                        } else {
                            0.0
                        });
                if u.s.used.curved && self.design.anchor == Anchor::Echo {
                    // The prediction from the tangent gave the curve's part too, through the
                    // spring: -k (a tau^2 / 2) over the step (the wheel's response left out).
                    said -= u.s.k * u.s.used.a * h * h * h / 6.0;
                }
                (s.impulse - u.s.impulse - said) / h
            } else {
                0.0
            };
            *u = ForceInput {
                t0: self.t,
                s,
                correction,
            };
        }
        // The corners' wheels are where their forces say: no deviation yet.
        self.x[6..].fill(0.0);
    }

    fn advance(&mut self, h: f64) {
        self.anchor = match self.design.anchor {
            Anchor::Own => self.outputs(),
            Anchor::Echo => self.inputs.map(|u| u.s.used.tangent()),
        };
        let x = self.x;
        self.x = rk4::advance(self.t, &x, h, self.h_max, |t, x| self.derivative(t, x));
        self.t += h;
    }
}

/// The system of `case` under `design` at communication step `h` s in transfer order `order`.
pub fn run(case: Case, design: SuspensionDesign, order: Order, h: f64) -> Record {
    let clock = Instant::now();
    let setup = case.setup();
    let (speed, slip) = case.drive();
    let mut corners: Vec<CornerSide> = case
        .corners()
        .into_iter()
        .enumerate()
        .map(|(i, corner)| CornerSide {
            i,
            case,
            x: [corner.static_height(), 0.0, corner.spec().x0, 0.0, 0.0, 0.0],
            corner,
            speed,
            slip,
            t: 0.0,
            input: Motion::default(),
            interface_mass: None,
            reference: (0.0, 0.0),
        })
        .collect();
    let mut chassis = ChassisSide {
        design,
        body: setup.body(),
        h_max: setup.chassis.h_max,
        t: 0.0,
        x: [0.0; 14],
        inputs: [ForceInput::default(); 4],
        anchor: [Motion::default(); 4],
    };
    let transfer = |chassis: &mut ChassisSide, corners: &mut [CornerSide]| {
        let read_forces = |corners: &mut [CornerSide]| -> [CornerSignals; 4] {
            std::array::from_fn(|i| corners[i].outputs())
        };
        let masses = chassis.effective_masses();
        let give_motion = |corners: &mut [CornerSide], m: [Motion; 4]| {
            for ((c, m), mass) in corners.iter_mut().zip(m).zip(masses) {
                c.input = m;
                c.interface_mass = design.interface_mass.then_some(mass);
            }
        };
        match order {
            Order::Jacobi => {
                let m = chassis.outputs();
                let f = read_forces(corners);
                chassis.set_inputs(f);
                give_motion(corners, m);
            }
            Order::MotionFirst => {
                give_motion(corners, chassis.outputs());
                let f = read_forces(corners);
                chassis.set_inputs(f);
            }
            Order::ForceFirst => {
                let f = read_forces(corners);
                chassis.set_inputs(f);
                give_motion(corners, chassis.outputs());
            }
        }
    };
    let mut record = Record::default();
    transfer(&mut chassis, &mut corners);
    record.push(0.0, sample(&chassis, &mut corners));
    let (per, n) = schedule(h, case.stop());
    'run: for k in 1..=n {
        for _ in 0..per {
            chassis.advance(h);
            for c in corners.iter_mut() {
                c.advance(h);
            }
            transfer(&mut chassis, &mut corners);
        }
        if !record.push(
            k as f64 * crate::master::SAMPLE_EVERY,
            sample(&chassis, &mut corners),
        ) {
            break 'run;
        }
    }
    record.wall = clock.elapsed().as_secs_f64();
    record
}

/// The system's sample now: the chassis' motion, the suspension forces between the chassis'
/// attachment points and the corners' wheels, and the wheels' contact forces.
fn sample(chassis: &ChassisSide, corners: &mut [CornerSide]) -> Sample {
    let s = body_of(&chassis.x);
    let at = chassis.body.attachments(&s);
    let mut out = Sample {
        hpr: [s[HEAVE], s[PITCH], s[ROLL]],
        ..Sample::default()
    };
    for (i, c) in corners.iter_mut().enumerate() {
        let [y2, v2, ..] = c.x;
        out.force[i] = -c.corner.suspension(at[i].0, at[i].1, y2, v2);
        out.fz[i] = c.contact(y2, v2);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{BodyKind, ContactKind, Road};
    use lunar_rover::rover::chassis::ChassisRun;
    use lunar_rover::rover::corner_run::{CornerInputs, CornerRun};

    const CASE: Case = Case {
        road: Road::ClassC,
        body: BodyKind::Lrv,
        contact: ContactKind::Soil,
        standing: false,
    };

    fn corner_side(input: Motion) -> CornerSide {
        let corner = CASE.corners()[0].clone();
        let (speed, slip) = CASE.drive();
        CornerSide {
            i: 0,
            case: CASE,
            x: [corner.static_height(), 0.0, corner.spec().x0, 0.0, 0.0, 0.0],
            corner,
            speed,
            slip,
            t: 0.0,
            input,
            interface_mass: None,
            reference: (0.0, 0.0),
        }
    }

    fn held(z: f64, v: f64) -> Motion {
        Motion {
            z,
            dz: 0.0,
            v,
            ..Motion::default()
        }
    }

    #[test]
    fn the_corner_side_is_the_corner_fmus_run() {
        let mut side = corner_side(held(0.003, 0.02));
        let (v, s) = CASE.drive();
        let mut run = CornerRun::start(CASE.corners()[0].clone(), 0.0).expect("run");
        let u = CornerInputs {
            z_a: 0.003,
            v_a: 0.02,
            v,
            q_ext: 0.0,
            s,
        };
        for _ in 0..50 {
            side.advance(1e-3);
            run.advance(1e-3, &u).expect("step");
        }
        assert_eq!(&side.x[..3], &run.state()[..3]);
        assert!((side.x[0] - CASE.corners()[0].static_height()).abs() > 1e-4);
    }

    #[test]
    fn the_chassis_side_is_the_chassis_fmus_body() {
        let setup = CASE.setup();
        let design = SuspensionDesign {
            rates: false,
            prediction: Prediction::Fixed {
                k: setup.chassis.k_coupling,
                c: setup.chassis.c_coupling,
            },
            anchor: Anchor::Own,
            impulse: false,
            interface_mass: false,
        };
        let mut side = ChassisSide {
            design,
            body: setup.body(),
            h_max: setup.chassis.h_max,
            t: 0.0,
            x: [0.0; 14],
            inputs: [ForceInput::default(); 4],
            anchor: [Motion::default(); 4],
        };
        let mut run = ChassisRun::start(&setup.chassis, 0.0).expect("run");
        let forces = [40.0, -15.0, 25.0, 5.0];
        for k in 0..20 {
            let t = k as f64 * 1e-3;
            let f = forces.map(|f| CornerSignals {
                f: f * (1.0 + t),
                ..CornerSignals::default()
            });
            side.set_inputs(f);
            side.advance(1e-3);
            run.step(t, 1e-3, &forces.map(|f| f * (1.0 + t)))
                .expect("step");
        }
        for j in 0..6 {
            let (a, b) = (side.x[j], run.state()[j]);
            assert!((a - b).abs() <= 1e-14 * b.abs().max(1e-9), "{j}: {a} {b}");
        }
        assert!(side.x[2].abs() > 1e-6, "it pitched");
    }

    #[test]
    fn an_extrapolated_input_without_rates_is_the_held_one_and_tends_to_it_with_the_step() {
        let line = |a: f64| Motion {
            a,
            extrapolated: true,
            curved: true,
            ..held(0.003, 0.02)
        };
        // No rates: the same run to the last bit.
        let (mut a, mut b) = (corner_side(held(0.003, 0.02)), corner_side(line(0.0)));
        a.advance(2e-3);
        b.advance(2e-3);
        assert_eq!(a.x, b.x);
        // With an acceleration: the difference after one step falls faster than the step.
        let gap = |h: f64| {
            let (mut a, mut b) = (corner_side(held(0.003, 0.02)), corner_side(line(2.0)));
            a.advance(h);
            b.advance(h);
            (a.x[0] - b.x[0]).abs()
        };
        let (g2, g1) = (gap(2e-3), gap(1e-3));
        assert!(g1 > 0.0 && g2 / g1 > 4.0, "{g2:e} {g1:e}");
    }
}
