//! A system of FMUs: components (an FMU each, with its parameter values) and the connections
//! of outputs to inputs, checked against the FMUs' model descriptions and written as an SSP 1.0
//! `SystemStructure.ssd` (the `.ssp` archive holds it and the FMUs). The importer's master
//! (`fmi2_importer::master`) runs it.
//!
//! The SSD is written for the masters that read it: ecos (ecospy) matches the element names
//! with their literal prefixes `ssd:`, `ssc:`, `ssv:`, wants `version="1.0"`, flat components
//! under `ssd:Elements`, and applies an inline `ssv:ParameterSet` only when its `init` names the
//! set; it sets no Enumeration, so an SSD binds none (a master here may still set one with
//! fmi2SetInteger: [`System::check`] accepts an Integer value for it). fmpy's
//! `simulate_ssp` validates the SSD against the SSP 1.0 schemas and takes the parameters as an
//! argument (`component.variable`, matched by the component-name prefix: no component name may
//! be the prefix of another, checked here).

use crate::schema::{Causality, FmiModelDescription, VariableType};
use std::fmt::Write;

/// An SSD connector: (name, kind, SSC type).
type Connector<'a> = (&'a str, &'static str, &'static str);

/// A parameter value bound in the SSD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A Real parameter.
    Real(f64),
    /// An Integer parameter.
    Integer(i32),
}

/// One component: an instance of an FMU.
#[derive(Clone, Debug)]
pub struct Component {
    /// Instance name (no name may be the prefix of another: fmpy matches by prefix).
    pub name: String,
    /// The FMU's modelIdentifier (its file is `<identifier>.fmu`).
    pub identifier: &'static str,
    /// Named parameter sets (an `ssv:ParameterSet` each; a master applies one, before
    /// initialisation): set name and (parameter, value).
    pub parameter_sets: Vec<(String, Vec<(String, ParamValue)>)>,
    /// Outputs declared as SSD connectors beyond the connected ones (what a master records).
    pub recorded: Vec<String>,
}

/// A connection from an output to an input: (component, variable) each.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    /// Source component and output.
    pub from: (String, String),
    /// Destination component and input.
    pub to: (String, String),
}

/// A system of FMUs.
#[derive(Clone, Debug)]
pub struct System {
    /// System name.
    pub name: String,
    /// The components.
    pub components: Vec<Component>,
    /// The connections.
    pub connections: Vec<Connection>,
    /// DefaultExperiment start and stop time, s.
    pub experiment: (f64, f64),
}

/// The model description of FMU `identifier` among `descriptions`.
fn description<'d>(
    descriptions: &'d [(&str, FmiModelDescription)],
    identifier: &str,
) -> Result<&'d FmiModelDescription, String> {
    descriptions
        .iter()
        .find(|(id, _)| *id == identifier)
        .map(|(_, d)| d)
        .ok_or_else(|| format!("no model description of {identifier}"))
}

impl System {
    /// Checks the system against the model descriptions of its FMUs: names unique and none
    /// the prefix of another, every parameter a parameter of its type, every connection an
    /// output of one Real to an input of another, every input connected at most once.
    pub fn check(&self, descriptions: &[(&str, FmiModelDescription)]) -> Result<(), String> {
        for a in &self.components {
            for b in &self.components {
                if !std::ptr::eq(a, b) && b.name.starts_with(&a.name) {
                    return Err(format!(
                        "component name {} is a prefix of {} (fmpy matches parameters by prefix)",
                        a.name, b.name
                    ));
                }
            }
            let d = description(descriptions, a.identifier)?;
            for (name, value) in a.parameter_sets.iter().flat_map(|(_, p)| p) {
                let (_, v) = d
                    .variable(name)
                    .ok_or_else(|| format!("{}: no variable {name}", a.name))?;
                let ok = v.causality() == Causality::Parameter
                    && matches!(
                        (&v.value, value),
                        (VariableType::Real(_), ParamValue::Real(_))
                            | (VariableType::Integer(_), ParamValue::Integer(_))
                            | (VariableType::Enumeration(_), ParamValue::Integer(_))
                    );
                if !ok {
                    return Err(format!(
                        "{}.{name} is no {} parameter",
                        a.name,
                        match value {
                            ParamValue::Real(_) => "Real",
                            ParamValue::Integer(_) => "Integer",
                        }
                    ));
                }
            }
        }
        for (k, c) in self.connections.iter().enumerate() {
            for ((comp, var), causality) in
                [(&c.from, Causality::Output), (&c.to, Causality::Input)]
            {
                let component = self.component(comp)?;
                let d = description(descriptions, component.identifier)?;
                let (_, v) = d
                    .variable(var)
                    .ok_or_else(|| format!("{comp}: no variable {var}"))?;
                if v.causality() != causality || !matches!(v.value, VariableType::Real(_)) {
                    return Err(format!("{comp}.{var} is no Real {causality:?}"));
                }
            }
            if self.connections[..k].iter().any(|o| o.to == c.to) {
                return Err(format!("{}.{} is connected twice", c.to.0, c.to.1));
            }
        }
        Ok(())
    }

    /// The values of parameter set `set` of component `component` (empty if it has none).
    pub fn parameters(&self, component: &Component, set: &str) -> Vec<(String, ParamValue)> {
        component
            .parameter_sets
            .iter()
            .filter(|(name, _)| name == set)
            .flat_map(|(_, p)| p.clone())
            .collect()
    }

