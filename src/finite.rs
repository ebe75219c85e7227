//! The rule that a model hands out finite values only: a set of named values is checked at once
//! and the first that is not finite is named, with where it arose. Every FMU's outputs and
//! calculated parameters go through [`FiniteValues::check_finite`].

use crate::error::SimError;

/// Named Real values of a model at one instant (outputs, calculated parameters).
pub trait FiniteValues {
    /// The first value that is not finite, with its FMI name (`None`: all are).
    fn first_non_finite_value(&self) -> Option<(&'static str, f64)>;

    /// `Ok` if every value is finite; else [`SimError::NonFinite`] naming the first that is not,
    /// at `context` (e.g. "at t = 1 s"), evaluated only then.
    fn check_finite(&self, context: impl FnOnce() -> String) -> Result<(), SimError> {
        check(self.first_non_finite_value(), context)
    }
}

/// `found`, the first non-finite value and its name if there is one, as an error at `context`.
pub fn check(
    found: Option<(&'static str, f64)>,
    context: impl FnOnce() -> String,
) -> Result<(), SimError> {
    match found {
        Some((name, value)) => Err(SimError::NonFinite {
            name,
            value,
            context: context(),
        }),
        None => Ok(()),
    }
}

/// Implements [`FiniteValues`] for generated structs with an inherent `first_non_finite`
/// (invoked for every registered FMU's outputs and calculated parameters by the generated
/// `model_description` module).
macro_rules! finite_values {
    ($($t:ty),* $(,)?) => {$(
        impl $crate::finite::FiniteValues for $t {
            fn first_non_finite_value(&self) -> Option<(&'static str, f64)> {
                <$t>::first_non_finite(self)
            }
        }
    )*};
}
pub(crate) use finite_values;

finite_values!(crate::outputs::Readout);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::road_profile::Outputs;

    #[test]
    fn the_first_value_that_is_not_finite_is_named_with_its_context() {
        let mut o = Outputs {
            x: 1.0,
            q: 0.0,
            q_rate: 0.0,
        };
        assert_eq!(o.check_finite(|| unreachable!("only on failure")), Ok(()));
        o.q = f64::NAN;
        o.q_rate = f64::INFINITY;
        let e = o.check_finite(|| "at X = 1 m".into()).unwrap_err();
        assert_eq!(e.to_string(), "q = NaN is not a finite number at X = 1 m");
    }
}
