//! Binding of the FMU variables (the generated table in `model_description`) to the physics
//! core's storage: parameter fields, inputs and outputs. Variables are matched by name, so the
//! value references come only from the table; `tests` check that every variable is bound.

use crate::model_description::{self as md, BaseKind, Causality, Variability, Variable};
use crate::outputs::output_index;
use crate::params::{ContactModel, Inputs, Params, RoadMethod};
use crate::road::RoadClass;
use crate::terramechanics::{LoadLaw, SoilPreset};

macro_rules! real_params {
    ($($name:literal => $field:ident),* $(,)?) => {
        /// Names of the Real parameters, in the order of their ids.
        pub const REAL_PARAM_NAMES: &[&str] = &[$($name),*];
        /// Value of Real parameter `id`.
        pub fn real_param(p: &Params, id: usize) -> f64 {
            let values = [$(p.$field),*];
            values[id]
        }
        /// Sets Real parameter `id`.
        pub fn set_real_param(p: &mut Params, id: usize, value: f64) {
            let fields = [$(&mut p.$field),*];
            if let Some(f) = fields.into_iter().nth(id) {
                *f = value;
            }
        }
    };
}

real_params! {
    "r" => r, "b" => b, "m1" => m1, "m2" => m2, "k" => k, "c" => c, "g" => g,
    "kc" => kc, "kphi" => kphi, "n" => n, "cohesion" => cohesion, "phi" => phi, "K" => shear_k,
    "c1" => c1, "c2" => c2, "K_e" => k_e, "c_s" => c_s, "kt" => kt, "zeta_t" => zeta_t,
    "Gd_n0" => gd_n0, "w" => w, "dx_road" => dx_road, "n00" => n00, "dx_soil" => dx_soil,
    "h_max" => h_max, "rms_window" => rms_window,
}

/// The Integer and Enumeration parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IntParam {
    /// `contact_model`
    ContactModel,
    /// `load_law`
    LoadLaw,
    /// `soil_preset`
    SoilPreset,
    /// `road_method`
    RoadMethod,
    /// `road_class`
    RoadClass,
    /// `seed`
    Seed,
}

/// The inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputId {
    /// `v`, m/s
    V,
    /// `q_ext`, m
    QExt,
    /// `F_ext`, N
    FExt,
    /// `s`
    S,
}

/// Where a variable's value lives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    /// The independent variable.
    Time,
    /// A Real parameter (index into `REAL_PARAM_NAMES`).
    RealParam(usize),
    /// An Integer or Enumeration parameter.
    IntParam(IntParam),
    /// An input.
    Input(InputId),
    /// An output or calculated parameter (index into `OUTPUT_NAMES`).
    Output(usize),
}

/// The binding of `var`, or None if the physics core has nothing of that name.
pub fn bind(var: &Variable) -> Option<Binding> {
    let name = var.name;
    match var.causality {
        Causality::Independent => Some(Binding::Time),
        Causality::Parameter => REAL_PARAM_NAMES
            .iter()
            .position(|n| *n == name)
            .map(Binding::RealParam)
            .or_else(|| {
                let p = match name {
                    "contact_model" => IntParam::ContactModel,
                    "load_law" => IntParam::LoadLaw,
                    "soil_preset" => IntParam::SoilPreset,
                    "road_method" => IntParam::RoadMethod,
                    "road_class" => IntParam::RoadClass,
                    "seed" => IntParam::Seed,
                    _ => return None,
                };
                Some(Binding::IntParam(p))
            }),
        Causality::Input => {
            let i = match name {
                "v" => InputId::V,
                "q_ext" => InputId::QExt,
                "F_ext" => InputId::FExt,
                "s" => InputId::S,
                _ => return None,
            };
            Some(Binding::Input(i))
        }
        Causality::Output | Causality::CalculatedParameter => {
            output_index(name).map(Binding::Output)
        }
    }
}

