//! The speed of the rover as a system of five FMUs (the importer's Jacobi master,
//! [`rover_system::cosimulate`]) against the monolithic rover of the same vehicle
//! ([`rover_system::monolithic`]), in the same process: the figure the `rover` report prints
//! and what `rover-speed` measures on its own. A benchmark, not a test: it prints figures.
//!
//! The two are timed alternately, `repeats` times each, and the best run of each is kept: the
//! machines here are shared and noisy, and the best run is the one least disturbed; taking
//! the two in turn exposes both to the same load. The ratio of the two speeds is the figure
//! to compare between builds (the machine's speed cancels out of it).

use crate::rover_system::{self, Unpacked};
use lunar_rover::rover::system::RoverSetup;

/// The sampling interval of the timed runs (the report's), s.
const EVERY: f64 = 0.01;

/// The speeds of one measurement.
#[derive(Clone, Copy, Debug)]
pub struct Speed {
    /// The system's communication step, s.
    pub step: f64,
    /// The simulated time of each run, s.
    pub stop: f64,
    /// Runs of each.
    pub repeats: usize,
    /// The system's best speed, simulated s per wall-clock s.
    pub system: f64,
    /// The monolithic rover's best speed, simulated s per wall-clock s.
    pub monolithic: f64,
    /// The median over the repeats of the ratio system / monolithic of the runs taken in turn.
    pub median_ratio: f64,
}

impl Speed {
    /// The system's speed over the monolithic rover's, both at their best (1: as fast).
    pub fn ratio(&self) -> f64 {
        self.system / self.monolithic
    }

    /// The figures in one line.
    pub fn line(&self, h_max: f64) -> String {
        format!(
            "speed: the 5 FMUs at {} ms steps {:.1} simulated s per s, the monolithic rover (RK4 at {} ms) {:.1}: ratio system/monolithic {:.2} (best of {} runs of {} s each; median of the ratios of runs in turn {:.2})",
            self.step * 1e3,
            self.system,
            h_max * 1e3,
            self.monolithic,
            self.ratio(),
            self.repeats,
            self.stop,
            self.median_ratio
        )
    }
}

/// Times the system of `setup` at communication step `step` and the monolithic rover, each
/// `repeats` times (at least once) in turn, to `stop` s.
pub fn measure(
    fmus: &[Unpacked],
    setup: &RoverSetup,
    step: f64,
    stop: f64,
    repeats: usize,
) -> Result<Speed, String> {
    let repeats = repeats.max(1);
    let (mut best_system, mut best_mono) = (f64::INFINITY, f64::INFINITY);
    let mut ratios = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let (_, mono) = rover_system::monolithic(setup, stop, EVERY)?;
        let (_, system) = rover_system::cosimulate(fmus, setup, step, stop, EVERY)?;
        best_system = best_system.min(system);
        best_mono = best_mono.min(mono);
        ratios.push(mono / system);
    }
    ratios.sort_by(f64::total_cmp);
    Ok(Speed {
        step,
        stop,
        repeats,
        system: stop / best_system,
        monolithic: stop / best_mono,
        median_ratio: ratios[ratios.len() / 2],
    })
}
