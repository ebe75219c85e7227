//! The study's report, as markdown: how it is measured, the designs, which reach the target
//! and at what cost, the reference's own error, the static start, and every table.

use crate::case::Case;
use crate::master::Order;
use crate::study::{self, Cell, Design, Errors, STEPS};
use std::fmt::Write;

/// The hand-written part: what the numbers say and the recommendation.
const DISCUSSION: &str = include_str!("discussion.md");

/// Formats an error (a fraction of the peak-to-peak) as a percentage.
fn pct(e: f64) -> String {
    if !e.is_finite() {
        "div".into()
    } else if e >= 0.1 {
        format!("{:.0}", 100.0 * e)
    } else if e >= 0.01 {
        format!("{:.1}", 100.0 * e)
    } else {
        format!("{:.2}", 100.0 * e)
    }
}

/// The designs and cases a run covers: `COUPLING_DESIGNS` (keys, comma separated) and
/// `COUPLING_CASES` (indices into [`Case::all`]) narrow them, for a quick look.
fn selection() -> (Vec<Design>, Vec<Case>) {
    let setup = lunar_rover::rover::system::RoverSetup::default();
    let keys: Option<Vec<String>> = std::env::var("COUPLING_DESIGNS")
        .ok()
        .map(|v| v.split(',').map(String::from).collect());
    let designs = study::designs(setup.chassis.k_coupling, setup.chassis.c_coupling)
        .into_iter()
        .filter(|d| keys.as_ref().is_none_or(|k| k.iter().any(|k| k == d.key)))
        .collect();
    let picked: Option<Vec<usize>> = std::env::var("COUPLING_CASES")
        .ok()
        .map(|v| v.split(',').filter_map(|k| k.parse().ok()).collect());
    let cases = Case::all()
        .into_iter()
        .enumerate()
        .filter(|(i, _)| picked.as_ref().is_none_or(|p| p.contains(i)))
        .map(|(_, c)| c)
        .collect();
    (designs, cases)
}

/// The steps run on `case`: every step of [`STEPS`] on the LRV body's cases (and on every case
/// with `full`), 10 ms and 1 ms on the others.
fn steps_of(case: &Case, full: bool) -> Vec<f64> {
    if full || case.body == crate::case::BodyKind::Lrv {
        STEPS.to_vec()
    } else {
        vec![0.01, 0.001]
    }
}

/// Runs the study and gives its report.
pub fn study(full: bool) -> String {
    let (designs, cases) = selection();
    let mut cells = Vec::new();
    let mut mono_cost = Vec::new();
    for (ci, case) in cases.iter().enumerate() {
        let reference = study::reference(*case);
        mono_cost.push(reference.wall / case.stop());
        for (di, d) in designs.iter().enumerate() {
            for order in Order::ALL {
                for h in steps_of(case, full) {
                    let r = d.run(*case, order, h);
                    cells.push(Cell {
                        design: di,
                        case: ci,
                        order,
                        step: h,
                        errors: Errors::of(&r, &reference),
                        cost: r.wall / case.stop(),
                    });
                }
            }
        }
        eprintln!("{} done", case.label());
    }
    // The cost column: the best of three runs at 1 ms on the main case, Jacobi (the machine
    // is shared: the least disturbed run is the one that measures the code).
    if let Some(main) = main_case(&cases) {
        let case = cases[main];
        let best = |run: &dyn Fn() -> f64| (0..3).map(|_| run()).fold(f64::INFINITY, f64::min);
        mono_cost[main] = best(&|| study::reference(case).wall / case.stop());
        for cell in cells.iter_mut().filter(|c| {
            c.case == main && c.order == Order::Jacobi && (c.step - 0.001).abs() < 1e-12
        }) {
            let d = designs[cell.design];
            cell.cost = best(&|| d.run(case, Order::Jacobi, 0.001).wall / case.stop());
        }
    }
    let mut text = String::new();
    let _ = writeln!(text, "{}", header(full));
    let _ = writeln!(text, "{}", designs_table(&designs));
    let _ = writeln!(text, "{}", summary(&designs, &cases, &cells, &mono_cost));
    let _ = writeln!(text, "{DISCUSSION}");
    let _ = writeln!(text, "{}", reference_check());
    let _ = writeln!(text, "{}", static_table(&designs));
    for (ci, case) in cases.iter().enumerate() {
        for order in Order::ALL {
            let _ = writeln!(text, "{}", case_table(&designs, &cells, ci, case, order));
        }
    }
    text
}

/// The index of the main case (class C road, LRV body, soil) in `cases`, if there.
fn main_case(cases: &[Case]) -> Option<usize> {
    use crate::case::{BodyKind, ContactKind, Road};
    cases.iter().position(|c| {
        c.body == BodyKind::Lrv && c.road == Road::ClassC && c.contact == ContactKind::Soil
    })
}

