//! The FMI attributes of a variable in the table: its base type ([`BaseType`], [`BaseKind`]),
//! [`Causality`], [`Variability`], [`Initial`] and its [`Start`] value.

/// FMI base type of a scalar variable as written in the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// `<Real>`: a 64-bit float.
    Real,
    /// `<Integer>`: a 32-bit signed integer.
    Integer,
    /// `<Boolean>`: `fmi2Boolean`.
    Boolean,
    /// `<Enumeration declaredType="..">`, naming an [`EnumType`](super::EnumType) of `ENUM_TYPES`.
    Enumeration(&'static str),
}

/// Value-reference space of a base type, i.e. which `fmi2Get*/fmi2Set*` family reaches it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseKind {
    /// `fmi2GetReal` / `fmi2SetReal`.
    Real,
    /// `fmi2GetInteger` / `fmi2SetInteger` (also reaches Enumeration variables).
    Integer,
    /// `fmi2GetBoolean` / `fmi2SetBoolean`.
    Boolean,
    /// `fmi2GetString` / `fmi2SetString` (this model has no String variable).
    String,
}

impl BaseType {
    /// Value-reference space of this base type; Enumeration shares the Integer space.
    pub const fn kind(&self) -> BaseKind {
        match self {
            BaseType::Real => BaseKind::Real,
            BaseType::Integer | BaseType::Enumeration(_) => BaseKind::Integer,
            BaseType::Boolean => BaseKind::Boolean,
        }
    }

    /// XML element name of the type-specific child of `<ScalarVariable>`.
    pub const fn element(&self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::Enumeration(_) => "Enumeration",
        }
    }
}

/// FMI 2.0 `causality` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the environment before initialisation (`initial="exact"`, start given).
    Parameter,
    /// Computed by the FMU from parameters during initialisation.
    CalculatedParameter,
    /// Set by the environment during the simulation (start given, no `initial`).
    Input,
    /// Computed by the FMU, readable by the environment.
    Output,
    /// The independent variable, `time`, s.
    Independent,
    /// Internal to the FMU, readable by the environment: here the continuous states that are
    /// no outputs and the state derivatives (Model Exchange), bound to none of the generated
    /// structs.
    Local,
}

impl Causality {
    /// Attribute value as spelled in the FMI 2.0 XSD.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Independent => "independent",
            Causality::Local => "local",
        }
    }
}

/// FMI 2.0 `variability` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation.
    Fixed,
    /// May be changed by the environment between communication steps (parameters only).
    Tunable,
    /// Changes only at events (required for Integer, Boolean and Enumeration outputs).
    Discrete,
    /// May change at any time (Real only).
    Continuous,
}

impl Variability {
    /// Attribute value as spelled in the FMI 2.0 XSD.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// Initialised with the start value.
    Exact,
    /// Start value is an iteration guess.
    Approx,
    /// Computed by the FMU during initialisation; no start value.
    Calculated,
}

impl Initial {
    /// Attribute value as spelled in the FMI 2.0 XSD.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// Start value of a variable, typed like its base type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// Start of a Real variable, in the variable's unit.
    Real(f64),
    /// Start of an Integer variable.
    Integer(i32),
    /// Start of a Boolean variable.
    Boolean(bool),
    /// Start of an Enumeration variable: the item value (items are numbered from 1).
    Enumeration(i32),
}
