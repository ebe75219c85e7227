//! The shared library of the `LunarRoverQuarterCar` FMU: the FMI 2.0 functions of the generic
//! layer for the quarter car, as C symbols.

fmi2::export_fmi2!(lunar_rover::fmu::quarter_car::LunarRoverQuarterCar);
