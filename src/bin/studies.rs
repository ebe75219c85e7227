//! The paper's studies (MODEL.md section 8) reproduced with this model; prints markdown tables.
//!
//! Default road (ISO class E, AR(1) profile, seeds 1..N), lunar nominal soil, default parameters
//! unless swept. First the contact models at 10 km/h (rigid road, soil with the paper's load law,
//! hysteretic soil), then on soil (paper law) sweeps of wheel radius r, wheel width b, speed v,
//! suspension stiffness k and damping c, and last the speed sweep again on the road the paper's
//! eq. 18 actually produces (no sqrt(v): Gd(n0)/v), to show where its speed claim comes from.
//! Each row is the mean over the seeds of:
//!
//! - `a_rms`: unweighted RMS of the sprung acceleration y1'' (what the paper plots), m/s^2, with
//!   its standard error over the seeds;
//! - `a_w_rms`: ISO 2631-1 Wk-weighted RMS of y1'', m/s^2;
//! - `y1 std`: standard deviation of the absolute sprung-mass position y1 about its run mean,
//!   from samples of y1 every `SAMPLE_STEP` (dominated by the long road waves), m;
//! - `y1-q rms`: RMS of the sprung-mass position relative to its static ride height over the
//!   local ground, `(y1 - q) - (y1 - q)(t = 0)`, from the same samples, m;
//! - `d_rms`: RMS suspension deflection from static (the model's output), m;
//! - `airborne`: fraction of the time the wheel is off the ground;
//! - `DLC`: dynamic load coefficient std(Fz)/((m1 + m2)*g).
//!
//! Usage: `cargo run --release --bin studies [-- --duration 200 --seeds 4 --threads 2]`

use lunar_rover::{ContactModel, Inputs, Params, Simulation};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Communication step, and sampling interval of y1 and q, s.
const SAMPLE_STEP: f64 = 0.005;

/// Number of metrics of one run.
const N_METRICS: usize = 7;

/// Column headers of the metrics, in the order of `RunMetrics::values`.
const METRIC_HEADERS: [&str; N_METRICS] = [
    "a_rms m/s^2",
    "a_w_rms m/s^2",
    "y1 std mm",
    "y1-q rms mm",
    "d_rms mm",
    "airborne %",
    "DLC",
];

/// Display scale of each metric (m to mm, fraction to %).
const METRIC_SCALE: [f64; N_METRICS] = [1.0, 1.0, 1e3, 1e3, 1e3, 100.0, 1.0];

/// Decimals shown for each metric.
const METRIC_DIGITS: [usize; N_METRICS] = [4, 4, 1, 2, 2, 1, 3];

/// Metrics of one run, in the order of `METRIC_HEADERS`, SI units.
struct RunMetrics {
    values: [f64; N_METRICS],
}

/// One configuration of a study: a row of a table.
struct Case {
    /// Table the row belongs to.
    table: usize,
    /// Value shown in the first column.
    label: String,
    /// Parameters (the seed is set per run).
    params: Params,
    /// Forward speed, m/s.
    v: f64,
}

/// One table: a title and the header of its first column.
struct Table {
    title: &'static str,
    column: &'static str,
}

/// Command-line options.
struct Options {
    duration: f64,
    seeds: i32,
    threads: usize,
}

fn parse_options() -> Result<Options, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut o = Options {
        duration: 200.0,
        seeds: 4,
        threads: 2,
    };
    let mut i = 0;
    while i < args.len() {
        let value = args
            .get(i + 1)
            .ok_or_else(|| format!("option {} needs a value", args[i]))?;
        let bad = |e: &dyn std::fmt::Display| format!("{} {value}: {e}", args[i]);
        match args[i].as_str() {
            "--duration" => o.duration = value.parse().map_err(|e| bad(&e))?,
            "--seeds" => o.seeds = value.parse().map_err(|e| bad(&e))?,
            "--threads" => o.threads = value.parse().map_err(|e| bad(&e))?,
            other => {
                return Err(format!(
                    "unknown option {other} (use --duration S, --seeds N, --threads T)"
                ));
            }
        }
        i += 2;
    }
    if !(o.duration.is_finite() && o.duration >= 1.0) {
        return Err(format!("--duration {} must be >= 1 s", o.duration));
    }
    if o.seeds < 1 {
        return Err(format!("--seeds {} must be >= 1", o.seeds));
    }
    if o.threads < 1 {
        return Err(format!("--threads {} must be >= 1", o.threads));
    }
    Ok(o)
}

