//! The study: every design on every case at every step and transfer order, against the
//! monolithic rover of the same vehicle, and the target each must reach.

use crate::case::Case;
use crate::master::{Order, Record, SAMPLE_EVERY, schedule};
use crate::spindle_cut::{self, SpindleDesign};
use crate::suspension_cut::{self, Anchor, Prediction, SuspensionDesign};
use crate::vehicle::{Sample, Vehicle};
use lunar_rover::math;
use std::time::Instant;

/// The communication steps of the study, s.
pub const STEPS: [f64; 5] = [0.01, 0.005, 0.002, 0.001, 0.0005];

/// Where a design cuts the system, and what it passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cut {
    /// At the suspension (chassis and corners).
    Suspension(SuspensionDesign),
    /// At the wheel spindle (vehicle and terrain nodes).
    Spindle(SpindleDesign),
}

/// A design with its name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    /// Short key, e.g. `a1`.
    pub key: &'static str,
    /// What it is, in a few words.
    pub label: &'static str,
    /// The cut and what crosses it.
    pub cut: Cut,
}

impl Design {
    /// Runs it on `case` at step `h` s in `order`.
    pub fn run(&self, case: Case, order: Order, h: f64) -> Record {
        match self.cut {
            Cut::Suspension(d) => suspension_cut::run(case, d, order, h),
            Cut::Spindle(d) => spindle_cut::run(case, d, order, h),
        }
    }

    /// True for the spindle cut (its forces are the contact forces).
    pub fn is_spindle(&self) -> bool {
        matches!(self.cut, Cut::Spindle(_))
    }
}

/// Every design of the study; `k`, `c` the fixed prediction of today's chassis (N/m, N*s/m).
pub fn designs(k: f64, c: f64) -> Vec<Design> {
    let sus = |rates, prediction, anchor| {
        Cut::Suspension(SuspensionDesign {
            rates,
            prediction,
            anchor,
            impulse: false,
            interface_mass: false,
        })
    };
    let sus_i = |rates, prediction, anchor| {
        Cut::Suspension(SuspensionDesign {
            rates,
            prediction,
            anchor,
            impulse: true,
            interface_mass: false,
        })
    };
    let fixed = Prediction::Fixed { k, c };
    let spin = |rates, partials| {
        Cut::Spindle(SpindleDesign {
            rates,
            partials,
            impulse: false,
        })
    };
    let spin_i = |rates, partials| {
        Cut::Spindle(SpindleDesign {
            rates,
            partials,
            impulse: true,
        })
    };
    vec![
        Design {
            key: "a0",
            label: "suspension cut, held, no prediction",
            cut: sus(false, Prediction::Off, Anchor::Own),
        },
        Design {
            key: "a1",
            label: "suspension cut, held, fixed k_coupling/c_coupling (today)",
            cut: sus(false, fixed, Anchor::Own),
        },
        Design {
            key: "b0",
            label: "suspension cut, rates extrapolated, no prediction",
            cut: sus(true, Prediction::Off, Anchor::Own),
        },
        Design {
            key: "b1",
            label: "suspension cut, rates extrapolated, fixed k_coupling/c_coupling",
            cut: sus(true, fixed, Anchor::Own),
        },
        Design {
            key: "c1",
            label: "suspension cut, held, k and c as signals, echoed anchor",
            cut: sus(false, Prediction::Partials, Anchor::Echo),
        },
        Design {
            key: "c2",
            label: "suspension cut, rates, k and c as signals, echoed anchor",
            cut: sus(true, Prediction::Partials, Anchor::Echo),
        },
        Design {
            key: "c3",
            label: "suspension cut, held, linearised wheel as signals, echoed anchor",
            cut: sus(false, Prediction::Wheel, Anchor::Echo),
        },
        Design {
            key: "c4",
            label: "suspension cut, rates, linearised wheel as signals, echoed anchor",
            cut: sus(true, Prediction::Wheel, Anchor::Echo),
        },
        Design {
            key: "c5",
            label: "suspension cut, rates, linearised wheel, echoed anchor, the chassis' interface mass to the corner",
            cut: Cut::Suspension(SuspensionDesign {
                rates: true,
                prediction: Prediction::Wheel,
                anchor: Anchor::Echo,
                impulse: false,
                interface_mass: true,
            }),
        },
        Design {
            key: "d0",
            label: "spindle cut, held",
            cut: spin(false, false),
        },
        Design {
            key: "d1",
            label: "spindle cut, rates extrapolated",
            cut: spin(true, false),
        },
        Design {
            key: "d2",
            label: "spindle cut, held, contact partials as signals, echoed anchor",
            cut: spin(false, true),
        },
        Design {
            key: "d3",
            label: "spindle cut, rates, contact partials as signals, echoed anchor",
            cut: spin(true, true),
        },
        Design {
            key: "e1",
            label: "suspension cut, held, fixed k/c prediction, impulse correction",
            cut: sus_i(false, fixed, Anchor::Own),
        },
        Design {
            key: "e2",
            label: "suspension cut, rates, linearised wheel, impulse correction",
            cut: sus_i(true, Prediction::Wheel, Anchor::Echo),
        },
        Design {
            key: "e3",
            label: "spindle cut, held, contact partials, impulse correction",
            cut: spin_i(false, true),
        },
        Design {
            key: "e4",
            label: "spindle cut, rates, contact partials, impulse correction",
            cut: spin_i(true, true),
        },
    ]
}

