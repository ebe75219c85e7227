//! The declaration of a model's variables: one [`Variable`] per FMI variable, with everything
//! the model description, the value references and the Rust bindings are generated from, and
//! the rest of a model's table ([`ModelTable`]): units, enumeration types, log categories,
//! the default experiment and the capabilities.

/// FMI base type of a scalar variable as written in the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// `<Real>`: a 64-bit float.
    Real,
    /// `<Integer>`: a 32-bit signed integer.
    Integer,
    /// `<Boolean>`: `fmi2Boolean`.
    Boolean,
    /// `<Enumeration declaredType="..">`, naming an [`EnumType`] of `ENUM_TYPES`.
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

/// SI base-unit exponents and the affine conversion of a `<Unit>`:
/// value_in_SI = factor * value_in_unit + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor to the SI base units (1 for every unit of this model).
    pub factor: f64,
    /// Offset to the SI base units (0 for every unit of this model).
    pub offset: f64,
}

impl BaseUnit {
    /// A coherent SI unit kg^kg * m^m * s^s * rad^rad, factor 1, offset 0.
    pub const fn si(kg: i32, m: i32, s: i32, rad: i32) -> Self {
        BaseUnit {
            kg,
            m,
            s,
            rad,
            factor: 1.0,
            offset: 0.0,
        }
    }
}

/// A `<DisplayUnit>`: value_in_display_unit = factor * value_in_unit + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    /// Display unit name, e.g. `mm`.
    pub name: &'static str,
    /// Factor from the unit to the display unit, e.g. 1000 for m to mm.
    pub factor: f64,
    /// Offset from the unit to the display unit.
    pub offset: f64,
}

/// A `<Unit>` of `<UnitDefinitions>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Unit name as used in the `unit` attribute.
    pub name: &'static str,
    /// SI decomposition, `None` for units whose exponents are not integers (e.g. N/m^(n+1)).
    pub base: Option<BaseUnit>,
    /// Display units offered for this unit.
    pub display_units: &'static [DisplayUnit],
}

/// One `<Item>` of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumItem {
    /// Item name, e.g. `soil`.
    pub name: &'static str,
    /// Item value (1-based, contiguous).
    pub value: i32,
    /// Human-readable description.
    pub description: &'static str,
}

/// An enumeration `<SimpleType>` of `<TypeDefinitions>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumType {
    /// Type name, referenced by `BaseType::Enumeration`.
    pub name: &'static str,
    /// Human-readable description.
    pub description: &'static str,
    /// Items in declaration order.
    pub items: &'static [EnumItem],
}

impl EnumType {
    /// The item with value `value`, if any.
    pub fn item_by_value(&self, value: i32) -> Option<&'static EnumItem> {
        self.items.iter().find(|i| i.value == value)
    }

    /// The item named `name`, if any.
    pub fn item_by_name(&self, name: &str) -> Option<&'static EnumItem> {
        self.items.iter().find(|i| i.name == name)
    }

    /// Smallest item value.
    pub fn min_value(&self) -> Option<i32> {
        self.items.iter().map(|i| i.value).min()
    }

    /// Largest item value.
    pub fn max_value(&self) -> Option<i32> {
        self.items.iter().map(|i| i.value).max()
    }
}

/// A `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogCategory {
    /// Category name passed to `fmi2SetDebugLogging` and the logger.
    pub name: &'static str,
    /// Human-readable description.
    pub description: &'static str,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Communication step size, s.
    pub step_size: f64,
    /// Relative tolerance of the internal integrator, 1.
    pub tolerance: f64,
}