/// Runs one case with one seed for `duration` s and returns its metrics.
fn run(case: &Case, seed: i32, duration: f64) -> Result<RunMetrics, String> {
    let params = Params {
        seed,
        ..case.params.clone()
    };
    let inputs = Inputs {
        v: case.v,
        ..Inputs::default()
    };
    let mut sim = Simulation::start(&params, inputs, 0.0).map_err(|e| e.to_string())?;
    let get = |sim: &Simulation, name: &str| -> Result<f64, String> {
        sim.outputs()
            .get(name)
            .ok_or_else(|| format!("no output {name}"))
    };
    let out0 = sim.outputs();
    let y1_0 = out0.get("y1").ok_or("no output y1")?;
    let rel_0 = y1_0 - out0.get("q").ok_or("no output q")?;
    let n = (duration / SAMPLE_STEP).round() as usize;
    // Sums about the starting value to keep the variance free of cancellation.
    let (mut s1, mut s2, mut r2) = (0.0, 0.0, 0.0);
    for i in 0..n {
        sim.advance(i as f64 * SAMPLE_STEP, SAMPLE_STEP)
            .map_err(|e| format!("{} seed {seed}: {e}", case.label))?;
        let out = sim.outputs();
        let (y1, q) = match (out.get("y1"), out.get("q")) {
            (Some(y1), Some(q)) => (y1, q),
            _ => return Err("no output y1 or q".into()),
        };
        let dy = y1 - y1_0;
        s1 += dy;
        s2 += dy * dy;
        let rel = (y1 - q) - rel_0;
        r2 += rel * rel;
    }
    let nf = n.max(1) as f64;
    let y1_std = (s2 / nf - (s1 / nf).powi(2)).max(0.0).sqrt();
    Ok(RunMetrics {
        values: [
            get(&sim, "a_rms")?,
            get(&sim, "a_w_rms")?,
            y1_std,
            (r2 / nf).sqrt(),
            get(&sim, "d_rms")?,
            get(&sim, "airborne_fraction")?,
            get(&sim, "dlc")?,
        ],
    })
}

/// The tables and their rows.
fn studies() -> (Vec<Table>, Vec<Case>) {
    let base = Params::default();
    let v10 = 10.0 / 3.6;
    let tables = vec![
        Table {
            title: "Contact model at 10 km/h (paper: rigid road vs deformable terrain)",
            column: "contact",
        },
        Table {
            title: "Wheel radius r (soil, paper law)",
            column: "r m",
        },
        Table {
            title: "Wheel width b (soil, paper law)",
            column: "b m",
        },
        Table {
            title: "Speed v (soil, paper law)",
            column: "v km/h",
        },
        Table {
            title: "Suspension stiffness k (soil, paper law)",
            column: "k N/m",
        },
        Table {
            title: "Suspension damping c (soil, paper law)",
            column: "c N*s/m",
        },
        Table {
            title: "Speed v on the paper's road: eq. 18 without sqrt(v), i.e. Gd(n0) = 4096e-6/v (v in m/s) (soil, paper law)",
            column: "v km/h",
        },
    ];
    let mut cases = Vec::new();
    for (label, cm) in [
        ("rigid", ContactModel::Rigid),
        ("soil (paper law)", ContactModel::Soil),
        ("soil_hysteretic", ContactModel::SoilHysteretic),
    ] {
        cases.push(Case {
            table: 0,
            label: label.into(),
            params: Params {
                contact_model: cm,
                ..base.clone()
            },
            v: v10,
        });
    }
    for r in [0.15, 0.2, 0.3, 0.41, 0.5] {
        cases.push(Case {
            table: 1,
            label: format!("{r}"),
            params: Params { r, ..base.clone() },
            v: v10,
        });
    }
    for b in [0.1, 0.15, 0.23, 0.3] {
        cases.push(Case {
            table: 2,
            label: format!("{b}"),
            params: Params { b, ..base.clone() },
            v: v10,
        });
    }
    for v_kmh in [5.0, 8.0, 10.0, 14.0, 18.0] {
        cases.push(Case {
            table: 3,
            label: format!("{v_kmh}"),
            params: base.clone(),
            v: v_kmh / 3.6,
        });
    }
    for k in [3000.0, 6000.0, 9000.0, 20000.0, 60000.0] {
        cases.push(Case {
            table: 4,
            label: format!("{k}"),
            params: Params { k, ..base.clone() },
            v: v10,
        });
    }
    for c in [500.0, 1500.0, 3000.0, 5753.0, 10000.0] {
        cases.push(Case {
            table: 5,
            label: format!("{c}"),
            params: Params { c, ..base.clone() },
            v: v10,
        });
    }
    // The paper's eq. 18 lacks the sqrt(v) of the white-noise gain: its road in time is that of
    // the correct filter with Gd(n0) replaced by Gd(n0)/v (v in m/s, SI taken literally); the
    // cut-off term 2*pi*n00*v*q is right, so in distance this is an AR(1) road of that Gd.
    let gd_e = lunar_rover::RoadClass::E.gd_n0().unwrap_or(4096e-6);
    for v_kmh in [5.0, 8.0, 10.0, 14.0, 18.0] {
        let v = v_kmh / 3.6;
        cases.push(Case {
            table: 6,
            label: format!("{v_kmh}"),
            params: Params {
                road_class: lunar_rover::RoadClass::Custom,
                gd_n0: gd_e / v,
                w: 2.0,
                ..base.clone()
            },
            v,
        });
    }
    (tables, cases)
}

