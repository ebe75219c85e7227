//! The quarter car as an FMI 2.0 model: the implementation of `fmi2::export::Model` that the
//! generic FMI layer drives ([`QuarterCar`]), and the model's part of a serialised FMU state
//! ([`state`]). The shared library of the FMU (`packaging/fmus/quarter_car`) exports it with
//! `fmi2::export_fmi2!(lunar_rover::fmi::QuarterCar)`.

#[cfg(test)]
mod panic_tests;
mod quarter_car;
pub mod state;

pub use quarter_car::QuarterCar;

/// Magic bytes that open a serialised FMU state of the quarter car.
pub const STATE_MAGIC: &[u8; 8] = b"LRQCSTAT";
