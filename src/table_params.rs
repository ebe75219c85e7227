//! The parameters of a model's table as the FMI models of the workspace's component FMUs
//! handle them (RoadProfile, LunarRoverCorner, LunarRoverChassis): setting one with its own
//! rules checked, and writing and reading them all in an FMU state, by the table's order.

use crate::codec::{ByteReader, ByteWriter};
use crate::error::ParamError;
use fmi2::export::instance::within_declared_bounds;
use model_description::table::{BaseKind, Causality, Variable};

/// A model's generated `Params` (one field per parameter of its table, accessed by table
/// index), with the model's validation.
pub trait TableParams: Clone + Default {
    /// The model's variables, in table order.
    const VARIABLES: &'static [Variable];

    /// The Real parameter at table index `index`.
    fn real(&self, index: usize) -> Option<f64>;
    /// The Integer or Enumeration parameter at table index `index`.
    fn integer(&self, index: usize) -> Option<i32>;
    /// Sets the Real parameter at `index`; false if there is none.
    fn set_real(&mut self, index: usize, value: f64) -> bool;
    /// Sets the Integer or Enumeration parameter at `index`; false if there is none, an error
    /// for a value that is no item.
    fn set_integer(&mut self, index: usize, value: i32) -> Result<bool, String>;
    /// Checks every rule; the error names the parameter (or the rule's expression).
    fn validate(&self) -> Result<(), ParamError>;
}

/// Implements [`TableParams`] for a generated `Params` of `$table`, with its `validate`
/// (invoked for every registered FMU by the generated `model_description` module).
macro_rules! table_params {
    ($params:ty, $table:expr) => {
        impl $crate::table_params::TableParams for $params {
            const VARIABLES: &'static [model_description::table::Variable] = $table.variables;

            fn real(&self, index: usize) -> Option<f64> {
                <$params>::real(self, index)
            }

            fn integer(&self, index: usize) -> Option<i32> {
                <$params>::integer(self, index)
            }

            fn set_real(&mut self, index: usize, value: f64) -> bool {
                <$params>::set_real(self, index, value)
            }

            fn set_integer(&mut self, index: usize, value: i32) -> Result<bool, String> {
                <$params>::set_integer(self, index, value)
            }

            fn validate(&self) -> Result<(), $crate::error::ParamError> {
                <$params>::validate(self)
            }
        }
    };
}

pub(crate) use table_params;

/// A model's generated `Inputs` (one field per input of its table, set by table index),
/// checked against the table's declared ranges.
pub trait TableInputs: Copy {
    /// Sets the Real input at table index `index`; false if there is none.
    fn set_real(&mut self, index: usize, value: f64) -> bool;
    /// Checks every input against its declared range; the error names the input.
    fn check_declared_ranges(&self) -> Result<(), ParamError>;
}

/// Implements [`TableInputs`] for a generated `Inputs` (invoked for every registered FMU
/// with inputs by the generated `model_description` module).
macro_rules! table_inputs {
    ($inputs:ty) => {
        impl $crate::table_params::TableInputs for $inputs {
            fn set_real(&mut self, index: usize, value: f64) -> bool {
                <$inputs>::set_real(self, index, value)
            }

            fn check_declared_ranges(&self) -> Result<(), $crate::error::ParamError> {
                <$inputs>::check_declared_ranges(self)
            }
        }
    };
}

pub(crate) use table_inputs;

/// fmi2SetReal of a model with table parameters and inputs: a parameter is set in `params`
/// (see [`with_real`]) and gives `None`; an input gives `Some` of the inputs with it set,
/// within their declared ranges, for the model to check against its run before it keeps
/// them; anything else is an error.
pub fn set_real<P: TableParams, I: TableInputs>(
    params: &mut P,
    inputs: &I,
    index: usize,
    value: f64,
) -> Result<Option<I>, String> {
    let var = &P::VARIABLES[index];
    match var.causality {
        Causality::Input => {
            let mut next = *inputs;
            if !next.set_real(index, value) {
                return Err(format!("'{}' cannot be set", var.name));
            }
            next.check_declared_ranges().map_err(|e| e.to_string())?;
            Ok(Some(next))
        }
        Causality::Parameter => {
            *params = with_real(params, index, value)?;
            Ok(None)
        }
        _ => Err(format!("'{}' cannot be set", var.name)),
    }
}

