//! [`Variable`]: one row of the variable table, one `<ScalarVariable>`, and its constructors
//! (one per kind of variable) and builder methods.

use super::{BaseKind, BaseType, Causality, Initial, Start, Variability};

/// One row of the variable table: one `<ScalarVariable>`.
///
/// Its value reference is not stored here: `build.rs` assigns it from the table order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// FMI variable name (flat naming convention), also the name of its `vr` constant.
    pub name: &'static str,
    /// Human-readable description.
    pub description: &'static str,
    /// Base type (and declared enumeration type).
    pub base: BaseType,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// FMI `initial`, `None` where the attribute must be absent (inputs, `time`).
    pub initial: Option<Initial>,
    /// Start value, `None` where the attribute must be absent.
    pub start: Option<Start>,
    /// Unit name (declared in `UNITS`), Real only; required except on local variables (a
    /// filter state has no physical unit).
    pub unit: Option<&'static str>,
    /// Display unit name (declared under `unit` in `UNITS`), Real only.
    pub display_unit: Option<&'static str>,
    /// Inclusive lower bound in `unit`, as declared in the XML (Real and Integer).
    pub min: Option<f64>,
    /// Inclusive upper bound in `unit`, as declared in the XML (Real and Integer).
    pub max: Option<f64>,
    /// Outputs and derivatives: the knowns (continuous states and inputs, by name) this
    /// variable depends on directly: the `dependencies` of its `<Unknown>` in
    /// `<ModelStructure><Outputs>` or `<Derivatives>`. `None` omits the attribute (depends on
    /// everything), `Some(&[])` declares no dependency. Co-Simulation masters look only at the
    /// inputs among them (the states are internal there).
    pub dependencies: Option<&'static [&'static str]>,
    /// Derivatives: the name of the continuous state this variable is the time derivative of;
    /// `describe` turns it into the `derivative` attribute (the state's 1-based index). The
    /// order of the derivatives in the table is the order of the continuous-state vector.
    pub derivative_of: Option<&'static str>,
    /// Name of the Rust field the variable binds to (in the generated `Params`, `Inputs`,
    /// `Outputs` or `Calculated` struct); `None`: the variable's name.
    pub field: Option<&'static str>,
}

