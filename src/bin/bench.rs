//! Throughput and accuracy benchmark of the physics core (not a test: it prints figures).
//!
//! For each contact model and load law: simulated seconds per wall-clock second for the default
//! scenario (class E, 10 km/h) over a long run (best and median of `--repeat` runs: the
//! machines here are shared and noisy, the best run is the one least disturbed), the internal
//! steps per simulated second, the RMS error of the sprung acceleration a1 (sampled at 1 ms)
//! against a converged reference run of the same scenario with a 16x finer internal step,
//! relative to the RMS of a1, and the relative error of the ride metric a_w RMS at the end of
//! the error run. (Where the ride is chaotic, at 12 km/h and faster on class E, trajectories
//! of any two step sizes part within 100-1000 s and the a1 error measures that divergence;
//! the metrics still converge.)
//!
//! Then (unless `--only` names a core case; `--only fmi` runs just these) the throughput of the same scenario under each contact model
//! through the exported FMI functions, called in-process as a master calls them: 1 ms
//! `fmi2DoStep`s alone, and each followed by an `fmi2GetReal` of every output.
//!
//! Usage: `cargo run --release --bin bench -- [--duration 1000] [--reference-duration 100]
//! [--repeat 3] [--h-max 0.001] [--seed 1] [--speed 10] [--only Soil/paper] [--dump FILE]`
//!
//! `--dump FILE` writes the a1 samples (m/s^2, 1 ms apart) of every case's error run, one case
//! per line in full precision, to compare builds bit for bit.
//!
//! The flags are parsed strictly (module `args`): an unknown flag, a missing or unparsable
//! value is an error listing the accepted flags (exit status 2); `--help` lists them.

// The crate root's modules resolve from src/bin/, where every file is a binary of its own.
#[path = "bench/args.rs"]
mod args;

use args::{Command, Options};
use lunar_rover::{ContactModel, Inputs, LoadLaw, Params, QuarterCarRun};
use std::time::Instant;

/// The cases of the core benchmark, in the order they run.
const CASES: [(ContactModel, LoadLaw); 6] = [
    (ContactModel::Soil, LoadLaw::Paper),
    (ContactModel::Soil, LoadLaw::Bekker),
    (ContactModel::Soil, LoadLaw::WongReece),
    (ContactModel::Soil, LoadLaw::WongReeceQuadrature),
    (ContactModel::SoilHysteretic, LoadLaw::Paper),
    (ContactModel::Rigid, LoadLaw::Paper),
];

/// The name of a case, what `--only` selects (ignoring ASCII case).
fn label(cm: ContactModel, law: LoadLaw) -> String {
    format!("{cm:?}/{}", law.name())
}

/// The settings of the command line, or the exit: 0 after `--help`, 2 after an error.
fn options() -> Options {
    let defaults = Options {
        duration: 1000.0,
        reference_duration: 100.0,
        repeat: 3,
        h_max: Params::default().h_max,
        seed: Params::default().seed,
        speed_kmh: Inputs::default().v * 3.6,
        only: None,
        dump: None,
    };
    let labels: Vec<String> = CASES.iter().map(|(cm, law)| label(*cm, *law)).collect();
    let mut choices: Vec<&str> = labels.iter().map(String::as_str).collect();
    choices.push("fmi");
    let parsed = std::env::args_os()
        .skip(1)
        .map(|a| {
            a.into_string().map_err(|a| {
                format!(
                    "bench: argument {a:?} is not valid UTF-8\n\n{}",
                    args::usage()
                )
            })
        })
        .collect::<Result<Vec<String>, String>>()
        .and_then(|a| args::parse(a, defaults, &choices));
    match parsed {
        Ok(Command::Run(o)) => o,
        Ok(Command::Help) => {
            print!("{}", args::usage());
            std::process::exit(0);
        }
        Err(e) => {
            eprint!("{e}");
            std::process::exit(2);
        }
    }
}

