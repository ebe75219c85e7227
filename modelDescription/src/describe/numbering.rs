//! The numbering of a model table ([`number`]): the value references of each base type and the
//! `ModelStructure` indices of the outputs, states, derivatives and initial unknowns.

use crate::table::*;

/// Value references and `ModelStructure` indices of a table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Numbering {
    /// Value reference of each variable, in table order.
    pub vrs: Vec<u32>,
    /// Table index of each Real value reference (array index = value reference).
    pub real: Vec<usize>,
    /// Table index of each Integer (and Enumeration) value reference.
    pub integer: Vec<usize>,
    /// Table index of each Boolean value reference.
    pub boolean: Vec<usize>,
    /// 1-based `ModelVariables` indices of the outputs.
    pub outputs: Vec<usize>,
    /// Table indices of the continuous states, in state-vector order (the order of their
    /// derivatives in the table).
    pub states: Vec<usize>,
    /// Table indices of the state derivatives, in state-vector order.
    pub derivatives: Vec<usize>,
    /// 1-based `ModelVariables` indices of the initial unknowns, ascending: the outputs and
    /// calculated parameters, the derivatives and the states that are calculated or approx.
    pub initial_unknowns: Vec<usize>,
}

/// Numbers the variables of `t`: each base type in table order from 0 (Enumeration shares the
/// Integer space).
pub fn number(t: &ModelTable) -> Numbering {
    let mut n = Numbering {
        vrs: Vec::with_capacity(t.variables.len()),
        real: Vec::new(),
        integer: Vec::new(),
        boolean: Vec::new(),
        outputs: Vec::new(),
        states: Vec::new(),
        derivatives: Vec::new(),
        initial_unknowns: Vec::new(),
    };
    for (derivative, state) in t.derivatives() {
        if let Some(state) = state {
            n.derivatives.push(derivative);
            n.states.push(state);
        }
    }
    for (i, v) in t.variables.iter().enumerate() {
        let space = match v.base {
            BaseType::Real => &mut n.real,
            BaseType::Integer | BaseType::Enumeration(_) => &mut n.integer,
            BaseType::Boolean => &mut n.boolean,
        };
        n.vrs.push(space.len() as u32);
        space.push(i);
        let initial_unknown = matches!(v.initial, Some(Initial::Calculated | Initial::Approx));
        if v.causality == Causality::Output {
            n.outputs.push(i + 1);
        }
        let continuous = n.states.contains(&i) || n.derivatives.contains(&i);
        if initial_unknown
            && (continuous
                || matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                ))
        {
            n.initial_unknowns.push(i + 1);
        }
    }
    n
}
