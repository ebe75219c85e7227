//! `lunar_coupling_study`: the rover's co-simulation coupling designs measured against the
//! monolithic rover of the same vehicle; the results and the recommendation are
//! `packaging/coupling/RESULTS.md`.
//!
//! `cargo run --release -p lunar_coupling_study` runs every design in every transfer order on
//! the LRV body's four cases at every step and on the decoupled body's at 10 and 1 ms (about 2
//! minutes on the 2-core machine) and writes `packaging/coupling/RESULTS.md`; `-- --full` runs
//! every case at every step (about 2.5 minutes; the committed RESULTS.md); `-- --out FILE`
//! writes elsewhere; `-- --reference-check` gives the monolithic reference's own error alone.
//! `COUPLING_DESIGNS=a1,e4` and `COUPLING_CASES=0,4` (indices into the case list) narrow a run.

mod case;
mod master;
mod report;
mod spindle_cut;
mod study;
mod suspension_cut;
mod vehicle;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let full = args.iter().any(|a| a == "--full");
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("RESULTS.md"));
    let text = if args.iter().any(|a| a == "--reference-check") {
        report::reference_check()
    } else {
        report::study(full)
    };
    print!("{text}");
    if let Err(e) = std::fs::write(&out, &text) {
        eprintln!("cannot write {}: {e}", out.display());
        std::process::exit(1);
    }
    eprintln!("written: {}", out.display());
}