/// True if `var` may be set in the state described by the flags (FMI 2.0 rules for CS):
/// before initialisation, parameters and inputs; in initialisation mode, the same; during the
/// simulation, inputs and tunable parameters only.
pub fn settable(var: &Variable, initialized: bool) -> Result<(), String> {
    match var.causality {
        Causality::Input => Ok(()),
        Causality::Parameter if !initialized => Ok(()),
        Causality::Parameter if var.variability == Variability::Tunable => Ok(()),
        Causality::Parameter => Err(format!(
            "parameter '{}' is fixed: it can only be set before fmi2ExitInitializationMode",
            var.name
        )),
        Causality::Output => Err(format!("'{}' is an output and cannot be set", var.name)),
        Causality::CalculatedParameter => Err(format!(
            "'{}' is a calculated parameter and cannot be set",
            var.name
        )),
        Causality::Independent => Err(format!("'{}' is the independent variable", var.name)),
    }
}

/// Value of an input.
pub fn input(inputs: &Inputs, id: InputId) -> f64 {
    match id {
        InputId::V => inputs.v,
        InputId::QExt => inputs.q_ext,
        InputId::FExt => inputs.f_ext,
        InputId::S => inputs.s,
    }
}

/// Sets an input.
pub fn set_input(inputs: &mut Inputs, id: InputId, value: f64) {
    match id {
        InputId::V => inputs.v = value,
        InputId::QExt => inputs.q_ext = value,
        InputId::FExt => inputs.f_ext = value,
        InputId::S => inputs.s = value,
    }
}

fn enum_type_of(var: &Variable) -> Option<&'static str> {
    match var.base {
        md::BaseType::Enumeration(t) => Some(t),
        _ => None,
    }
}

fn item_value(type_name: &str, item: &str) -> i32 {
    md::enum_type(type_name)
        .and_then(|t| t.items.iter().find(|i| i.name == item))
        .map(|i| i.value)
        .unwrap_or(0)
}

fn item_name(var: &Variable, value: i32) -> Result<&'static str, String> {
    let t = enum_type_of(var).ok_or_else(|| format!("'{}' is not an enumeration", var.name))?;
    md::enum_item(t, value).map(|i| i.name).ok_or_else(|| {
        let items: Vec<String> = md::enum_type(t)
            .map(|e| {
                e.items
                    .iter()
                    .map(|i| format!("{}={}", i.value, i.name))
                    .collect()
            })
            .unwrap_or_default();
        format!(
            "{} = {} is not an item of {} (allowed: {})",
            var.name,
            value,
            t,
            items.join(", ")
        )
    })
}

fn contact_model_name(m: ContactModel) -> &'static str {
    match m {
        ContactModel::Rigid => "rigid",
        ContactModel::Soil => "soil",
        ContactModel::SoilHysteretic => "soil_hysteretic",
    }
}

fn road_method_name(m: RoadMethod) -> &'static str {
    match m {
        RoadMethod::Ar1 => "ar1",
        RoadMethod::Harmonic => "harmonic",
        RoadMethod::TimeFilter => "time_filter",
        RoadMethod::External => "external",
    }
}

const ROAD_CLASSES: [(RoadClass, &str); 9] = [
    (RoadClass::A, "A"),
    (RoadClass::B, "B"),
    (RoadClass::C, "C"),
    (RoadClass::D, "D"),
    (RoadClass::E, "E"),
    (RoadClass::F, "F"),
    (RoadClass::G, "G"),
    (RoadClass::H, "H"),
    (RoadClass::Custom, "custom"),
];

/// Value of an Integer/Enumeration parameter as the FMU reports it.
pub fn int_param(p: &Params, var: &Variable, id: IntParam) -> i32 {
    let t = enum_type_of(var).unwrap_or("");
    match id {
        IntParam::Seed => p.seed,
        IntParam::ContactModel => item_value(t, contact_model_name(p.contact_model)),
        IntParam::LoadLaw => item_value(t, p.load_law.name()),
        IntParam::SoilPreset => item_value(t, p.soil_preset.map(|s| s.name()).unwrap_or("custom")),
        IntParam::RoadMethod => item_value(t, road_method_name(p.road_method)),
        IntParam::RoadClass => {
            let name = ROAD_CLASSES
                .iter()
                .find(|(c, _)| *c == p.road_class)
                .map(|(_, n)| *n)
                .unwrap_or("");
            item_value(t, name)
        }
    }
}

