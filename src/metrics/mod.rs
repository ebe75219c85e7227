//! Ride-comfort metrics: ISO 2631-1 Wk frequency weighting and running RMS (MTVV).

pub mod running_rms;
pub mod wk;

pub use running_rms::RunningRms;
pub use wk::WkFilter;
