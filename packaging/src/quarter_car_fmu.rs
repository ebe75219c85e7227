//! `LunarRoverQuarterCar.fmu`: the quarter car's part of the build (its documentation run in
//! Co-Simulation and Model Exchange, the cross-check reference on each platform, the archive and
//! the cross-check tree) and the `reference` command.

use crate::{Paths, crosscheck, doc, fmu_zip, me_sim, report, sim, svg, vars, win64};
use fmi2_importer::archive;
use lunar_rover::model_description as md;
use std::path::{Path, PathBuf};

/// Names of the summary values printed by `run` and shown in the documentation.
const SUMMARY: [&str; 7] = [
    "a_w_rms",
    "mtvv",
    "vdv",
    "airborne_fraction",
    "z0",
    "f_mode1",
    "f_mode2",
];

/// Variables recorded for the CSV and the plots.
const RECORDED: [&str; 8] = ["y1", "y2", "q", "z", "Fz", "a1", "a_w", "in_contact"];

/// Resolves the recorded channels from the variable table.
pub fn channels() -> Result<Vec<sim::Channel>, String> {
    RECORDED
        .iter()
        .map(|n| {
            let r = vars::resolve(n)?;
            Ok(match r.var.base.kind() {
                md::BaseKind::Boolean => sim::Channel::Boolean(n.to_string(), r.vr),
                md::BaseKind::Real => sim::Channel::Real(n.to_string(), r.vr),
                other => {
                    return Err(format!(
                        "{n} is {other:?}; only Real and Boolean are recorded"
                    ));
                }
            })
        })
        .collect()
}

/// Resolves the summary variables (all Real).
pub fn summary_vrs() -> Result<Vec<(String, u32)>, String> {
    SUMMARY
        .iter()
        .map(|n| vars::resolve_real(n).map(|r| (n.to_string(), r.vr)))
        .collect()
}

/// The unit of a variable from the table ("" if none).
pub fn unit_of(name: &str) -> String {
    vars::resolve(name)
        .ok()
        .and_then(|r| r.var.unit)
        .unwrap_or("")
        .to_string()
}

pub fn default_experiment() -> sim::Experiment {
    let de = md::default_experiment();
    sim::Experiment {
        start: de.start_time,
        stop: de.stop_time,
        step: de.step_size,
        tolerance: Some(de.tolerance),
    }
}

/// The documentation's comparison of the Model Exchange run with the Co-Simulation run of the
/// same experiment: the figure (y1 of both, and their difference) and the numbers.
fn me_comparison(cs: &sim::Trajectory, me: &me_sim::MeRun) -> Result<doc::MeComparison, String> {
    let y1 = cs
        .column("y1")
        .ok_or("the default run does not record y1")?
        .to_vec();
    if y1.len() != me.y1.len() {
        return Err(format!(
            "Model Exchange run has {} points, Co-Simulation {}",
            me.y1.len(),
            y1.len()
        ));
    }
    let ptp =
        y1.iter().cloned().fold(f64::MIN, f64::max) - y1.iter().cloned().fold(f64::MAX, f64::min);
    let diff: Vec<f64> = me.y1.iter().zip(&y1).map(|(a, b)| (a - b) * 1e6).collect();
    let max_diff = diff.iter().fold(0.0f64, |m, d| m.max(d.abs())) * 1e-6;
    let fig = svg::Figure {
        title: format!(
            "{}: DefaultExperiment, Model Exchange (RK4 {} s, events located) and Co-Simulation",
            md::MODEL_IDENTIFIER,
            me_sim::STEP
        ),
        x_label: "time, s".into(),
        x: cs.time.clone(),
        panels: vec![
            svg::Panel {
                y_label: "y1, mm".into(),
                series: vec![
                    svg::Series {
                        label: "Co-Simulation".into(),
                        color: svg::PALETTE[0].into(),
                        values: y1.iter().map(|v| v * 1e3).collect(),
                    },
                    svg::Series {
                        label: "Model Exchange".into(),
                        color: svg::PALETTE[1].into(),
                        values: me.y1.iter().map(|v| v * 1e3).collect(),
                    },
                ],
            },
            svg::Panel {
                y_label: "ME - CS, µm".into(),
                series: vec![svg::Series {
                    label: "y1 difference".into(),
                    color: svg::PALETTE[2].into(),
                    values: diff,
                }],
            },
        ],
    };
    Ok(doc::MeComparison {
        svg: svg::render_svg(&fig)?,
        max_difference: max_diff,
        peak_to_peak: ptp,
        events: me.events,
        step: me_sim::STEP,
    })
}