/// The monolithic rover of `case` (RK4 at the corners' `h_max`), sampled as the runs are.
pub fn reference(case: Case) -> Record {
    reference_at(case, case.setup().corner.h_max)
}

/// The monolithic rover of `case` at RK4 steps of `h` s (a divisor of [`SAMPLE_EVERY`]).
pub fn reference_at(case: Case, h: f64) -> Record {
    let clock = Instant::now();
    let (mut v, mut x) = Vehicle::start(case);
    let (per, n) = schedule(h, case.stop());
    let mut r = Record::default();
    r.push(0.0, v.sample(0.0, &x));
    let mut t = 0.0;
    for k in 1..=n {
        for _ in 0..per {
            x = v.monolithic_step(t, &x, h);
            t += h;
        }
        let tk = k as f64 * SAMPLE_EVERY;
        r.push(tk, v.sample(tk, &x));
    }
    r.wall = clock.elapsed().as_secs_f64();
    r
}

/// Errors of a run: heave, pitch, roll, suspension force, contact force, each the largest
/// |system - monolithic| over the run relative to the monolithic peak-to-peak (the forces:
/// the largest over the four corners, each relative to its own peak-to-peak); infinite for a
/// run that diverged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors(pub [f64; 5]);

impl Errors {
    /// The errors of `run` against `reference`.
    pub fn of(run: &Record, reference: &Record) -> Errors {
        if run.diverged.is_some() || run.samples.len() != reference.samples.len() {
            return Errors([f64::INFINITY; 5]);
        }
        let pick = |s: &Sample| -> [f64; 11] {
            let mut v = [0.0; 11];
            v[..3].copy_from_slice(&s.hpr);
            v[3..7].copy_from_slice(&s.force);
            v[7..].copy_from_slice(&s.fz);
            v
        };
        let mut lo = [f64::MAX; 11];
        let mut hi = [f64::MIN; 11];
        let mut worst = [0.0f64; 11];
        for (a, b) in run.samples.iter().zip(&reference.samples) {
            let (a, b) = (pick(a), pick(b));
            for j in 0..11 {
                lo[j] = lo[j].min(b[j]);
                hi[j] = hi[j].max(b[j]);
                worst[j] = worst[j].max((a[j] - b[j]).abs());
            }
        }
        let rel: Vec<f64> = (0..11).map(|j| worst[j] / (hi[j] - lo[j])).collect();
        let max = |r: &[f64]| r.iter().fold(0.0f64, |m, v| m.max(*v));
        Errors([rel[0], rel[1], rel[2], max(&rel[3..7]), max(&rel[7..])])
    }

    /// The largest of heave, pitch and roll.
    pub fn body(&self) -> f64 {
        self.0[..3].iter().fold(0.0f64, |m, v| m.max(*v))
    }

    /// The interface force of the cut: the suspension force, or the contact force for the
    /// spindle cut.
    pub fn force(&self, spindle: bool) -> f64 {
        self.0[if spindle { 4 } else { 3 }]
    }
}

/// One measured cell: a design on a case in an order at a step.
#[derive(Clone, Copy, Debug)]
pub struct Cell {
    /// Index of the design in [`designs`].
    pub design: usize,
    /// Index of the case in the study's list.
    pub case: usize,
    /// The order.
    pub order: Order,
    /// The step, s.
    pub step: f64,
    /// The errors.
    pub errors: Errors,
    /// Wall-clock seconds per simulated second.
    pub cost: f64,
}

