//! The FMI 2.0 model descriptions of this crate's FMUs: the variable tables (declared once, in
//! the `model_description` crate), the `modelDescription.xml`, the GUIDs, the value references
//! and the Rust bindings `build.rs` generates from them.
//!
//! [`quarter_car`] is `LunarRoverQuarterCar`; the items at the top of this module are its, for
//! the FMI layer and the tests. [`road_profile`] is `RoadProfile`, the road as an FMU of its own;
//! [`rover_corner`] is `LunarRoverCorner`, one corner of the rover for system co-simulation, and
//! [`rover_chassis`] is `LunarRoverChassis`, the rover's body.
//! [`enums`] holds the enumeration types of every table.

// One module per registered FMU (`quarter_car`, `road_profile`, `rover_corner`,
// `rover_chassis`) and the `for_each_fmu!` macro, generated from the registry.
include!(concat!(env!("OUT_DIR"), "/bindings.rs"));

/// The enumeration types of the tables, generated once each.
pub mod enums {
    include!(concat!(env!("OUT_DIR"), "/enums.rs"));
}

pub use model_description::table::*;
pub use quarter_car::{
    DERIVATIVE_VRS, GUID, MODEL_DESCRIPTION_XML, NUMBER_OF_CONTINUOUS_STATES,
    NUMBER_OF_EVENT_INDICATORS, STATE_VRS, VARIABLE_VRS, derivative_position, state_position, vr,
};

use quarter_car as generated;

/// `modelIdentifier` of the quarter car (also its shared library's file stem).
pub const MODEL_IDENTIFIER: &str = generated::TABLE.model_identifier;
/// Its `<ModelVariables>`, in order.
pub const VARIABLES: &[Variable] = generated::TABLE.variables;
/// Its `<LogCategories>`, in order.
pub const LOG_CATEGORIES: &[LogCategory] = generated::TABLE.log_categories;
/// Its `<TypeDefinitions>`.
pub const ENUM_TYPES: &[&EnumType] = generated::TABLE.enum_types;
/// Its `description` attribute.
pub const MODEL_DESCRIPTION_TEXT: &str = generated::TABLE.description;

/// Number of Real value references (0..REAL_COUNT), `time` included.
pub const REAL_COUNT: usize = generated::REAL_INDEX.len();
/// Number of Integer value references (0..INTEGER_COUNT), Enumeration variables included.
pub const INTEGER_COUNT: usize = generated::INTEGER_INDEX.len();
/// Number of Boolean value references (0..BOOLEAN_COUNT).
pub const BOOLEAN_COUNT: usize = generated::BOOLEAN_INDEX.len();

/// The variable with value reference `vr` in the space `base`, as (index in `VARIABLES`,
/// variable); O(1). Enumeration variables are found through `BaseKind::Integer`; this model has
/// no String variable, so `BaseKind::String` always gives `None`.
pub fn find(base: BaseKind, vr: u32) -> Option<(usize, &'static Variable)> {
    let space: &[usize] = match base {
        BaseKind::Real => &generated::REAL_INDEX,
        BaseKind::Integer => &generated::INTEGER_INDEX,
        BaseKind::Boolean => &generated::BOOLEAN_INDEX,
        BaseKind::String => &[],
    };
    let index = *space.get(usize::try_from(vr).ok()?)?;
    VARIABLES.get(index).map(|v| (index, v))
}

/// The variable named `name` (exact FMI name, case-sensitive: `K` and `k` differ), as
/// (index in `VARIABLES`, variable); O(log n).
pub fn by_name(name: &str) -> Option<(usize, &'static Variable)> {
    let names = &generated::NAME_INDEX;
    let pos = names.binary_search_by(|(n, _)| (*n).cmp(name)).ok()?;
    let index = names[pos].1;
    VARIABLES.get(index).map(|v| (index, v))
}

/// Value reference of `VARIABLES[index]`, `None` if `index` is out of range.
pub fn value_reference(index: usize) -> Option<u32> {
    VARIABLE_VRS.get(index).copied()
}