/// The report's title and how it measures.
fn header(full: bool) -> String {
    format!(
        "# The rover's coupling, measured\n\n\
         Written by `cargo run --release -p lunar_coupling_study{}` (`packaging/coupling`). Every \
         design runs the rover of `RoverSetup` in one process, the subsystems as their FMUs \
         integrate them (classical RK4 at sub-steps of at most `h_max` = 0.1 ms, the corners \
         through `Corner::wheel`, the body through `Body`; the chassis without its ride metrics, \
         which do not act on the motion), with a fixed-step master in three transfer orders, \
         against the monolithic rover of the same vehicle (RK4 at 0.1 ms, bit for bit \
         `lunar_rover::rover::Rover` on the class C road). Design a1 in Jacobi order reproduces \
         the README's table of the shipped `LunarRover.ssp` digit for digit.\n\n\
         **Error**: the largest |system - monolithic| over the run, sampled every 10 ms, over \
         the monolithic peak-to-peak, in %: heave/pitch/roll, then the interface force of the \
         cut (the suspension force for the suspension cut, the contact force Fz for the \
         spindle cut; the largest over the four corners, each over its own peak-to-peak). \
         The suspension force of the system is that between the chassis' attachment point and \
         the corner's wheel, both at their own states, and its contact force that of the wheel's \
         state on its road (for the spindle cut: the contact at the vehicle's spindle, not the \
         force the vehicle predicted from the node's signals); `div`: the motion passed 1 m or \
         1 rad.\n\n\
         **Orders**: *Jacobi* (every output read, then every input set: ecos, fmpy); *GS motion \
         first* (the chassis' or vehicle's outputs given to the corners or terrain nodes before \
         their forces are read: the issue's Gauss-Seidel order); *GS forces first* \
         (the reverse).\n\n\
         **Target** (column `target` and the summary): at 1 ms body within 0.5 % and the \
         interface force within 1 %; at 10 ms bounded and all within 5 %; the body's and the \
         force's error 20 times smaller at 0.5 ms than at 10 ms (observed order >= 0.95), or \
         below 1e-6 already.\n\n\
         **Cases**: the class C road at 10 km/h for 10 s (independent left and right tracks, the \
         SSPs'), and a 50 mm cosine bump 0.5 m long under the front left wheel only (the others \
         flat) for 4 s, the road given at every evaluation (road method external); the LRV-class \
         body and the decoupled one; soil (Bekker, the corners' default) and the rigid contact.\n",
        if full { " -- --full" } else { "" }
    )
}

/// What each design is.
fn designs_table(designs: &[Design]) -> String {
    let mut t = String::from("## The designs\n\n| key | design |\n|---|---|\n");
    for d in designs {
        let _ = writeln!(t, "| {} | {} |", d.key, d.label);
    }
    t
}

/// The cells of design `d` on case `c` in `order`, ordered as [`STEPS`].
fn cells_of(cells: &[Cell], d: usize, c: usize, order: Order) -> Vec<&Cell> {
    cells
        .iter()
        .filter(|x| x.design == d && x.case == c && x.order == order)
        .collect()
}

/// Per design, for the soil cases and the rigid ones apart: on how many of the cases run at
/// every step it reaches the target in each order, its worst errors at 1 ms and 10 ms, and
/// its cost.
fn summary(designs: &[Design], cases: &[Case], cells: &[Cell], mono: &[f64]) -> String {
    use crate::case::ContactKind;
    let main = main_case(cases).unwrap_or(0);
    let mut t = format!(
        "## Summary\n\nPer contact: on how many of the cases run at every step (the LRV body's; \
         every case with `--full`) the design reaches the target, in each order (J: Jacobi, M: GS \
         motion first, F: GS forces first); the worst body and interface-force error (%) over \
         those cases and the three orders at 1 ms and at 10 ms; the cost: wall-clock ms per \
         simulated s at 1 ms on the class C road, LRV body, soil, Jacobi, the best of three runs \
         (one process, no FMI calls; the monolithic rover: {:.1} ms).\n\n\
         | key | soil J / M / F | soil 1 ms | soil 10 ms | rigid J / M / F | rigid 1 ms | rigid 10 ms | cost |\n\
         |---|---|---|---|---|---|---|---|\n",
        1e3 * mono.get(main).copied().unwrap_or(f64::NAN)
    );
    for (di, d) in designs.iter().enumerate() {
        let mut row = format!("| {} |", d.key);
        for contact in [ContactKind::Soil, ContactKind::Rigid] {
            let full: Vec<usize> = (0..cases.len())
                .filter(|&c| {
                    cases[c].contact == contact
                        && cells_of(cells, di, c, Order::Jacobi).len() == STEPS.len()
                })
                .collect();
            let counts: Vec<String> = Order::ALL
                .iter()
                .map(|&order| {
                    let ok = full
                        .iter()
                        .filter(|&&c| {
                            study::meets_target(&cells_of(cells, di, c, order), d.is_spindle())
                        })
                        .count();
                    format!("{ok}/{}", full.len())
                })
                .collect();
            let _ = write!(row, " {} |", counts.join(" "));
            for h in [0.001, 0.01] {
                let (mut body, mut force) = (0.0f64, 0.0f64);
                for &c in &full {
                    for order in Order::ALL {
                        if let Some(x) = cells_of(cells, di, c, order)
                            .into_iter()
                            .find(|x| (x.step - h).abs() < 1e-12)
                        {
                            body = body.max(x.errors.body());
                            force = force.max(x.errors.force(d.is_spindle()));
                        }
                    }
                }
                let _ = write!(row, " {} / {} |", pct(body), pct(force));
            }
        }
        let cost = cells_of(cells, di, main, Order::Jacobi)
            .into_iter()
            .find(|x| (x.step - 0.001).abs() < 1e-12)
            .map(|x| format!("{:.1}", 1e3 * x.cost))
            .unwrap_or_default();
        let _ = writeln!(t, "{row} {cost} |");
    }
    t
}

