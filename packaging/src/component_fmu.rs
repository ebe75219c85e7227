//! The workspace's FMUs beside the quarter car (`RoadProfile`, `LunarRoverCorner`, ...), each
//! built from its own variable table over the same generic FMI layer: built, checked
//! (dependencies, symbol versions, exports), run once through the importer for its
//! documentation page (a plot of the run and a summary), and zipped like the quarter car. A
//! [`Component`] says what differs between them.

use crate::sim::{self, Channel};
use crate::vars::Setting;
use crate::{Paths, doc, fmu_zip, report, svg};
use lunar_rover::model_description::RegisteredFmu;
use model_description::table::ModelTable;
use std::path::{Path, PathBuf};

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

/// `text` for the rest of the program's life (the generic component's texts are made once per
/// build and live in `&'static` fields).
fn leak(text: String) -> &'static str {
    Box::leak(text.into_boxed_str())
}

impl Component {
    /// The component of a registered FMU without documentation of its own, from its table: the
    /// DefaultExperiment with the start values, every Real output recorded and plotted in a
    /// panel of its own (in its unit), the last value of each summarised, and a page that says
    /// what the table says of the model.
    pub fn generic(fmu: RegisteredFmu) -> Component {
        let table = fmu.entry().table;
        let vrs = fmu.variable_vrs();
        let outputs: Vec<(&'static str, u32, &'static str, &'static str)> = table
            .variables
            .iter()
            .zip(vrs)
            .filter(|(v, _)| {
                v.causality == model_description::table::Causality::Output
                    && v.base.kind() == model_description::table::BaseKind::Real
            })
            .map(|(v, vr)| (v.name, *vr, v.unit.unwrap_or("1"), v.description))
            .collect();
        let recorded: Vec<(&'static str, u32)> = outputs.iter().map(|o| (o.0, o.1)).collect();
        let panels: Vec<PanelSpec> = outputs
            .iter()
            .map(|(name, _, unit, description)| {
                let line: &'static [(&'static str, &'static str, f64)] =
                    Box::leak(Box::new([(*name, *description, 1.0)]));
                (leak(format!("{name}, {unit}")), line)
            })
            .collect();
        let summary: Vec<(&'static str, u32, &'static str)> =
            outputs.iter().map(|o| (o.0, o.1, o.2)).collect();
        Component {
            table,
            guid: fmu.guid(),
            xml: fmu.model_description_xml(),
            doc: doc::DocModel {
                table,
                guid: fmu.guid(),
                about: leak(format!(
                    "<h2>What it is</h2>\n<p>{}.</p>\n",
                    crate::svg::xml_escape(table.description)
                )),
                closing: "",
            },
            settings: Vec::new(),
            recorded: recorded.leak(),
            panels: panels.leak(),
            summary: summary.leak(),
            run_title: "DefaultExperiment with default parameters",
        }
    }

    /// Checks the component against its table: every recorded, plotted and summarised name an
    /// output with that value reference and unit, every setting a parameter or input.
    pub fn check(&self) -> Result<(), String> {
        let id = self.table.model_identifier;
        let output = |name: &str, vr: u32| -> Result<Option<&str>, String> {
            let (i, v) = self
                .table
                .variable(name)
                .ok_or_else(|| format!("{id}: no variable {name}"))?;
            let want = model_description::describe::build(self.table, "2025-01-01T00:00:00Z")
                .map_err(|e| format!("{id}: {e}"))?
                .numbering
                .vrs[i];
            if v.causality != model_description::table::Causality::Output || want != vr {
                return Err(format!(
                    "{id}: {name} (value reference {vr}) is no output of the table"
                ));
            }
            Ok(v.unit)
        };
        for (n, vr) in self.recorded {
            output(n, *vr)?;
        }
        for (n, vr, unit) in self.summary {
            let u = output(n, *vr)?.unwrap_or("1");
            if u != *unit {
                return Err(format!("{id}: the unit of {n} is {u}, not {unit}"));
            }
        }
        for (_, lines) in self.panels {
            for (n, _, _) in *lines {
                if !self.recorded.iter().any(|(m, _)| m == n) {
                    return Err(format!("{id}: the figure plots {n}, which is not recorded"));
                }
            }
        }
        for s in &self.settings {
            let (_, v) = self
                .table
                .variable(&s.name)
                .ok_or_else(|| format!("{id}: no variable {}", s.name))?;
            if !matches!(
                v.causality,
                model_description::table::Causality::Parameter
                    | model_description::table::Causality::Input
            ) {
                return Err(format!("{id}: {} cannot be set", s.name));
            }
        }
        Ok(())
    }
}

/// Checks, documents and zips the FMU of `c` from its checked library `so` (loaded for the
/// documentation run) and `bins`; returns the archive.
pub fn package(
    paths: &Paths,
    so: &Path,
    bins: &fmu_zip::Binaries,
    c: &Component,
) -> Result<PathBuf, String> {
    let id = c.table.model_identifier;
    c.check()?;
    let lib = fmi2_importer::FmuLibrary::load(so)?;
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
            binaries: bins,
            reference_files: None,
            model_exchange: None,
        },
    );
    let fmu = paths.fmu_of(id);
    let entries = fmu_zip::fmu_entries(id, c.xml, bins, html);
    fmu_zip::write_zip_checked(&fmu, &entries)?;
    println!(
        "fmu: {} ({})",
        fmu.display(),
        fmu_zip::platforms(bins).join(", ")
    );
    Ok(fmu)
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_component_records_and_sets_what_its_table_declares() {
        for c in [
            crate::road_fmu::component(),
            crate::corner_fmu::component(),
            crate::chassis_fmu::component(),
        ] {
            c.check().unwrap_or_else(|e| panic!("{e}"));
        }
        let mut bad = crate::chassis_fmu::component();
        bad.summary = &[("vdv_L", 0, "m/s2")];
        assert!(bad.check().is_err());
    }
}
