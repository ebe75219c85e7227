//! The study's tables, as markdown.

use crate::case::{Case, ContactKind};
use crate::master::Order;
use crate::study::{self, Cell, Design, Errors, STEPS};
use std::fmt::Write;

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

/// Runs the study and gives its report.
pub fn study(full: bool) -> String {
    let setup = lunar_rover::rover::system::RoverSetup::default();
    let designs = study::designs(setup.chassis.k_coupling, setup.chassis.c_coupling);
    let only: Option<Vec<String>> = std::env::var("COUPLING_DESIGNS")
        .ok()
        .map(|v| v.split(',').map(String::from).collect());
    let designs: Vec<Design> = designs
        .into_iter()
        .filter(|d| only.as_ref().is_none_or(|o| o.iter().any(|k| k == d.key)))
        .collect();
    let case_only: Option<Vec<usize>> = std::env::var("COUPLING_CASES")
        .ok()
        .map(|v| v.split(',').filter_map(|k| k.parse().ok()).collect());
    let cases: Vec<Case> = Case::all()
        .into_iter()
        .enumerate()
        .filter(|(i, _)| case_only.as_ref().is_none_or(|o| o.contains(i)))
        .map(|(_, c)| c)
        .collect();
    let mut text = String::new();
    let mut cells = Vec::new();
    for (ci, case) in cases.iter().enumerate() {
        let reference = study::reference(*case);
        let steps: Vec<f64> = if full || std::env::var("COUPLING_ALL_STEPS").is_ok() || ci == 0 || ci == 4 {
            STEPS.to_vec()
        } else {
            vec![0.01, 0.001]
        };
        for (di, d) in designs.iter().enumerate() {
            for order in Order::ALL {
                for &h in &steps {
                    let r = d.run(*case, order, h);
                    let errors = Errors::of(&r, &reference);
                    cells.push(Cell {
                        design: di,
                        case: ci,
                        order,
                        step: h,
                        errors,
                        cost: r.wall / case.stop(),
                    });
                }
            }
        }
        eprintln!("{} done", case.label());
    }
    for (ci, case) in cases.iter().enumerate() {
        for order in Order::ALL {
            let _ = writeln!(text, "\n### {} — {}\n", case.label(), order.label());
            let _ = writeln!(text, "| design | 10 ms | 5 ms | 2 ms | 1 ms | 0.5 ms | target |");
            let _ = writeln!(text, "|---|---|---|---|---|---|---|");
            for (di, d) in designs.iter().enumerate() {
                let mine: Vec<&Cell> = cells
                    .iter()
                    .filter(|c| c.design == di && c.case == ci && c.order == order)
                    .collect();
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
                                pct(e.force(d.is_spindle()))
                            );
                        }
                        None => row.push_str(" |"),
                    }
                }
                let ok = study::meets_target(&mine, d.is_spindle());
                let _ = write!(row, " {} |", if ok { "yes" } else { "no" });
                let _ = writeln!(text, "{row}");
            }
        }
    }
    let _ = (ContactKind::Soil, Design::run);
    text
}

/// The monolithic reference's own error: at the corners' `h_max` against half of it, on
/// every case, as the study's errors (the floor below which no coupling error is measurable).
pub fn reference_check() -> String {
    let mut text = String::from(
        "| case | heave | pitch | roll | suspension F | contact Fz |\n|---|---|---|---|---|---|\n",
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
