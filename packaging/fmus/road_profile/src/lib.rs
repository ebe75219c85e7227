//! The shared library of the `RoadProfile` FMU: the FMI 2.0 functions of the generic layer for
//! the road source, as C symbols.

fmi2::export_fmi2!(lunar_rover::fmu::road_profile::RoadProfile);
