//! The shared library of the `SpringDamper` test FMU: the FMI 2.0 functions of the generic layer
//! for the spring-damper, as C symbols.

fmi2::export_fmi2!(lunar_rover::fmu::spring_damper::SpringDamper);
