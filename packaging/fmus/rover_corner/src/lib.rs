//! The shared library of the `LunarRoverCorner` FMU: the FMI 2.0 functions of the generic
//! layer for one corner of the rover, as C symbols.

fmi2::export_fmi2!(lunar_rover::fmu::rover_corner::LunarRoverCorner);