/// Mean and standard error of the mean of `x`.
fn mean_and_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    if x.len() < 2 {
        return (mean, 0.0);
    }
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

fn main() {
    let started = Instant::now();
    let command: Vec<String> = std::env::args().collect();
    let options = match parse_options() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("studies: {e}");
            std::process::exit(2);
        }
    };
    let (tables, cases) = studies();
    let seeds: Vec<i32> = (1..=options.seeds).collect();
    let jobs: Vec<(usize, i32)> = (0..cases.len())
        .flat_map(|c| seeds.iter().map(move |&s| (c, s)))
        .collect();
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<RunMetrics, String>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..options.threads {
            scope.spawn(|| {
                loop {
                    let j = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&(c, seed)) = jobs.get(j) else {
                        break;
                    };
                    let r = run(&cases[c], seed, options.duration);
                    if let Ok(mut all) = results.lock() {
                        all[j] = Some(r);
                    }
                }
            });
        }
    });
    let results = match results.into_inner() {
        Ok(r) => r,
        Err(_) => {
            eprintln!("studies: a worker thread failed");
            std::process::exit(1);
        }
    };

    println!("# The paper's studies with this model\n");
    println!("Command: `{}`\n", command.join(" "));
    println!(
        "ISO 8608 class E road (AR(1), seeds {}..{}), lunar nominal soil, Params::default() unless swept; {} s per run, mean over {} seeds (a_rms +- standard error over the seeds). \
         y1 std: std of the absolute y1 about its run mean; y1-q rms: y1 relative to its static height over the local ground, `(y1 - q) - (y1 - q)(0)`; both from samples every {} s.\n",
        seeds[0],
        seeds[seeds.len() - 1],
        options.duration,
        options.seeds,
        SAMPLE_STEP
    );
    let mut failed = false;
    for (ti, table) in tables.iter().enumerate() {
        println!("## {}\n", table.title);
        print!("| {} |", table.column);
        for h in METRIC_HEADERS {
            print!(" {h} |");
        }
        println!();
        println!("|---|{}", "---:|".repeat(N_METRICS));
        for (ci, case) in cases.iter().enumerate().filter(|(_, c)| c.table == ti) {
            let mut per_metric: Vec<Vec<f64>> = vec![Vec::new(); N_METRICS];
            let mut errors = Vec::new();
            for (j, &(c, _)) in jobs.iter().enumerate() {
                if c != ci {
                    continue;
                }
                match &results[j] {
                    Some(Ok(m)) => {
                        for (k, v) in m.values.iter().enumerate() {
                            per_metric[k].push(*v);
                        }
                    }
                    Some(Err(e)) => errors.push(e.clone()),
                    None => errors.push("not run".into()),
                }
            }
            if !errors.is_empty() {
                failed = true;
                println!("| {} | failed: {} |", case.label, errors.join("; "));
                continue;
            }
            print!("| {} |", case.label);
            for (k, values) in per_metric.iter().enumerate() {
                let (m, se) = mean_and_se(values);
                let s = METRIC_SCALE[k];
                if k == 0 {
                    print!(" {:.4} +- {:.4} |", m * s, se * s);
                } else {
                    print!(" {:.*} |", METRIC_DIGITS[k], m * s);
                }
            }
            println!();
        }
        println!();
    }
    println!(
        "Total run time: {:.1} s ({} runs on {} threads)",
        started.elapsed().as_secs_f64(),
        jobs.len(),
        options.threads
    );
    if failed {
        std::process::exit(1);
    }
}
