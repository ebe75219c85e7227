//! The Rust bindings of a model table, as source text for a model crate's `build.rs` to write
//! into `OUT_DIR` and the crate to `include!`.
//!
//! For a table, [`model_module`] writes: the GUID and the model description's text (from the
//! file `build.rs` wrote), the value references (`vr::<name>`) and the lookup tables of the FMI
//! layer, and four structs with one named field per variable, each documented from its row:
//! `Params` (the parameters: Real as `f64`, Integer as `i32`, Enumeration as its enum), `Inputs`,
//! `Outputs` (Real as `f64`, Boolean as `bool`) and `Calculated` (the calculated parameters).
//! `Params` and `Inputs` get their start values as `Default` and a `check_declared_ranges`
//! that refuses a value outside the declared `[min, max]` (or not finite) with an error naming
//! the variable, its value and the range; all four get accessors by table index for the FMI
//! layer (`real`, `set_real`, `integer`, `set_integer`, `boolean`), `Outputs` and `Calculated`
//! also by name (`get`) and the first value that is not finite (`first_non_finite`).
//! The local variables (continuous states that are no outputs, state derivatives) bind to no
//! struct; for Model Exchange the module gives `NUMBER_OF_CONTINUOUS_STATES`,
//! `NUMBER_OF_EVENT_INDICATORS`, `STATE_VRS` and `DERIVATIVE_VRS` (Real value references in
//! state-vector order), `STATE_INDICES` and `DERIVATIVE_INDICES` (table indices) and
//! `state_position` / `derivative_position` (table index to state-vector position). A
//! derivative's `vr` constant is spelled `der_x` for `der(x)`.
//! [`enums_module`] writes the enumerations of several tables, once each: one variant per item
//! (its name in CamelCase), with the item values, names and descriptions.
//!
//! The generated code refers to `crate::error::ParamError` (`ParamError::new(name, value,
//! allowed)`) of the including crate.
//!
//! The submodules: `structs` (the four structs), `model` ([`model_module`]), `registry`
//! ([`bindings_module`]), `enums` ([`enums_module`]).

mod enums;
mod model;
mod registry;
mod structs;

pub use enums::enums_module;
pub use model::model_module;
pub use registry::bindings_module;

/// A number as Rust source (round-trips bit for bit).
fn lit(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::structs::rust_type;
    use super::*;
    use crate::describe;
    use crate::models::quarter_car::TABLE;

    #[test]
    fn numbers_round_trip_as_rust_literals() {
        for x in [
            0.41,
            1e-4,
            2e8,
            0.0,
            -1e9,
            2.7777777777777777,
            0.6108652381980153,
            1.0,
        ] {
            let s = lit(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
            assert!(s.contains(['.', 'e']), "{s} is not a float literal");
        }
    }

    #[test]
    fn the_quarter_car_module_binds_every_variable_once() {
        let n = describe::number(&TABLE);
        let src = model_module(&TABLE, &n, "{g}", "/x.xml");
        for v in TABLE.variables {
            if !v.has_field() {
                assert!(
                    !src.contains(&format!("    pub {}: ", v.field_name())),
                    "{} binds to a field",
                    v.name
                );
                continue;
            }
            let decl = format!("    pub {}: {},", v.field_name(), rust_type(v));
            assert_eq!(src.matches(&decl).count(), 1, "{}", v.name);
            assert!(
                src.contains(&format!("pub const {}: u32", v.rust_ident())),
                "{}",
                v.name
            );
        }
        assert!(src.contains("pub shear_k: f64,"));
        assert!(src.contains("pub soil_preset: SoilPreset,"));
        assert!(src.contains("soil_preset: SoilPreset::Custom,"));
        assert!(src.contains("pub in_contact: bool,"));
        assert!(src.contains(
            r#"return Err(crate::error::ParamError::new("r", self.r, "0.01 <= r <= 5"));"#
        ));
        assert!(src.contains("pub struct Calculated {"));
    }

    #[test]
    fn the_continuous_states_and_derivatives_are_listed_in_state_order() {
        let n = describe::number(&TABLE);
        let src = model_module(&TABLE, &n, "{g}", "/x.xml");
        let vr = |name: &str| n.vrs[TABLE.variable(name).expect(name).0];
        let states = ["y1", "v1", "y2", "v2", "X", "wk1"];
        let vrs: Vec<String> = states.iter().map(|x| vr(x).to_string()).collect();
        let want = format!("pub static STATE_VRS: [u32; 21] = [{}, ", vrs.join(", "));
        assert!(src.contains(&want), "{want}");
        let ders: Vec<String> = ["der(y1)", "der(v1)"]
            .iter()
            .map(|x| vr(x).to_string())
            .collect();
        let want = format!(
            "pub static DERIVATIVE_VRS: [u32; 21] = [{}, ",
            ders.join(", ")
        );
        assert!(src.contains(&want), "{want}");
        assert!(src.contains("pub const NUMBER_OF_CONTINUOUS_STATES: usize = 21;"));
        assert!(src.contains("pub const NUMBER_OF_EVENT_INDICATORS: usize = 3;"));
        assert!(src.contains(&format!("pub const der_y1: u32 = {};", vr("der(y1)"))));
        let y1 = TABLE.variable("y1").unwrap().0;
        assert!(src.contains(&format!("        {y1} => Some(0),")));
        let road = describe::number(&crate::models::road_profile::TABLE);
        let src = model_module(&crate::models::road_profile::TABLE, &road, "{g}", "/x.xml");
        assert!(src.contains("pub static STATE_VRS: [u32; 0] = [];"));
        assert!(src.contains("pub const NUMBER_OF_EVENT_INDICATORS: usize = 0;"));
    }

    #[test]
    fn parameters_without_integers_still_answer_set_integer() {
        // The chassis has Real parameters only: its integer and set_integer answer nothing,
        // with no match of a single arm (unreachable code, clippy's match_single_binding).
        let t = &crate::models::rover_chassis::TABLE;
        let src = model_module(t, &describe::number(t), "{g}", "/x.xml");
        for (f, none) in [
            (
                "pub fn set_integer(&mut self, index: usize, value: i32)",
                "Ok(false)",
            ),
            ("pub fn integer(&self, index: usize)", "None"),
        ] {
            let body = src
                .split(f)
                .nth(1)
                .and_then(|s| s.split("\n    }\n").next())
                .expect(f);
            assert!(body.contains(none) && !body.contains("match"), "{body}");
        }
    }

    #[test]
    fn enumerations_are_written_once_with_their_items() {
        let src = enums_module(&[&TABLE, &TABLE]).expect("same types");
        assert_eq!(src.matches("pub enum RoadClass {").count(), 1);
        assert!(src.contains("    SoilHysteretic = 3,"));
        assert!(src.contains("RoadClass::E => \"E\","));
        assert!(src.contains("(allowed: 1 = rigid, 2 = soil, 3 = soil_hysteretic)"));
    }
}
