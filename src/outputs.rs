//! The outputs of the model at one instant, in the named structs generated from the variable
//! table (`modelDescription/src/models/quarter_car.rs`): the outputs that change with the state
//! and the calculated parameters, which change only with the parameters and the tunable
//! suspension.

pub use crate::model_description::quarter_car::{Calculated, Outputs};

/// What the quarter car reads out at one instant: every output and calculated parameter, SI
/// units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Readout {
    /// The outputs that change with the state.
    pub dynamic: Outputs,
    /// The calculated parameters.
    pub calculated: Calculated,
}

impl Readout {
    /// The value of the output or calculated parameter called `name` (its FMI name;
    /// `in_contact` as 0 or 1).
    pub fn get(&self, name: &str) -> Option<f64> {
        self.dynamic.get(name).or_else(|| self.calculated.get(name))
    }

    /// The Real at `index` of the variable table (`None`: not an output or calculated
    /// parameter).
    pub fn real(&self, index: usize) -> Option<f64> {
        self.dynamic
            .real(index)
            .or_else(|| self.calculated.real(index))
    }

    /// The Boolean at `index` of the variable table.
    pub fn boolean(&self, index: usize) -> Option<bool> {
        self.dynamic.boolean(index)
    }

    /// Every Real with its FMI name: the dynamic outputs, then the calculated parameters, each
    /// in table order.
    pub fn reals(&self) -> impl Iterator<Item = (&'static str, f64)> {
        self.dynamic
            .reals()
            .into_iter()
            .chain(self.calculated.reals())
    }

    /// Every value with its FMI name as bits (`in_contact` as 0 or 1), for bit-for-bit
    /// comparisons.
    pub fn bits(&self) -> Vec<(&'static str, u64)> {
        self.reals()
            .map(|(n, x)| (n, x.to_bits()))
            .chain([("in_contact", u64::from(self.dynamic.in_contact))])
            .collect()
    }

    /// The first Real that is not finite, with its FMI name (`None`: all are).
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        self.dynamic
            .first_non_finite()
            .or_else(|| self.calculated.first_non_finite())
    }
}