    /// The component named `name`.
    pub fn component(&self, name: &str) -> Result<&Component, String> {
        self.components
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| format!("no component {name}"))
    }

    /// The connectors of component `c`: its connected variables and its recorded outputs,
    /// each once, as (name, kind, SSC type, unit).
    fn connectors<'a>(
        &'a self,
        c: &'a Component,
        d: &'a FmiModelDescription,
    ) -> Result<Vec<Connector<'a>>, String> {
        let mut names: Vec<&str> = Vec::new();
        for k in &self.connections {
            for (comp, var) in [&k.from, &k.to] {
                if *comp == c.name && !names.contains(&var.as_str()) {
                    names.push(var);
                }
            }
        }
        for r in &c.recorded {
            if !names.contains(&r.as_str()) {
                names.push(r);
            }
        }
        names
            .into_iter()
            .map(|n| {
                let (_, v) = d
                    .variable(n)
                    .ok_or_else(|| format!("{}: no variable {n}", c.name))?;
                let kind = match v.causality() {
                    Causality::Input => "input",
                    Causality::Output => "output",
                    other => return Err(format!("{}.{n}: no connector for {other:?}", c.name)),
                };
                let ty = match &v.value {
                    VariableType::Real(_) => "Real",
                    VariableType::Integer(_) => "Integer",
                    VariableType::Boolean(_) => "Boolean",
                    other => {
                        return Err(format!(
                            "{}.{n}: no connector of type {}",
                            c.name,
                            other.element()
                        ));
                    }
                };
                Ok((n, kind, ty))
            })
            .collect()
    }

    /// The `SystemStructure.ssd` of the system (checked first, and no Enumeration bound: ecos
    /// sets none, and SSP would want `ssv:Enumeration` by item name), with the FMUs at
    /// `resources/<identifier>.fmu`.
    pub fn ssd(&self, descriptions: &[(&str, FmiModelDescription)]) -> Result<String, String> {
        self.check(descriptions)?;
        for c in &self.components {
            let d = description(descriptions, c.identifier)?;
            for (name, _) in c.parameter_sets.iter().flat_map(|(_, p)| p) {
                if let Some((_, v)) = d.variable(name)
                    && matches!(v.value, VariableType::Enumeration(_))
                {
                    return Err(format!(
                        "{}.{name} is an Enumeration: it cannot be bound in the SSD",
                        c.name
                    ));
                }
            }
        }
        let mut o = String::new();
        let e = xml_escape;
        let _ = writeln!(o, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            o,
            r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{}" generationTool="lunar_rover packaging">"#,
            e(&self.name)
        );
        let _ = writeln!(o, r#"  <ssd:System name="{}">"#, e(&self.name));
        let _ = writeln!(o, "    <ssd:Elements>");
        for c in &self.components {
            let d = description(descriptions, c.identifier)?;
            let _ = writeln!(
                o,
                r#"      <ssd:Component name="{}" source="resources/{}.fmu" type="application/x-fmu-sharedlibrary">"#,
                e(&c.name),
                e(c.identifier)
            );
            let _ = writeln!(o, "        <ssd:Connectors>");
            // No unit attribute: it would have to reference an `ssd:Units` definition, and the
            // FMUs' model descriptions already declare every unit.
            for (name, kind, ty) in self.connectors(c, d)? {
                let _ = writeln!(
                    o,
                    r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{ty}/></ssd:Connector>"#,
                    e(name)
                );
            }
            let _ = writeln!(o, "        </ssd:Connectors>");
            if !c.parameter_sets.is_empty() {
                let _ = writeln!(o, "        <ssd:ParameterBindings>");
                for (set, parameters) in &c.parameter_sets {
                    let _ = writeln!(
                        o,
                        "          <ssd:ParameterBinding>\n            <ssd:ParameterValues>"
                    );
                    let _ = writeln!(
                        o,
                        r#"              <ssv:ParameterSet version="1.0" name="{}">"#,
                        e(set)
                    );
                    let _ = writeln!(o, "                <ssv:Parameters>");
                    for (name, value) in parameters {
                        let v = match value {
                            ParamValue::Real(x) => format!(r#"<ssv:Real value="{x:?}"/>"#),
                            ParamValue::Integer(i) => format!(r#"<ssv:Integer value="{i}"/>"#),
                        };
                        let _ = writeln!(
                            o,
                            r#"                  <ssv:Parameter name="{}">{v}</ssv:Parameter>"#,
                            e(name)
                        );
                    }
                    let _ = writeln!(
                        o,
                        "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>"
                    );
                }
                let _ = writeln!(o, "        </ssd:ParameterBindings>");
            }
            let _ = writeln!(o, "      </ssd:Component>");
        }
        let _ = writeln!(o, "    </ssd:Elements>");
        let _ = writeln!(o, "    <ssd:Connections>");
        for k in &self.connections {
            let _ = writeln!(
                o,
                r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
                e(&k.from.0),
                e(&k.from.1),
                e(&k.to.0),
                e(&k.to.1)
            );
        }
        let _ = writeln!(o, "    </ssd:Connections>");
        let _ = writeln!(o, "  </ssd:System>");
        let _ = writeln!(
            o,
            r#"  <ssd:DefaultExperiment startTime="{:?}" stopTime="{:?}"/>"#,
            self.experiment.0, self.experiment.1
        );
        let _ = writeln!(o, "</ssd:SystemStructureDescription>");
        Ok(o)
    }
}

/// Escapes text for XML content and attribute values.
fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}
