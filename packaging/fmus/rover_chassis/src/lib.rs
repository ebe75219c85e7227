//! The shared library of the `LunarRoverChassis` FMU: the FMI 2.0 functions of the generic layer
//! for the chassis, as C symbols.

fmi2::export_fmi2!(lunar_rover::fmu::rover_chassis::LunarRoverChassis);