/// Accepts `next` (the parameters with the one at `index` changed) unless a rule about that
/// parameter refuses it: a rule that also involves others (`c1 + c2 < 1`, a seat beyond a
/// shortened wheelbase) waits for their values, and fmi2ExitInitializationMode refuses what
/// still breaks one.
fn accept_unless_its_own_rule<P: TableParams>(next: P, index: usize) -> Result<P, String> {
    match next.validate() {
        Err(e) if e.name == P::VARIABLES[index].name => Err(e.to_string()),
        _ => Ok(next),
    }
}

/// `params` with the Real parameter at `index` set to `value` (see
/// `accept_unless_its_own_rule`).
pub fn with_real<P: TableParams>(params: &P, index: usize, value: f64) -> Result<P, String> {
    let mut next = params.clone();
    if !next.set_real(index, value) {
        return Err(format!("'{}' cannot be set", P::VARIABLES[index].name));
    }
    accept_unless_its_own_rule(next, index)
}

/// `params` with the Integer or Enumeration parameter at `index` set to `value` (see
/// `accept_unless_its_own_rule`).
pub fn with_integer<P: TableParams>(params: &P, index: usize, value: i32) -> Result<P, String> {
    let mut next = params.clone();
    if !next.set_integer(index, value)? {
        return Err(format!("'{}' cannot be set", P::VARIABLES[index].name));
    }
    accept_unless_its_own_rule(next, index)
}

/// Writes every parameter in table order (Reals as f64, Integers and Enumerations as i64).
pub fn save<P: TableParams>(params: &P, w: &mut ByteWriter) {
    for (i, v) in P::VARIABLES.iter().enumerate() {
        if v.causality != Causality::Parameter {
            continue;
        }
        match v.kind() {
            BaseKind::Real => w.f64(params.real(i).unwrap_or(0.0)),
            _ => w.i64(i64::from(params.integer(i).unwrap_or(0))),
        }
    }
}

/// Reads parameters written by [`save`]: each Real finite and within its declared range, each
/// Integer an i32 and each Enumeration one of its items (the model's rules are checked when a
/// run is restored from them).
pub fn load<P: TableParams>(r: &mut ByteReader<'_>) -> Result<P, String> {
    let mut params = P::default();
    for (i, v) in P::VARIABLES.iter().enumerate() {
        if v.causality != Causality::Parameter {
            continue;
        }
        match v.kind() {
            BaseKind::Real => {
                let x = r.f64()?;
                if !x.is_finite() {
                    return Err(format!("parameter {} = {x} is not finite", v.name));
                }
                within_declared_bounds(v, x)?;
                params.set_real(i, x);
            }
            _ => {
                let x = r.i64()?;
                let x = i32::try_from(x)
                    .map_err(|_| format!("integer parameter {} = {x} out of range", v.name))?;
                params.set_integer(i, x)?;
            }
        }
    }
    Ok(params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::spring_damper::{Inputs, Params};

    #[test]
    fn set_real_sets_a_parameter_in_place_and_hands_back_an_input_checked() {
        let index = |name: &str| {
            <Params as TableParams>::VARIABLES
                .iter()
                .position(|v| v.name == name)
                .expect("declared")
        };
        let (mut p, u) = (Params::default(), Inputs::default());
        assert_eq!(set_real(&mut p, &u, index("k"), 250.0), Ok(None));
        assert_eq!(p.k, 250.0);
        let e = set_real(&mut p, &u, index("k"), -1.0).unwrap_err();
        assert!(e.contains("k = -1"), "{e}");
        assert_eq!(p.k, 250.0, "a refused value changes nothing");
        let next = set_real(&mut p, &u, index("F"), 3.5).expect("in range");
        assert_eq!(next.map(|i| i.f), Some(3.5));
        assert_eq!(
            u.f, 0.0,
            "the caller keeps the inputs once its run accepts them"
        );
        let e = set_real(&mut p, &u, index("F"), 1e7).unwrap_err();
        assert!(e.contains("F = 10000000"), "{e}");
        let e = set_real(&mut p, &u, index("x"), 1.0).unwrap_err();
        assert!(e.contains("'x' cannot be set"), "{e}");
    }
}