impl Variable {
    const fn new(
        name: &'static str,
        base: BaseType,
        causality: Causality,
        variability: Variability,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            description,
            base,
            causality,
            variability,
            initial: None,
            start: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            dependencies: None,
            derivative_of: None,
            field: None,
        }
    }

    /// The independent variable (Real, continuous, no start), in `unit`.
    pub const fn independent(name: &'static str, unit: &'static str, desc: &'static str) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Real,
            Causality::Independent,
            Variability::Continuous,
            desc,
        );
        v.unit = Some(unit);
        v
    }

    /// A fixed Real parameter with `initial="exact"` and the given start, in `unit`.
    pub const fn par_real(
        name: &'static str,
        unit: &'static str,
        start: f64,
        desc: &'static str,
    ) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Real,
            Causality::Parameter,
            Variability::Fixed,
            desc,
        );
        v.unit = Some(unit);
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::Real(start));
        v
    }

    /// A fixed Integer parameter with `initial="exact"` and the given start.
    pub const fn par_int(name: &'static str, start: i32, desc: &'static str) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Integer,
            Causality::Parameter,
            Variability::Fixed,
            desc,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::Integer(start));
        v
    }

    /// A fixed Enumeration parameter of type `type_name` starting at item value `start`.
    pub const fn par_enum(
        name: &'static str,
        type_name: &'static str,
        start: i32,
        desc: &'static str,
    ) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Enumeration(type_name),
            Causality::Parameter,
            Variability::Fixed,
            desc,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::Enumeration(start));
        v
    }

    /// A continuous Real input with the given start (no `initial` attribute), in `unit`.
    pub const fn input_real(
        name: &'static str,
        unit: &'static str,
        start: f64,
        desc: &'static str,
    ) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Real,
            Causality::Input,
            Variability::Continuous,
            desc,
        );
        v.unit = Some(unit);
        v.start = Some(Start::Real(start));
        v
    }

    /// A continuous Real output, `initial="calculated"`, no start, in `unit`.
    pub const fn output_real(name: &'static str, unit: &'static str, desc: &'static str) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Real,
            Causality::Output,
            Variability::Continuous,
            desc,
        );
        v.unit = Some(unit);
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A discrete Boolean output, `initial="calculated"`, no start.
    pub const fn output_bool(name: &'static str, desc: &'static str) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Boolean,
            Causality::Output,
            Variability::Discrete,
            desc,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A fixed Real calculated parameter, `initial="calculated"`, no start, in `unit`.
    pub const fn calc_real(name: &'static str, unit: &'static str, desc: &'static str) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Real,
            Causality::CalculatedParameter,
            Variability::Fixed,
            desc,
        );
        v.unit = Some(unit);
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A continuous Real `local` variable, `initial="calculated"`, no start, in `unit` (`None`:
    /// no unit): a continuous state that is no output.
    pub const fn state(name: &'static str, unit: Option<&'static str>, desc: &'static str) -> Self {
        let mut v = Self::new(
            name,
            BaseType::Real,
            Causality::Local,
            Variability::Continuous,
            desc,
        );
        v.unit = unit;
        v.initial = Some(Initial::Calculated);
        v
    }

    /// The time derivative `name` (spelled `der(<state>)`) of the continuous state `state`: a
    /// continuous Real `local` variable, `initial="calculated"`, no start, in `unit` (`None`: no
    /// unit). Its `derivative` attribute is computed from `state` when the table is described.
    pub const fn derivative(
        name: &'static str,
        state: &'static str,
        unit: Option<&'static str>,
        desc: &'static str,
    ) -> Self {
        let mut v = Self::state(name, unit, desc);
        v.derivative_of = Some(state);
        v
    }

    /// The same variable with a display unit (declared under its unit in `UNITS`).
    pub const fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    /// The same variable with an inclusive lower bound, in its unit.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// The same variable with an inclusive upper bound, in its unit.
    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// The same output or derivative declaring the knowns it depends on directly (names of
    /// continuous states and inputs).
    pub const fn depends_on(mut self, knowns: &'static [&'static str]) -> Self {
        self.dependencies = Some(knowns);
        self
    }

    /// The same variable with `variability="tunable"` (parameters only).
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// The same variable bound to the Rust field `field` (where its FMI name is no Rust
    /// field name, e.g. `K` to `shear_k`).
    pub const fn field(mut self, field: &'static str) -> Self {
        self.field = Some(field);
        self
    }

    /// The Rust field the variable binds to.
    pub const fn field_name(&self) -> &'static str {
        match self.field {
            Some(f) => f,
            None => self.name,
        }
    }

    /// The Rust identifier of the variable (its `vr` constant): the name, with a derivative's
    /// `der(x)` spelled `der_x`.
    pub fn rust_ident(&self) -> String {
        match self
            .name
            .strip_prefix("der(")
            .and_then(|n| n.strip_suffix(')'))
        {
            Some(state) => format!("der_{state}"),
            None => self.name.to_string(),
        }
    }

    /// Whether the variable binds to a field of a generated struct (every causality but
    /// `local` and `independent`).
    pub const fn has_field(&self) -> bool {
        !matches!(self.causality, Causality::Local | Causality::Independent)
    }

    /// The value-reference space of the variable.
    pub const fn kind(&self) -> BaseKind {
        self.base.kind()
    }

    /// Real start value, `None` if the variable has no Real start.
    pub const fn start_real(&self) -> Option<f64> {
        match self.start {
            Some(Start::Real(x)) => Some(x),
            _ => None,
        }
    }

    /// Integer or Enumeration start value, `None` if the variable has none.
    pub const fn start_integer(&self) -> Option<i32> {
        match self.start {
            Some(Start::Integer(x)) | Some(Start::Enumeration(x)) => Some(x),
            _ => None,
        }
    }

    /// Boolean start value, `None` if the variable has none.
    pub const fn start_boolean(&self) -> Option<bool> {
        match self.start {
            Some(Start::Boolean(x)) => Some(x),
            _ => None,
        }
    }
}
