//! Output files of a run: the CSV table and the SVG figures.

use crate::sim::Trajectory;
use crate::svg::{Figure, PALETTE, Panel, Series};
use std::fmt::Write;

/// Columns of `default_run.csv`, in order (after `time`).
pub const CSV_COLUMNS: [&str; 8] = ["y1", "y2", "q", "z", "Fz", "a1", "a_w", "in_contact"];

/// The CSV header line (no newline).
pub fn csv_header() -> String {
    let mut h = String::from("time");
    for c in CSV_COLUMNS {
        h.push(',');
        h.push_str(c);
    }
    h
}

/// The CSV text: header, then one row per communication point with the [`CSV_COLUMNS`]
/// (`in_contact` as 0/1); full f64 precision.
pub fn csv(traj: &Trajectory) -> Result<String, String> {
    let cols: Vec<&[f64]> = CSV_COLUMNS
        .iter()
        .map(|c| {
            traj.column(c)
                .ok_or_else(|| format!("trajectory has no column {c}"))
        })
        .collect::<Result<_, _>>()?;
    let mut o = String::with_capacity(traj.time.len() * 120);
    o.push_str(&csv_header());
    o.push('\n');
    for (i, t) in traj.time.iter().enumerate() {
        let _ = write!(o, "{t}");
        for (c, col) in CSV_COLUMNS.iter().zip(&cols) {
            if *c == "in_contact" {
                let _ = write!(o, ",{}", if col[i] != 0.0 { 1 } else { 0 });
            } else {
                let _ = write!(o, ",{}", col[i]);
            }
        }
        o.push('\n');
    }
    Ok(o)
}

fn series(
    traj: &Trajectory,
    name: &str,
    label: &str,
    scale: f64,
    color: usize,
) -> Result<Series, String> {
    let col = traj
        .column(name)
        .ok_or_else(|| format!("trajectory has no column {name}"))?;
    Ok(Series {
        label: label.to_string(),
        color: PALETTE[color % PALETTE.len()].to_string(),
        values: col.iter().map(|v| v * scale).collect(),
    })
}

/// The run figure: positions y1, y2, q in mm (top) and accelerations a1, a_w (bottom).
pub fn run_figure(traj: &Trajectory, title: &str) -> Result<Figure, String> {
    Ok(Figure {
        title: title.to_string(),
        x_label: "time, s".into(),
        x: traj.time.clone(),
        panels: vec![
            Panel {
                y_label: "position, mm".into(),
                series: vec![
                    series(traj, "q", "q road height", 1e3, 2)?,
                    series(traj, "y2", "y2 wheel centre", 1e3, 1)?,
                    series(traj, "y1", "y1 sprung mass", 1e3, 0)?,
                ],
            },
            Panel {
                y_label: "acceleration, m/s²".into(),
                series: vec![
                    series(traj, "a1", "a1 sprung mass", 1.0, 0)?,
                    series(traj, "a_w", "a_w Wk-weighted", 1.0, 3)?,
                ],
            },
        ],
    })
}

/// The documentation figure: positions y1, y2, q in mm, a1 in m/s², Fz in N.
pub fn doc_figure(traj: &Trajectory, title: &str) -> Result<Figure, String> {
    Ok(Figure {
        title: title.to_string(),
        x_label: "time, s".into(),
        x: traj.time.clone(),
        panels: vec![
            Panel {
                y_label: "position, mm".into(),
                series: vec![
                    series(traj, "q", "q road height", 1e3, 2)?,
                    series(traj, "y2", "y2 wheel centre", 1e3, 1)?,
                    series(traj, "y1", "y1 sprung mass", 1e3, 0)?,
                ],
            },
            Panel {
                y_label: "acceleration, m/s²".into(),
                series: vec![series(traj, "a1", "a1 sprung mass", 1.0, 0)?],
            },
            Panel {
                y_label: "contact force, N".into(),
                series: vec![series(traj, "Fz", "Fz vertical load", 1.0, 1)?],
            },
        ],
    })
}

/// A figure of `panels` (y label and lines: channel, legend, scale) over time.
pub fn panels_figure(
    traj: &Trajectory,
    title: &str,
    panels: &[crate::component_fmu::PanelSpec],
) -> Result<Figure, String> {
    let panels = panels
        .iter()
        .map(|(y_label, lines)| {
            let series = lines
                .iter()
                .enumerate()
                .map(|(j, (name, label, scale))| series(traj, name, label, *scale, j))
                .collect::<Result<Vec<_>, String>>()?;
            Ok(Panel {
                y_label: y_label.to_string(),
                series,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Figure {
        title: title.to_string(),
        x_label: "time, s".into(),
        x: traj.time.clone(),
        panels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn traj() -> Trajectory {
        let names: Vec<String> = CSV_COLUMNS.iter().map(|s| s.to_string()).collect();
        let time = vec![0.0, 0.5, 1.0];
        let mut columns = (0..names.len())
            .map(|j| vec![j as f64, j as f64 + 0.25, 1.0])
            .collect::<Vec<Vec<f64>>>();
        columns[7] = vec![0.0, 1.0, 1.0]; // in_contact
        Trajectory {
            names,
            time,
            columns,
        }
    }

    #[test]
    fn csv_header_and_rows() {
        assert_eq!(csv_header(), "time,y1,y2,q,z,Fz,a1,a_w,in_contact");
        let text = csv(&traj()).expect("csv");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert_eq!(lines[0], csv_header());
        assert_eq!(lines[2], "0.5,0.25,1.25,2.25,3.25,4.25,5.25,6.25,1");
        assert!(
            lines[1].ends_with(",0"),
            "in_contact 0 as integer: {}",
            lines[1]
        );
        let mut missing = traj();
        missing.names[3] = "other".into();
        assert!(csv(&missing).is_err());
    }

    #[test]
    fn run_figure_has_the_expected_series() {
        let fig = run_figure(&traj(), "t").expect("figure");
        let labels: Vec<Vec<&str>> = fig
            .panels
            .iter()
            .map(|p| p.series.iter().map(|s| s.label.as_str()).collect())
            .collect();
        assert_eq!(
            labels,
            vec![
                vec!["q road height", "y2 wheel centre", "y1 sprung mass"],
                vec!["a1 sprung mass", "a_w Wk-weighted"]
            ]
        );
        // positions are in mm
        assert_eq!(fig.panels[0].series[2].values, vec![0.0, 250.0, 1000.0]);
        let svg = crate::svg::render_svg(&fig).expect("svg");
        crate::svg::tests::check_well_formed(&svg).expect("well-formed");
        assert_eq!(svg.matches("<polyline").count(), 5);
    }
}
