//! Writes the seed corpus of the fuzz targets: valid serialised states (every contact model
//! and road method after 0.3 s with a 50 ms running-RMS window, and states in initialisation
//! mode and terminated), each as
//! the whole buffer (first byte even) and as a payload to seal (first byte odd), and a few
//! call sequences (the regressions of `tests/quarter_car_fuzz.rs` among them).
//!
//! `cargo +nightly run --release --bin make_seeds -- <corpus dir>` (tests/fuzz/run.sh does it).

use fmi2::export::functions::*;
use lunar_rover::fmu::quarter_car::LunarRoverQuarterCar as M;
use lunar_rover_fuzz::{Fmu, payload_of, vr};
use std::path::PathBuf;

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "corpus".into()));
    let states = dir.join("deserialize_state");
    let calls = dir.join("call_sequence");
    std::fs::create_dir_all(&states).expect("corpus folder");
    std::fs::create_dir_all(&calls).expect("corpus folder");
    let mut n = 0;
    for contact in 1..=3 {
        for road in 1..=4 {
            let mut fmu = Fmu::new();
            let c = fmu.raw();
            let vrs = [vr("contact_model"), vr("road_method")];
            let mut phases = Vec::new();
            unsafe {
                fmi2SetInteger::<M>(c, vrs.as_ptr(), 2, [contact, road].as_ptr());
                // A short running-RMS window keeps the states small (fast to mutate).
                fmi2SetReal::<M>(c, [vr("rms_window")].as_ptr(), 1, [0.05].as_ptr());
                fmi2SetupExperiment::<M>(c, 1, 1e-4, 0.0, 1, 10.0);
                fmi2EnterInitializationMode::<M>(c);
                phases.push("init");
                fmu.get_state();
                fmi2ExitInitializationMode::<M>(c);
                for k in 0..300 {
                    fmi2DoStep::<M>(c, k as f64 * 1e-3, 1e-3, 1);
                }
                phases.push("run");
                fmu.get_state();
                fmi2Terminate::<M>(c);
                phases.push("terminated");
                fmu.get_state();
            }
            let _ = fmu.take_log();
            for (i, phase) in phases.into_iter().enumerate() {
                let bytes = fmu.serialize(i).expect("serialises");
                let payload = payload_of(&bytes).expect("own header").to_vec();
                let name = format!("c{contact}_r{road}_{phase}");
                let whole: Vec<u8> = [0u8].into_iter().chain(bytes).collect();
                let sealed: Vec<u8> = [1u8].into_iter().chain(payload).collect();
                std::fs::write(states.join(format!("{name}_whole")), whole).expect("write");
                std::fs::write(states.join(format!("{name}_payload")), sealed).expect("write");
                n += 2;
            }
        }
    }
    // Call sequences: fresh, each prelude, and the n00 = 5e-324 finding (SetReal of
    // the Real at index `n00` with raw bits, EnterInit, ExitInit, DoStep(now, 1e-300)).
    let reals = lunar_rover_fuzz::vrs_of(lunar_rover::model_description::BaseKind::Real);
    let n00 = reals.iter().position(|r| *r == vr("n00")).expect("n00") as u8;
    let mut seqs: Vec<Vec<u8>> = (0u8..48)
        .step_by(5)
        .map(|p| vec![p, 6, 3, 4, 6, 3, 4, 10, 12, 0, 0])
        .collect();
    let mut finding = vec![0u8, 0, 0, 2, n00, 0];
    finding.extend_from_slice(&5e-324f64.to_le_bytes());
    finding.extend_from_slice(&[15, 0, 15, 1, 6, 3, 0]);
    seqs.push(finding);
    for (i, s) in seqs.iter().enumerate() {
        std::fs::write(calls.join(format!("seq{i:02}")), s).expect("write");
    }
    println!(
        "{n} states and {} call sequences in {}",
        seqs.len(),
        dir.display()
    );
}