/// The capability flags of `<CoSimulation>` that differ between models (the others: no
/// execution tool, no asynchronous steps, any number of instances per process, no memory
/// management callbacks needed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CoSimulationCapabilities {
    /// `canHandleVariableCommunicationStepSize`.
    pub variable_step_size: bool,
    /// `canInterpolateInputs`.
    pub interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canGetAndSetFMUstate`.
    pub get_and_set_state: bool,
    /// `canSerializeFMUstate`.
    pub serialize_state: bool,
    /// `providesDirectionalDerivative`.
    pub directional_derivative: bool,
}

/// The capability flags of `<ModelExchange>` and the size of the event-indicator vector (the
/// others: no execution tool, any number of instances per process, no memory management
/// callbacks needed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelExchangeCapabilities {
    /// `numberOfEventIndicators` of the root element.
    pub event_indicators: u32,
    /// `completedIntegratorStepNotNeeded`.
    pub completed_integrator_step_not_needed: bool,
    /// `canGetAndSetFMUstate`.
    pub get_and_set_state: bool,
    /// `canSerializeFMUstate`.
    pub serialize_state: bool,
    /// `providesDirectionalDerivative`.
    pub directional_derivative: bool,
}

/// Everything a model's `modelDescription.xml` and its Rust bindings are generated from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelTable {
    /// `modelIdentifier` of `<CoSimulation>` (and of `<ModelExchange>`): also the shared
    /// library's file stem.
    pub model_identifier: &'static str,
    /// `modelName`.
    pub model_name: &'static str,
    /// `description` of `<fmiModelDescription>`.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    /// `generationDateAndTime` used when `SOURCE_DATE_EPOCH` is not set (reproducible builds).
    pub generation_date_fallback: &'static str,
    /// `<DefaultExperiment>`.
    pub default_experiment: DefaultExperiment,
    /// `<LogCategories>`, in declaration order.
    pub log_categories: &'static [LogCategory],
    /// `<UnitDefinitions>`: every unit and display unit the variables use, no other.
    pub units: &'static [Unit],
    /// `<TypeDefinitions>`: the enumeration types the variables use.
    pub enum_types: &'static [&'static EnumType],
    /// `<ModelVariables>`, in order: the 1-based position is the `ModelStructure` index.
    pub variables: &'static [Variable],
    /// The magic bytes that open a serialised FMU state of the model (distinct per model, so
    /// that one model's state is refused by another).
    pub state_magic: &'static [u8; 8],
    /// The `<CoSimulation>` capabilities.
    pub co_simulation: CoSimulationCapabilities,
    /// The `<ModelExchange>` capabilities and event indicators; `None`: Co-Simulation only
    /// (`numberOfEventIndicators="0"`).
    pub model_exchange: Option<ModelExchangeCapabilities>,
}

impl ModelTable {
    /// The enumeration type named `name`, if the table declares it.
    pub fn enum_type(&self, name: &str) -> Option<&'static EnumType> {
        self.enum_types.iter().copied().find(|t| t.name == name)
    }

    /// The unit named `name`, if the table declares it.
    pub fn unit(&self, name: &str) -> Option<&'static Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    /// The derivatives, in the order of the continuous-state vector: (table index of the
    /// derivative, table index of its state), `None` for a state name the table lacks.
    pub fn derivatives(&self) -> impl Iterator<Item = (usize, Option<usize>)> + '_ {
        self.variables
            .iter()
            .enumerate()
            .filter_map(|(i, v)| v.derivative_of.map(|s| (i, self.variable(s).map(|x| x.0))))
    }

    /// Whether the variable named `name` is a continuous state (some derivative names it).
    pub fn is_state(&self, name: &str) -> bool {
        self.variables.iter().any(|v| v.derivative_of == Some(name))
    }

    /// The variable named `name` with its position in `variables`, if declared.
    pub fn variable(&self, name: &str) -> Option<(usize, &'static Variable)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
    }
}

/// The Rust name of an enumeration item: its name in CamelCase (`soil_hysteretic` to
/// `SoilHysteretic`, `A` to `A`).
pub fn variant_name(item: &str) -> String {
    item.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            match c.next() {
                Some(f) => f.to_ascii_uppercase().to_string() + c.as_str(),
                None => String::new(),
            }
        })
        .collect()
}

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