/// One run of `duration` s in 1 ms communication steps.
struct Run {
    /// a1 at every communication point (when recorded), m/s^2.
    a1: Vec<f64>,
    /// Wall-clock time of the stepping, s.
    wall: f64,
    /// Internal steps taken.
    steps: u64,
    /// The ride metric a_w RMS at the end, m/s^2.
    a_w_rms: f64,
}

/// Runs `duration` s at `v` m/s in 1 ms communication steps, recording a1 if asked.
fn run(p: &Params, v: f64, duration: f64, record: bool) -> Result<Run, String> {
    let inputs = Inputs {
        v,
        ..Inputs::default()
    };
    let spec = p.quarter_car().map_err(|e| e.to_string())?;
    let mut sim = QuarterCarRun::start(&spec, inputs, 0.0).map_err(|e| e.to_string())?;
    let n = (duration / 1e-3).round() as usize;
    let mut a1 = Vec::with_capacity(if record { n } else { 0 });
    let start = Instant::now();
    for i in 0..n {
        sim.advance(i as f64 * 1e-3, 1e-3)
            .map_err(|e| e.to_string())?;
        if record {
            a1.push(sim.outputs().dynamic.a1);
        }
    }
    Ok(Run {
        a1,
        wall: start.elapsed().as_secs_f64(),
        steps: sim.internal_steps(),
        a_w_rms: sim.outputs().dynamic.a_w_rms,
    })
}