/// Documents and zips the quarter car from its checked library `so` (loaded for the
/// documentation runs) and `bins`, and writes its cross-check tree; returns the archive.
pub fn package(paths: &Paths, so: &Path, bins: &fmu_zip::Binaries) -> Result<PathBuf, String> {
    // Default run for the documentation, through the importer, on the binary just built.
    let lib = fmi2_importer::FmuLibrary::load(so)?;
    let resources = sim::file_uri(&paths.target.join("fmu").join("resources"));
    let out = sim::simulate(
        &lib,
        md::GUID,
        &resources,
        &default_experiment(),
        &[],
        &channels()?,
        &summary_vrs()?,
    )
    .map_err(|e| format!("default run for the documentation failed: {e}"))?;
    // The reference result of the cross-check package, from the same binary.
    let exp = default_experiment();
    let reference = reference_run(&lib, &resources)
        .map_err(|e| format!("reference run of the cross-check package failed: {e}"))?;
    // The same experiment through the Model Exchange interface, against the CS run.
    let me = me_sim::simulate(
        &lib,
        md::GUID,
        &resources,
        (exp.start, exp.stop, exp.step),
        md::NUMBER_OF_CONTINUOUS_STATES,
        md::NUMBER_OF_EVENT_INDICATORS,
        md::vr::y1,
    )
    .map_err(|e| format!("Model Exchange run for the documentation failed: {e}"))?;
    let me_figure = me_comparison(&out.trajectory, &me)?;
    drop(lib);
    let fig = report::doc_figure(
        &out.trajectory,
        &format!(
            "{}: DefaultExperiment with default parameters",
            md::MODEL_IDENTIFIER
        ),
    )?;
    let plot = svg::render_svg(&fig)?;
    let summary: Vec<(String, f64, String)> = out
        .summary
        .iter()
        .map(|(n, v)| (n.clone(), *v, unit_of(n)))
        .collect();
    let (ref_csv_name, ref_svg_name) = crosscheck::doc_file_names();
    let html = doc::index_html(
        &doc::DocModel::quarter_car(),
        &doc::DocContext {
            plot_svg: &plot,
            summary: &summary,
            binaries: bins,
            reference_files: Some((&ref_csv_name, &ref_svg_name)),
            model_exchange: Some(&me_figure),
        },
    );

    let fmu = paths.fmu();
    let mut entries =
        fmu_zip::fmu_entries(md::MODEL_IDENTIFIER, md::MODEL_DESCRIPTION_XML, bins, html);
    for (name, text) in [
        (&ref_csv_name, &reference.ref_csv),
        (&ref_svg_name, &reference.plot_svg),
    ] {
        entries.push(fmu_zip::Entry {
            name: format!("documentation/{name}"),
            data: text.clone().into_bytes(),
        });
    }
    fmu_zip::write_zip_checked(&fmu, &entries)?;
    println!(
        "fmu: {} ({})",
        fmu.display(),
        fmu_zip::platforms(bins).join(", ")
    );
    let mut platforms = vec![crosscheck::PlatformReference {
        platform: "linux64",
        reference: &reference,
        binary: &bins.linux64_text,
    }];
    // The win64 reference is the Windows binary's own run, under Wine; the two platforms compute
    // the same numbers, so the files must be the same text.
    let win_reference;
    if let Some((_, text)) = &bins.win64 {
        let (ref_csv, in_csv) = win64::reference_under_wine(&paths.workspace, &paths.target, &fmu)?;
        for (name, linux, windows) in [
            ("_ref.csv", &reference.ref_csv, &ref_csv),
            ("_in.csv", &reference.in_csv, &in_csv),
        ] {
            if linux != windows {
                let line = linux
                    .lines()
                    .zip(windows.lines())
                    .position(|(a, b)| a != b)
                    .map_or_else(
                        || "their lengths".to_string(),
                        |i| format!("line {}", i + 1),
                    );
                return Err(format!(
                    "the win64 binary's {name} differs from the linux64 one's at {line}: the platforms must compute the same numbers"
                ));
            }
        }
        win_reference = crosscheck::Reference {
            ref_csv,
            in_csv,
            ref_opt: reference.ref_opt.clone(),
            plot_svg: reference.plot_svg.clone(),
        };
        platforms.push(crosscheck::PlatformReference {
            platform: "win64",
            reference: &win_reference,
            binary: text,
        });
    }
    let tree = crosscheck::write_tree(
        &paths.target.join("fmu").join("cross-check"),
        &fmu,
        &platforms,
        &exp,
    )?;
    println!(
        "cross-check files: {} (platforms {})",
        tree.display(),
        platforms
            .iter()
            .map(|p| p.platform)
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(fmu)
}

/// The platform folder of `binaries/` whose library this program loads, and its file name.
pub fn platform_binary(id: &str) -> (&'static str, String) {
    if cfg!(windows) {
        ("win64", format!("{id}.dll"))
    } else {
        ("linux64", format!("{id}.so"))
    }
}

/// The cross-check reference of the quarter car's DefaultExperiment, run on `lib` (the build's
/// own on the Linux binary, `reference` on this platform's binary).
fn reference_run(
    lib: &fmi2_importer::FmuLibrary,
    resources: &str,
) -> Result<crosscheck::Reference, String> {
    let exp = default_experiment();
    let run = sim::simulate(
        lib,
        md::GUID,
        resources,
        &exp,
        &[],
        &crosscheck::channels()?,
        &[],
    )?;
    crosscheck::Reference::from_run(&run, &exp)
}

/// `reference`: the cross-check reference of the quarter car from the archive `fmu`, computed
/// by the binary of this platform, written to `out`.
pub fn reference_cmd(fmu: &Path, out: &Path) -> Result<(), String> {
    let tmp = TempDir(std::env::temp_dir().join(format!("lunar_rover_ref_{}", std::process::id())));
    let _ = std::fs::remove_dir_all(&tmp.0);
    archive::unzip(fmu, &tmp.0)?;
    let (platform, file) = platform_binary(md::MODEL_IDENTIFIER);
    let so = tmp.0.join("binaries").join(platform).join(file);
    let lib = fmi2_importer::FmuLibrary::load(&so)?;
    let reference = reference_run(&lib, &sim::file_uri(&tmp.0.join("resources")))
        .map_err(|e| format!("reference run of {} failed: {e}", so.display()))?;
    drop(lib);
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for (suffix, text) in [
        ("_ref.csv", &reference.ref_csv),
        ("_in.csv", &reference.in_csv),
    ] {
        let p = out.join(format!("{}{suffix}", md::MODEL_IDENTIFIER));
        std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    println!(
        "reference of {} on {platform}: {}",
        fmu.display(),
        out.display()
    );
    Ok(())
}

/// Removes a directory tree when dropped.
pub struct TempDir(pub PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recorded_and_summary_variables_resolve() {
        let c = channels().expect("channels");
        assert_eq!(c.len(), RECORDED.len());
        assert!(matches!(c.last(), Some(sim::Channel::Boolean(n, _)) if n == "in_contact"));
        assert_eq!(summary_vrs().expect("summary").len(), SUMMARY.len());
        for col in report::CSV_COLUMNS {
            assert!(
                RECORDED.contains(&col),
                "{col} is in the CSV but not recorded"
            );
        }
    }
}
