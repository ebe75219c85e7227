//! `LunarRoverChassis.fmu`: the rover's body as an FMU of its own for the system
//! co-simulation with four corner FMUs, built from its own variable table over the same generic
//! FMI layer. Built, checked (dependencies, symbol versions, exports), run once through the
//! importer for its documentation (the DefaultExperiment with a step force under the front
//! left corner), and zipped like the others.

use crate::sim::{self, Channel};
use crate::vars::{SetValue, Setting};
use crate::{Paths, check_binary, doc, fmu_zip, portable, report, svg};
use lunar_rover::model_description::Causality;
use lunar_rover::model_description::rover_chassis as md;
use std::path::PathBuf;

/// The crate of its shared library (packaging/fmus/rover_chassis).
pub const LIBRARY_CRATE: &str = "lunar_rover_rover_chassis";

/// The step force of the documentation run under the front left corner, N (from t = 0).
pub const DOC_FORCE: f64 = 10.0;

/// Variables recorded in the documentation run.
pub const RECORDED: [(&str, u32); 10] = [
    ("z_FL", md::vr::z_FL),
    ("z_FR", md::vr::z_FR),
    ("z_RL", md::vr::z_RL),
    ("z_RR", md::vr::z_RR),
    ("pitch", md::vr::pitch),
    ("roll", md::vr::roll),
    ("a_seat_L", md::vr::a_seat_L),
    ("a_seat_R", md::vr::a_seat_R),
    ("a_w_L", md::vr::a_w_L),
    ("a_w_R", md::vr::a_w_R),
];

/// Values read at the end of the documentation run.
const SUMMARY: [(&str, u32); 6] = [
    ("a_w_rms_L", md::vr::a_w_rms_L),
    ("a_w_rms_R", md::vr::a_w_rms_R),
    ("vdv_L", md::vr::vdv_L),
    ("mtvv_L", md::vr::mtvv_L),
    ("pitch_peak", md::vr::pitch_peak),
    ("roll_peak", md::vr::roll_peak),
];

/// The unit of the variable `name` in the table ("" if it has none).
fn unit_of(name: &str) -> String {
    md::TABLE
        .variable(name)
        .and_then(|(_, v)| v.unit)
        .unwrap_or("")
        .to_string()
}

/// Where `build` writes the FMU.
pub fn fmu_path(paths: &Paths) -> PathBuf {
    paths
        .target
        .join("fmu")
        .join(format!("{}.fmu", md::TABLE.model_identifier))
}

/// Its DefaultExperiment.
fn default_experiment() -> sim::Experiment {
    let de = &md::TABLE.default_experiment;
    sim::Experiment {
        start: de.start_time,
        stop: de.stop_time,
        step: de.step_size,
        tolerance: Some(de.tolerance),
    }
}

/// The documentation run's input: [`DOC_FORCE`] under the front left corner.
fn doc_input() -> Setting {
    Setting {
        name: "F_FL".to_string(),
        vr: md::vr::F_FL,
        causality: Causality::Input,
        value: SetValue::Real(DOC_FORCE),
    }
}

/// Builds, checks, documents and zips `LunarRoverChassis.fmu`; returns its path.
pub fn build(paths: &Paths, kind: portable::BuildKind) -> Result<PathBuf, String> {
    let so = portable::build_library(&paths.workspace, &paths.target, LIBRARY_CRATE, kind)?;
    let so_bytes = std::fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let max_glibc = check_binary(&so, &so_bytes, kind)?.doc_text();
    let lib = fmi2_importer::FmuLibrary::load(&so)?;
    let resources = sim::file_uri(&paths.target.join("fmu").join("resources"));
    let channels: Vec<Channel> = RECORDED
        .iter()
        .map(|(n, vr)| Channel::Real(n.to_string(), *vr))
        .collect();
    let summary_vrs: Vec<(String, u32)> =
        SUMMARY.iter().map(|(n, vr)| (n.to_string(), *vr)).collect();
    let out = sim::simulate(
        &lib,
        md::GUID,
        &resources,
        &default_experiment(),
        &[doc_input()],
        &channels,
        &summary_vrs,
    )
    .map_err(|e| format!("default run of {} failed: {e}", md::TABLE.model_identifier))?;
    drop(lib);
    let fig = report::chassis_figure(
        &out.trajectory,
        &format!(
            "{}: DefaultExperiment, F_FL = {DOC_FORCE} N from t = 0",
            md::TABLE.model_identifier
        ),
    )?;
    let plot = svg::render_svg(&fig)?;
    let summary: Vec<(String, f64, String)> = out
        .summary
        .iter()
        .map(|(n, v)| (n.clone(), *v, unit_of(n)))
        .collect();
    let html = doc::index_html(
        &doc::DocModel::rover_chassis(),
        &doc::DocContext {
            plot_svg: &plot,
            summary: &summary,
            max_glibc: &max_glibc,
            reference_files: None,
            model_exchange: None,
        },
    );
    let fmu = fmu_path(paths);
    let entries = fmu_zip::fmu_entries(
        md::TABLE.model_identifier,
        md::MODEL_DESCRIPTION_XML,
        so_bytes,
        html,
    );
    fmu_zip::write_zip_checked(&fmu, &entries)?;
    println!("fmu: {}", fmu.display());
    Ok(fmu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_recorded_and_summary_variables_are_the_tables_outputs() {
        for (name, vr) in RECORDED.iter().chain(SUMMARY.iter()) {
            let (i, v) = md::TABLE.variable(name).expect(name);
            assert_eq!(v.causality, Causality::Output, "{name}");
            assert_eq!(md::VARIABLE_VRS[i], *vr, "{name}");
        }
        assert_eq!(unit_of("vdv_L"), "m/s1.75");
        let input = doc_input();
        let (i, v) = md::TABLE.variable(&input.name).expect("F_FL");
        assert_eq!(
            (v.causality, md::VARIABLE_VRS[i]),
            (Causality::Input, input.vr)
        );
    }
}
