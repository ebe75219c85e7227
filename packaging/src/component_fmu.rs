//! The workspace's FMUs beside the quarter car (`RoadProfile`, `LunarRoverCorner`, ...), each
//! built from its own variable table over the same generic FMI layer: built, checked
//! (dependencies, symbol versions, exports), run once through the importer for its
//! documentation page (a plot of the run and a summary), and zipped like the quarter car. A
//! [`Component`] says what differs between them.

use crate::sim::{self, Channel};
use crate::vars::Setting;
use crate::{Paths, check_binary, doc, fmu_zip, portable, report, svg};
use model_description::table::ModelTable;
use std::path::PathBuf;

/// A panel of the documentation figure: its y-axis label and its lines (channel, legend,
/// scale from the channel's unit to the label's).
pub type PanelSpec = (&'static str, &'static [(&'static str, &'static str, f64)]);

/// What makes one component FMU.
pub struct Component {
    /// Its variable table.
    pub table: &'static ModelTable,
    /// Its GUID.
    pub guid: &'static str,
    /// Its generated `modelDescription.xml`.
    pub xml: &'static str,
    /// The crate of its shared library (under packaging/fmus).
    pub library_crate: &'static str,
    /// Its documentation page's texts.
    pub doc: doc::DocModel<'static>,
    /// What the documentation run sets (parameters and inputs).
    pub settings: Vec<Setting>,
    /// What the documentation run records: (name, value reference) of Real outputs.
    pub recorded: &'static [(&'static str, u32)],
    /// The documentation figure's panels, top to bottom (channels among `recorded`).
    pub panels: &'static [PanelSpec],
    /// Summary values read at the end of the run: (name, value reference, unit).
    pub summary: &'static [(&'static str, u32, &'static str)],
    /// What the documentation run is, for the figure's title.
    pub run_title: &'static str,
}

/// Where `build` writes the FMU of model `identifier`.
pub fn fmu_path(paths: &Paths, identifier: &str) -> PathBuf {
    paths.target.join("fmu").join(format!("{identifier}.fmu"))
}

/// The DefaultExperiment of `table`.
fn default_experiment(table: &ModelTable) -> sim::Experiment {
    let de = &table.default_experiment;
    sim::Experiment {
        start: de.start_time,
        stop: de.stop_time,
        step: de.step_size,
        tolerance: Some(de.tolerance),
    }
}

/// Builds, checks, documents and zips the FMU of `c`; returns its path.
pub fn build(paths: &Paths, kind: portable::BuildKind, c: &Component) -> Result<PathBuf, String> {
    let id = c.table.model_identifier;
    let so = portable::build_library(&paths.workspace, &paths.target, c.library_crate, kind)?;
    let so_bytes = std::fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let max_glibc = check_binary(&so, &so_bytes, kind)?.doc_text();
    let lib = fmi2_importer::FmuLibrary::load(&so)?;
    let resources = sim::file_uri(&paths.target.join("fmu").join("resources"));
    let channels: Vec<Channel> = c
        .recorded
        .iter()
        .map(|(n, vr)| Channel::Real(n.to_string(), *vr))
        .collect();
    let summary_vrs: Vec<(String, u32)> = c
        .summary
        .iter()
        .map(|(n, vr, _)| (n.to_string(), *vr))
        .collect();
    let out = sim::simulate(
        &lib,
        c.guid,
        &resources,
        &default_experiment(c.table),
        &c.settings,
        &channels,
        &summary_vrs,
    )
    .map_err(|e| format!("default run of {id} failed: {e}"))?;
    drop(lib);
    let fig = report::panels_figure(&out.trajectory, &format!("{id}: {}", c.run_title), c.panels)?;
    let plot = svg::render_svg(&fig)?;
    let summary: Vec<(String, f64, String)> = out
        .summary
        .iter()
        .zip(c.summary)
        .map(|((n, v), (_, _, unit))| (n.clone(), *v, unit.to_string()))
        .collect();
    let html = doc::index_html(
        &c.doc,
        &doc::DocContext {
            plot_svg: &plot,
            summary: &summary,
            max_glibc: &max_glibc,
            reference_files: None,
            model_exchange: None,
        },
    );
    let fmu = fmu_path(paths, id);
    let entries = fmu_zip::fmu_entries(id, c.xml, so_bytes, html);
    fmu_zip::write_zip_checked(&fmu, &entries)?;
    println!("fmu: {}", fmu.display());
    Ok(fmu)
}
