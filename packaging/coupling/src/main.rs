//! `lunar_coupling_study`: the rover's co-simulation coupling designs measured against the
//! monolithic rover of the same vehicle (see `RESULTS.md` next to this crate).
//!
//! `cargo run --release -p lunar_coupling_study` runs the default study (every design on the
//! main cases at every step and order, the other cases at 10 and 1 ms) and writes
//! `packaging/coupling/RESULTS.md`; `-- --full` runs every case at every step; `-- --out FILE`
//! writes elsewhere.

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
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("RESULTS.md")
        });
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