/// Simulated seconds per wall-clock second of `duration` s of the default scenario of contact
/// model `cm` through the exported FMI functions (in-process, as a master calls them): 1 ms
/// communication steps, reading every Real output after each step when `read`.
fn run_fmi(cm: ContactModel, duration: f64, read: bool) -> Result<f64, String> {
    use fmi2::export::functions::*;
    use fmi2::types::*;
    use lunar_rover::fmu::quarter_car::LunarRoverQuarterCar as M;
    use lunar_rover::model_description::{self as md, BaseKind, Causality};
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(md::GUID).map_err(|e| e.to_string())?;
    let vr = |name: &str| md::by_name(name).and_then(|(i, _)| md::value_reference(i));
    let outputs: Vec<u32> = md::VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.base.kind() == BaseKind::Real && v.causality == Causality::Output)
        .filter_map(|(i, _)| md::value_reference(i))
        .collect();
    let mut values = vec![0.0; outputs.len()];
    let cm_vr = vr("contact_model").ok_or("no contact_model")?;
    let item = ContactModel::ALL
        .iter()
        .position(|c| *c == cm)
        .ok_or("no item")? as i32
        + 1;
    // SAFETY: the calls follow the FMI 2.0 sequence on the instance they create, with valid
    // pointers and array lengths.
    unsafe {
        let c = fmi2Instantiate::<M>(
            c"bench".as_ptr(),
            FMI2_COSIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            FMI2_FALSE,
            FMI2_FALSE,
        );
        if c.is_null() {
            return Err("fmi2Instantiate failed".into());
        }
        let ok = |s: i32, what: &str| {
            if s == 0 {
                Ok(())
            } else {
                Err(format!("{what} returned {s}"))
            }
        };
        ok(fmi2SetInteger::<M>(c, &cm_vr, 1, &item), "fmi2SetInteger")?;
        ok(
            fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2SetupExperiment",
        )?;
        ok(
            fmi2EnterInitializationMode::<M>(c),
            "fmi2EnterInitializationMode",
        )?;
        ok(
            fmi2ExitInitializationMode::<M>(c),
            "fmi2ExitInitializationMode",
        )?;
        let n = (duration / 1e-3).round() as usize;
        let start = Instant::now();
        for i in 0..n {
            ok(
                fmi2DoStep::<M>(c, i as f64 * 1e-3, 1e-3, FMI2_TRUE),
                "fmi2DoStep",
            )?;
            if read {
                ok(
                    fmi2GetReal::<M>(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()),
                    "fmi2GetReal",
                )?;
            }
        }
        let wall = start.elapsed().as_secs_f64();
        fmi2FreeInstance::<M>(c);
        Ok(duration / wall)
    }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn main() {
    let Options {
        duration,
        reference_duration: ref_duration,
        repeat,
        h_max,
        seed,
        speed_kmh,
        only,
        dump,
    } = options();
    let repeat = repeat.max(1);
    let v = speed_kmh / 3.6;
    println!(
        "scenario: class E, {speed_kmh} km/h, lunar nominal soil, road seed {seed}, h_max = {h_max} s; throughput over {duration} s, error over {ref_duration} s against h_max/16"
    );
    println!("sim s / wall s: best and median of {repeat} runs");
    println!(
        "{:<16} {:<22} {:>8} {:>8} {:>10} {:>16} {:>12}",
        "contact", "load law", "best", "median", "steps / s", "rms err / rms a1", "a_w_rms err"
    );
    let mut dumped = String::new();
    for (cm, law) in CASES {
        let label = label(cm, law);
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
        let result = (|| -> Result<([f64; 3], [f64; 2]), String> {
            let mut speeds = Vec::with_capacity(repeat);
            let mut steps = 0;
            for _ in 0..repeat {
                let r = run(&p, v, duration, false)?;
                speeds.push(duration / r.wall);
                steps = r.steps;
            }
            speeds.sort_by(f64::total_cmp);
            let best = speeds[repeat - 1];
            let median = speeds[repeat / 2];
            let run_a = run(&p, v, ref_duration, true)?;
            let a = run_a.a1;
            if dump.is_some() {
                dumped.push_str(&label);
                for v in &a {
                    dumped.push_str(&format!(" {v:?}"));
                }
                dumped.push('\n');
            }
            let run_r = run(&fine, v, ref_duration, true)?;
            let r = run_r.a1;
            let err: Vec<f64> = a.iter().zip(&r).map(|(x, y)| x - y).collect();
            let metric_err = (run_a.a_w_rms / run_r.a_w_rms - 1.0).abs();
            Ok((
                [best, median, steps as f64 / duration],
                [rms(&err) / rms(&r), metric_err],
            ))
        })();
        let law_name = if cm == ContactModel::Soil {
            law.name()
        } else {
            "-"
        };
        match result {
            Ok(([best, median, steps], [err, metric_err])) => println!(
                "{:<16} {:<22} {:>8.0} {:>8.0} {:>10.0} {:>16.2e} {:>12.2e}",
                format!("{cm:?}"),
                law_name,
                best,
                median,
                steps,
                err,
                metric_err
            ),
            Err(e) => println!("{:<16} {:<22} failed: {e}", format!("{cm:?}"), law_name),
        }
    }
    if let Some(path) = dump
        && let Err(e) = std::fs::write(&path, dumped)
    {
        println!("cannot write {path}: {e}");
    }
    if only
        .as_deref()
        .is_none_or(|o| o.eq_ignore_ascii_case("fmi"))
    {
        println!(
            "\nthrough the FMI functions (in-process), 1 ms communication steps: sim s / wall s, best and median of {repeat} runs"
        );
        println!(
            "{:<16} {:>8} {:>8}   {:>8} {:>8}",
            "contact", "DoStep", "", "+GetReal", "(all outputs)"
        );
        for cm in ContactModel::ALL {
            let result = (|| -> Result<[f64; 4], String> {
                let mut step_only = Vec::with_capacity(repeat);
                let mut with_read = Vec::with_capacity(repeat);
                for _ in 0..repeat {
                    step_only.push(run_fmi(cm, duration, false)?);
                    with_read.push(run_fmi(cm, duration, true)?);
                }
                step_only.sort_by(f64::total_cmp);
                with_read.sort_by(f64::total_cmp);
                Ok([
                    step_only[repeat - 1],
                    step_only[repeat / 2],
                    with_read[repeat - 1],
                    with_read[repeat / 2],
                ])
            })();
            match result {
                Ok([a, b, c, d]) => println!(
                    "{:<16} {a:>8.0} {b:>8.0}   {c:>8.0} {d:>8.0}",
                    format!("FMI/{cm:?}")
                ),
                Err(e) => println!("{:<16} failed: {e}", format!("FMI/{cm:?}")),
            }
        }
    }
}