/// 1-based `ModelVariables` indices listed in `<ModelStructure><Outputs>`, ascending.
pub fn output_indices() -> &'static [usize] {
    &generated::OUTPUT_INDICES
}

/// 1-based `ModelVariables` indices listed in `<ModelStructure><InitialUnknowns>`, ascending.
pub fn initial_unknown_indices() -> &'static [usize] {
    &generated::INITIAL_UNKNOWN_INDICES
}

/// The enumeration type named `name` (e.g. `"ContactModel"`).
pub fn enum_type(name: &str) -> Option<&'static EnumType> {
    generated::TABLE.enum_type(name)
}

/// The item with value `value` of the enumeration type `type_name`.
pub fn enum_item(type_name: &str, value: i32) -> Option<&'static EnumItem> {
    enum_type(type_name)?.item_by_value(value)
}

/// Position of the log category `name` in `LOG_CATEGORIES` (usable as a bit index).
pub fn log_category_index(name: &str) -> Option<usize> {
    LOG_CATEGORIES.iter().position(|c| c.name == name)
}

/// The `<DefaultExperiment>` of the model description.
pub fn default_experiment() -> DefaultExperiment {
    generated::TABLE.default_experiment
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::schema::FmiModelDescription;

    #[test]
    fn the_compiled_in_description_is_the_tables() {
        let md = FmiModelDescription::from_xml(MODEL_DESCRIPTION_XML).expect("parses");
        assert_eq!(md.guid, GUID);
        assert_eq!(md.model_variables.variables.len(), VARIABLES.len());
        for (i, v) in VARIABLES.iter().enumerate() {
            let sv = &md.model_variables.variables[i];
            assert_eq!(sv.name, v.name);
            assert_eq!(Some(sv.value_reference), value_reference(i));
            assert_eq!(
                find(v.kind(), sv.value_reference),
                Some((i, v)),
                "find {}",
                v.name
            );
            assert_eq!(by_name(v.name), Some((i, v)), "by_name {}", v.name);
        }
        assert!(by_name("nonexistent").is_none());
        assert!(find(BaseKind::Real, REAL_COUNT as u32).is_none());
        assert!(find(BaseKind::String, 0).is_none());
        assert_eq!(log_category_index("logCalls"), Some(6));
        assert_eq!(enum_item("ContactModel", 2).map(|i| i.name), Some("soil"));
    }

    #[test]
    fn the_state_and_derivative_vrs_are_the_xmls() {
        let md = FmiModelDescription::from_xml(MODEL_DESCRIPTION_XML).expect("parses");
        assert_eq!(md.number_of_event_indicators, Some(3));
        assert_eq!(NUMBER_OF_EVENT_INDICATORS, 3);
        assert_eq!(NUMBER_OF_CONTINUOUS_STATES, 21);
        let ders = md.model_structure.derivatives();
        assert_eq!(ders.len(), NUMBER_OF_CONTINUOUS_STATES);
        for (k, u) in ders.iter().enumerate() {
            let der = md.variable_by_index(u.index).expect("derivative");
            assert_eq!(der.value_reference, DERIVATIVE_VRS[k], "{}", der.name);
            let model_description::schema::VariableType::Real(r) = &der.value else {
                panic!("{} is not Real", der.name);
            };
            let state = md
                .variable_by_index(r.derivative.expect("derivative"))
                .unwrap();
            assert_eq!(state.value_reference, STATE_VRS[k], "{}", state.name);
            assert_eq!(der.name, format!("der({})", state.name));
            let (si, _) = find(BaseKind::Real, STATE_VRS[k]).unwrap();
            let (di, _) = find(BaseKind::Real, DERIVATIVE_VRS[k]).unwrap();
            assert_eq!(state_position(si), Some(k));
            assert_eq!(derivative_position(di), Some(k));
            assert_eq!(state_position(di), None);
            // Locals are bound to no generated struct.
            assert_eq!(quarter_car::Outputs::default().real(di), None);
        }
        assert_eq!(STATE_VRS[0], vr::y1);
        assert_eq!(DERIVATIVE_VRS[0], vr::der_y1);
        assert_eq!(STATE_VRS[5], vr::wk1);
    }
}