/// Sets an Integer/Enumeration parameter; an unknown item is an error naming the allowed ones.
pub fn set_int_param(
    p: &mut Params,
    var: &Variable,
    id: IntParam,
    value: i32,
) -> Result<(), String> {
    if id == IntParam::Seed {
        p.seed = value;
        return Ok(());
    }
    let name = item_name(var, value)?;
    let unknown = || format!("item '{name}' of {} has no model counterpart", var.name);
    match id {
        IntParam::ContactModel => {
            p.contact_model = ContactModel::ALL
                .into_iter()
                .find(|m| contact_model_name(*m) == name)
                .ok_or_else(unknown)?
        }
        IntParam::LoadLaw => p.load_law = LoadLaw::from_name(name)?,
        IntParam::SoilPreset => {
            p.soil_preset = if name == "custom" {
                None
            } else {
                Some(SoilPreset::from_name(name)?)
            }
        }
        IntParam::RoadMethod => {
            p.road_method = RoadMethod::ALL
                .into_iter()
                .find(|m| road_method_name(*m) == name)
                .ok_or_else(unknown)?
        }
        IntParam::RoadClass => {
            p.road_class = ROAD_CLASSES
                .iter()
                .find(|(_, n)| *n == name)
                .map(|(c, _)| *c)
                .ok_or_else(unknown)?
        }
        IntParam::Seed => {}
    }
    Ok(())
}

/// Bindings of every variable, in table order (None where unbound: a table error, see tests).
pub fn all_bindings() -> Vec<Option<Binding>> {
    md::VARIABLES.iter().map(bind).collect()
}

/// The value-reference space of a variable.
pub fn kind(var: &Variable) -> BaseKind {
    var.base.kind()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variable_is_bound_and_start_values_are_the_defaults() {
        let p = Params::default();
        let inputs = Inputs::default();
        for var in md::VARIABLES {
            let b = bind(var).unwrap_or_else(|| panic!("variable '{}' has no binding", var.name));
            match (b, var.start) {
                (Binding::RealParam(id), Some(md::Start::Real(s))) => {
                    assert_eq!(real_param(&p, id), s, "start of {}", var.name)
                }
                (
                    Binding::IntParam(id),
                    Some(md::Start::Integer(s) | md::Start::Enumeration(s)),
                ) => assert_eq!(int_param(&p, var, id), s, "start of {}", var.name),
                (Binding::Input(id), Some(md::Start::Real(s))) => {
                    assert_eq!(input(&inputs, id), s, "start of {}", var.name)
                }
                (Binding::Output(_) | Binding::Time, None) => {}
                (b, s) => panic!("{}: binding {b:?} with start {s:?}", var.name),
            }
        }
    }

    /// The instance applies tunable parameters during the run through
    /// `Simulation::set_suspension`, which knows k and c only.
    #[test]
    fn only_k_and_c_are_tunable_parameters() {
        let tunable: Vec<&str> = md::VARIABLES
            .iter()
            .filter(|v| {
                v.causality == Causality::Parameter && v.variability == Variability::Tunable
            })
            .map(|v| v.name)
            .collect();
        assert_eq!(tunable, ["k", "c"]);
    }

    #[test]
    fn every_output_name_is_a_variable() {
        for name in crate::outputs::OUTPUT_NAMES {
            assert!(
                md::by_name(name).is_some(),
                "output {name} missing from the table"
            );
        }
        for name in REAL_PARAM_NAMES {
            assert!(
                md::by_name(name).is_some(),
                "parameter {name} missing from the table"
            );
        }
    }

    #[test]
    fn enumerations_round_trip_through_item_values() {
        for var in md::VARIABLES {
            let Some(Binding::IntParam(id)) = bind(var) else {
                continue;
            };
            let Some(t) = enum_type_of(var) else { continue };
            for item in md::enum_type(t).unwrap().items {
                let mut p = Params::default();
                set_int_param(&mut p, var, id, item.value).unwrap();
                assert_eq!(
                    int_param(&p, var, id),
                    item.value,
                    "{}={}",
                    var.name,
                    item.name
                );
            }
            let mut p = Params::default();
            let e = set_int_param(&mut p, var, id, 99).unwrap_err();
            assert!(
                e.contains(var.name) && e.contains("99") && e.contains("allowed"),
                "{e}"
            );
        }
    }
}