/// The target of the brief on the cells of one design, case and order (ordered as
/// [`STEPS`]): at 1 ms body within 0.5 % and the interface force within 1 %; at 10 ms bounded
/// and within 5 %; the error falling at least first order from 10 ms to 0.5 ms (observed
/// order of the body's and the force's error at least 0.95: 20 times smaller).
pub fn meets_target(cells: &[&Cell], spindle: bool) -> bool {
    let at = |h: f64| {
        cells
            .iter()
            .find(|c| (c.step - h).abs() < 1e-12)
            .map(|c| c.errors)
    };
    let (Some(e10), Some(e1), Some(e05)) = (at(0.01), at(0.001), at(0.0005)) else {
        return false;
    };
    let ok1 = e1.body() <= 0.005 && e1.force(spindle) <= 0.01;
    let ok10 = e10.body() <= 0.05 && e10.force(spindle) <= 0.05;
    let order = |a: f64, b: f64| math::ln(a / b) / math::ln(20.0);
    // An error at the reference's own level (1e-6 of the peak-to-peak) cannot fall further.
    let falls = |a: f64, b: f64| a < 1e-6 || order(a, b) >= 0.95;
    ok1 && ok10 && falls(e10.body(), e05.body()) && falls(e10.force(spindle), e05.force(spindle))
}

/// Observed order from the first to the last step of `cells` for error `f`.
pub fn observed_order(cells: &[&Cell], f: impl Fn(&Errors) -> f64) -> f64 {
    let (a, b) = (cells[0], cells[cells.len() - 1]);
    math::ln(f(&a.errors) / f(&b.errors)) / math::ln(a.step / b.step)
}

/// The static start of `design`: the LRV-class rover standing on the flat road for 1 s with
/// `contact` at step `h` s, in every order. Returns whether every sample at t = 0 is exactly
/// zero (motion and suspension forces) and the largest |heave|, |pitch|, |roll| (m, rad) over
/// the runs (infinite if one diverged).
pub fn static_start(design: &Design, contact: crate::case::ContactKind, h: f64) -> (bool, f64) {
    let (mut exact, mut motion) = (true, 0.0f64);
    for order in Order::ALL {
        let r = design.run(Case::standing(contact), order, h);
        if let Some(s0) = r.samples.first() {
            exact &= s0.hpr.iter().chain(&s0.force).all(|v| *v == 0.0);
        }
        if r.diverged.is_some() {
            motion = f64::INFINITY;
        }
        for s in &r.samples {
            motion = s.hpr.iter().fold(motion, |m, v| m.max(v.abs()));
        }
    }
    (exact, motion)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{BodyKind, ContactKind, Road};

    fn case(road: Road) -> Case {
        Case {
            road,
            body: BodyKind::Lrv,
            contact: ContactKind::Soil,
            standing: false,
        }
    }

    fn design(key: &str) -> Design {
        let s = lunar_rover::rover::system::RoverSetup::default();
        designs(s.chassis.k_coupling, s.chassis.c_coupling)
            .into_iter()
            .find(|d| d.key == key)
            .expect("design")
    }

    #[test]
    fn todays_design_gives_the_shipped_systems_error() {
        // The README's table of LunarRover.ssp at 1 ms (Jacobi master): 0.014, 0.044, 0.033.
        let c = case(Road::ClassC);
        let e = Errors::of(&design("a1").run(c, Order::Jacobi, 1e-3), &reference(c));
        for (got, want) in e.0[..3].iter().zip([0.014, 0.044, 0.033]) {
            assert!((got - want).abs() < 6e-4, "{:?}", e.0);
        }
    }

    #[test]
    fn the_recommended_design_reaches_the_target_and_its_error_falls_with_the_step() {
        let c = case(Road::Bump);
        let r = reference(c);
        for order in [Order::Jacobi, Order::MotionFirst] {
            let e = |h: f64| Errors::of(&design("e4").run(c, order, h), &r);
            let (e2, e1) = (e(2e-3), e(1e-3));
            assert!(
                e1.body() <= 0.005 && e1.force(true) <= 0.01,
                "{order:?}: {e1:?}"
            );
            // At least first order: half the step, at most half the error.
            assert!(e1.body() <= 0.5 * e2.body(), "{order:?}: {e2:?} {e1:?}");
            assert!(
                e1.force(true) <= 0.5 * e2.force(true),
                "{order:?}: {e2:?} {e1:?}"
            );
        }
    }

    #[test]
    fn every_design_starts_at_the_exact_static_equilibrium() {
        // Exact at t = 0 at any step; standing still, no drift at 1 ms, nor at 10 ms for the
        // recommended design (a design unstable at 10 ms grows from the equilibrium's
        // rounding: its instability, measured in the study, not a wrong start).
        for d in designs(6260.0, 5753.0) {
            let (exact, _) = static_start(&d, ContactKind::Soil, 0.01);
            assert!(exact, "{}", d.key);
            let (exact, drift) = static_start(&d, ContactKind::Soil, 0.001);
            assert!(exact && drift < 1e-9, "{}: {drift:e}", d.key);
        }
        let (_, drift) = static_start(&design("e4"), ContactKind::Soil, 0.01);
        assert!(drift < 1e-9, "{drift:e}");
    }
}
