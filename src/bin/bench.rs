//! Throughput and accuracy benchmark of the physics core (not a test: it prints figures).
//!
//! For each contact model and load law: simulated seconds per wall-clock second for the default
//! scenario (class E, 10 km/h) over a long run, beside the RMS error of the sprung acceleration
//! a1 (sampled at 1 ms) against a converged reference run of the same scenario with a 16x finer
//! internal step, relative to the RMS of a1.
//!
//! Usage: `cargo run --release --bin bench -- [--duration 1000] [--reference-duration 100]
//! [--h-max 0.001] [--seed 1] [--only Soil/paper] [--dump FILE]`
//!
//! `--dump FILE` writes the a1 samples (m/s^2, 1 ms apart) of every case's error run, one case
//! per line in full precision, to compare builds bit for bit.

use lunar_rover::{ContactModel, LoadLaw, Params, Simulation};
use std::time::Instant;

fn arg(name: &str, default: f64) -> f64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs `duration` s in 1 ms communication steps; returns a1 samples and wall seconds.
fn run(p: &Params, duration: f64, record: bool) -> Result<(Vec<f64>, f64), String> {
    let mut sim = Simulation::new(p).map_err(|e| e.to_string())?;
    let n = (duration / 1e-3).round() as usize;
    let mut a1 = Vec::with_capacity(if record { n } else { 0 });
    let a1_index = lunar_rover::outputs::output_index("a1").ok_or("no a1")?;
    let start = Instant::now();
    for i in 0..n {
        sim.advance(i as f64 * 1e-3, 1e-3)
            .map_err(|e| e.to_string())?;
        if record {
            a1.push(sim.outputs().values[a1_index]);
        }
    }
    Ok((a1, start.elapsed().as_secs_f64()))
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn main() {
    let duration = arg("--duration", 1000.0);
    let ref_duration = arg("--reference-duration", 100.0);
    let h_max = arg("--h-max", Params::default().h_max);
    let seed = arg("--seed", f64::from(Params::default().seed)) as i32;
    println!(
        "default scenario (class E, 10 km/h, lunar nominal soil, road seed {seed}), h_max = {h_max} s; throughput over {duration} s, error over {ref_duration} s against h_max/16"
    );
    println!(
        "{:<16} {:<22} {:>14} {:>16}",
        "contact", "load law", "sim s / wall s", "rms err / rms a1"
    );
    let cases = [
        (ContactModel::Soil, LoadLaw::Paper),
        (ContactModel::Soil, LoadLaw::Bekker),
        (ContactModel::Soil, LoadLaw::WongReece),
        (ContactModel::Soil, LoadLaw::WongReeceQuadrature),
        (ContactModel::SoilHysteretic, LoadLaw::Paper),
        (ContactModel::Rigid, LoadLaw::Paper),
    ];
    let text_arg = |name: &str| -> Option<String> {
        std::env::args()
            .collect::<Vec<_>>()
            .windows(2)
            .find(|w| w[0] == name)
            .map(|w| w[1].clone())
    };
    let only = text_arg("--only");
    let dump = text_arg("--dump");
    let mut dumped = String::new();
    for (cm, law) in cases {
        let label = format!("{cm:?}/{}", law.name());
        if only
            .as_deref()
            .is_some_and(|o| !label.eq_ignore_ascii_case(o))
        {
            continue;
        }
        let p = Params {
            contact_model: cm,
            load_law: law,
            h_max,
            seed,
            ..Params::default()
        };
        let fine = Params {
            h_max: h_max / 16.0,
            ..p.clone()
        };
        let result = (|| -> Result<(f64, f64), String> {
            let (_, wall) = run(&p, duration, false)?;
            let (a, _) = run(&p, ref_duration, true)?;
            if dump.is_some() {
                dumped.push_str(&label);
                for v in &a {
                    dumped.push_str(&format!(" {v:?}"));
                }
                dumped.push('\n');
            }
            let (r, _) = run(&fine, ref_duration, true)?;
            let err: Vec<f64> = a.iter().zip(&r).map(|(x, y)| x - y).collect();
            Ok((duration / wall, rms(&err) / rms(&r)))
        })();
        let law_name = if cm == ContactModel::Soil {
            law.name()
        } else {
            "-"
        };
        match result {
            Ok((speed, err)) => println!(
                "{:<16} {:<22} {:>14.0} {:>16.2e}",
                format!("{cm:?}"),
                law_name,
                speed,
                err
            ),
            Err(e) => println!("{:<16} {:<22} failed: {e}", format!("{cm:?}"), law_name),
        }
    }
    if let Some(path) = dump
        && let Err(e) = std::fs::write(&path, dumped)
    {
        println!("cannot write {path}: {e}");
    }
}
