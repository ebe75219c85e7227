//! The FMUs' adapters: for each FMU of the registry (`model_description::models::REGISTRY`),
//! `<module>::<ModelIdentifier>` implements `fmi2::export::Model` over its physics, with the
//! `MODEL_INFO` generated from its table; its shared library (`packaging/fmus/<module>`)
//! exports it with `fmi2::export_fmi2!`. An adapter converts between the generated FMI structs
//! and the physics and holds nothing the physics already holds.

#[cfg(test)]
mod panic_tests;
pub mod quarter_car;
pub mod road_profile;
pub mod rover_chassis;
pub mod rover_corner;
pub mod spring_damper;
