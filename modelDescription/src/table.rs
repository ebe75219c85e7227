//! The declaration of a model's variables: one [`Variable`] per FMI variable, with everything
//! the model description, the value references and the Rust bindings are generated from, and
//! the rest of a model's table ([`ModelTable`]): units, enumeration types, log categories,
//! the default experiment and the capabilities.
//!
//! The submodules: `kinds` (the FMI attributes of a variable), `variable` (a row),
//! `types` (units and enumeration types), `model` (the whole table); every item is
//! re-exported here.

mod kinds;
mod model;
mod types;
mod variable;

pub use kinds::{BaseKind, BaseType, Causality, Initial, Start, Variability};
pub use model::{
    CoSimulationCapabilities, DefaultExperiment, LogCategory, ModelExchangeCapabilities, ModelTable,
};
pub use types::{BaseUnit, DisplayUnit, EnumItem, EnumType, Unit, variant_name};
pub use variable::Variable;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn item_names_become_rust_variants() {
        assert_eq!(variant_name("soil_hysteretic"), "SoilHysteretic");
        assert_eq!(variant_name("wong_reece_quadrature"), "WongReeceQuadrature");
        assert_eq!(variant_name("A"), "A");
        assert_eq!(variant_name("custom"), "Custom");
    }

    #[test]
    fn a_field_defaults_to_the_variable_name() {
        let v = Variable::par_real("K", "m", 1.0, "d");
        assert_eq!(v.field_name(), "K");
        assert_eq!(v.field("shear_k").field_name(), "shear_k");
    }

    #[test]
    fn a_derivative_is_a_rust_identifier_with_der_() {
        let d = Variable::derivative("der(y1)", "y1", Some("m/s"), "d");
        assert_eq!(d.rust_ident(), "der_y1");
        assert_eq!(d.derivative_of, Some("y1"));
        assert_eq!(d.causality, Causality::Local);
        assert!(!d.has_field());
        assert_eq!(Variable::state("wk1", None, "w").rust_ident(), "wk1");
        assert!(Variable::par_real("K", "m", 1.0, "d").has_field());
    }
}