/// The table of one case in one order.
fn case_table(designs: &[Design], cells: &[Cell], ci: usize, case: &Case, order: Order) -> String {
    let mut t = format!(
        "### {} — {}\n\n| design | 10 ms | 5 ms | 2 ms | 1 ms | 0.5 ms | order body / force | target |\n|---|---|---|---|---|---|---|---|\n",
        case.label(),
        order.label()
    );
    for (di, d) in designs.iter().enumerate() {
        let mine = cells_of(cells, di, ci, order);
        let spindle = d.is_spindle();
        let mut row = format!("| {} |", d.key);
        for h in STEPS {
            match mine.iter().find(|c| (c.step - h).abs() < 1e-12) {
                Some(c) => {
                    let e = c.errors;
                    let _ = write!(
                        row,
                        " {}/{}/{} {} |",
                        pct(e.0[0]),
                        pct(e.0[1]),
                        pct(e.0[2]),
                        pct(e.force(spindle))
                    );
                }
                None => row.push_str(" |"),
            }
        }
        let order_text = if mine.len() == STEPS.len() {
            let b = study::observed_order(&mine, |e| e.body());
            let f = study::observed_order(&mine, |e| e.force(spindle));
            let fmt = |v: f64| {
                if v.is_finite() {
                    format!("{v:.1}")
                } else {
                    "-".into()
                }
            };
            format!("{} / {}", fmt(b), fmt(f))
        } else {
            String::new()
        };
        let target = if mine.len() == STEPS.len() {
            if study::meets_target(&mine, spindle) {
                "yes"
            } else {
                "no"
            }
        } else {
            ""
        };
        let _ = writeln!(t, "{row} {order_text} | {target} |");
    }
    t
}

/// The static start of every design.
fn static_table(designs: &[Design]) -> String {
    use crate::case::ContactKind;
    let mut t = String::from(
        "## The static start\n\nThe LRV-class rover standing on a flat road for 1 s, in every \
         order: whether every coupling quantity (motion, suspension forces) is exactly zero at \
         t = 0 in all these runs, and the largest |heave|, |pitch|, |roll| (m, rad) over the \
         second (`div`: the standing rover diverged from the rounding of its equilibrium).\n\n\
         | key | exact at t = 0 | soil 1 ms | soil 10 ms | rigid 1 ms | rigid 10 ms |\n\
         |---|---|---|---|---|---|\n",
    );
    for d in designs {
        let mut exact = true;
        let mut cells = String::new();
        for contact in [ContactKind::Soil, ContactKind::Rigid] {
            for h in [0.001, 0.01] {
                let (e, m) = study::static_start(d, contact, h);
                exact &= e;
                let _ = write!(
                    cells,
                    " {} |",
                    if m.is_finite() {
                        format!("{m:.1e}")
                    } else {
                        "div".into()
                    }
                );
            }
        }
        let _ = writeln!(
            t,
            "| {} | {} |{cells}",
            d.key,
            if exact { "yes" } else { "no" }
        );
    }
    t
}

/// The monolithic reference's own error: at the corners' `h_max` against half of it, on
/// every case, as the study's errors (the floor below which no coupling error is measurable).
pub fn reference_check() -> String {
    let mut text = String::from(
        "## The reference's own error\n\nThe monolithic rover at 0.1 ms against 0.05 ms, as the \
         study's errors (fractions of the peak-to-peak): the floor below which a coupling error \
         cannot be told from the integration's.\n\n| case | heave | pitch | roll | suspension F | contact Fz |\n|---|---|---|---|---|---|\n",
    );
    for case in Case::all() {
        let h = case.setup().corner.h_max;
        let a = study::reference_at(case, h);
        let b = study::reference_at(case, h / 2.0);
        let e = Errors::of(&a, &b);
        let _ = writeln!(
            text,
            "| {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            case.label(),
            e.0[0],
            e.0[1],
            e.0[2],
            e.0[3],
            e.0[4]
        );
    }
    text
}
