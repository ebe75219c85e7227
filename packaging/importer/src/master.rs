//! The fixed-step master of a [`System`]: the Jacobi algorithm of ecos'
//! `fixed_step_algorithm` and fmpy's `simulate_ssp`. Every instance steps from t to t + h with
//! the inputs it was given at t (zero-order hold), then every connection transfers. In
//! initialisation mode it propagates the outputs to the inputs once per component, as ecos
//! does, so the initial values reach every input. A transfer reads every instance's connected
//! outputs in one `fmi2GetReal`, then sets every instance's connected inputs in one
//! `fmi2SetReal` (each in the order of the connections): the same values as one call per
//! connection, with fewer calls.

use crate::{FmuLibrary, Instance};
use model_description::schema::FmiModelDescription;
use model_description::system::{ParamValue, System};

/// An FMU the master can instantiate: its library, GUID and model description.
pub struct LoadedFmu<'a> {
    /// modelIdentifier.
    pub identifier: &'static str,
    /// The loaded shared library.
    pub library: &'a FmuLibrary,
    /// Its model description.
    pub description: &'a FmiModelDescription,
    /// `file://` URI of its resources directory.
    pub resources: String,
}

/// A resolved connection: (source instance, source VR, destination instance, destination VR).
type Link = (usize, u32, usize, u32);

/// The values one instance gives or takes in a transfer: its value references, and where each
/// value is in the master's buffer of connection values.
struct Batch {
    instance: usize,
    vrs: Vec<u32>,
    /// The slot of each value in the buffer (reads: a contiguous range from `slots[0]`).
    slots: Vec<usize>,
}

/// The reads and writes of `links`, one [`Batch`] per instance in the order of first
/// appearance, the values in the buffer in the order of the reads.
fn batches(links: &[Link]) -> (Vec<Batch>, Vec<Batch>) {
    let group = |key: &dyn Fn(&Link) -> (usize, u32)| {
        let mut out: Vec<(usize, Vec<(u32, usize)>)> = Vec::new();
        for (k, l) in links.iter().enumerate() {
            let (i, vr) = key(l);
            match out.iter_mut().find(|(j, _)| *j == i) {
                Some((_, v)) => v.push((vr, k)),
                None => out.push((i, vec![(vr, k)])),
            }
        }
        out
    };
    let reads = group(&|l| (l.0, l.1));
    // Link k's value goes to the slot of its place among the reads.
    let mut slot_of = vec![0; links.len()];
    for (n, k) in reads
        .iter()
        .flat_map(|(_, v)| v.iter().map(|x| x.1))
        .enumerate()
    {
        slot_of[k] = n;
    }
    let batch = |(instance, v): (usize, Vec<(u32, usize)>)| Batch {
        instance,
        vrs: v.iter().map(|x| x.0).collect(),
        slots: v.iter().map(|x| slot_of[x.1]).collect(),
    };
    let writes = group(&|l| (l.2, l.3));
    (
        reads.into_iter().map(batch).collect(),
        writes.into_iter().map(batch).collect(),
    )
}

/// The fixed-step Jacobi master over a [`System`].
pub struct Master<'a> {
    names: Vec<String>,
    descriptions: Vec<&'a FmiModelDescription>,
    instances: Vec<Instance<'a>>,
    links: Vec<Link>,
    /// The transfer's reads and writes.
    reads: Vec<Batch>,
    writes: Vec<Batch>,
    /// The connection values of a transfer, in the order of the reads.
    values: Vec<f64>,
    /// The values of one write.
    scratch: Vec<f64>,
    /// Current time, s.
    t: f64,
}

/// The value reference of variable `var` of component `comp` described by `d`.
fn value_reference(d: &FmiModelDescription, comp: &str, var: &str) -> Result<u32, String> {
    d.variable(var)
        .map(|(_, v)| v.value_reference)
        .ok_or_else(|| format!("{comp}: no variable {var}"))
}

/// The status check of one call, with the instance's last log lines on failure. `what` is
/// formatted only then: the master checks every call of every step.
fn checked(
    inst: &Instance<'_>,
    name: &str,
    what: impl std::fmt::Display,
    st: crate::Status,
) -> Result<(), String> {
    st.check().map_err(|e| {
        let logs: Vec<String> = inst
            .logs()
            .iter()
            .rev()
            .take(3)
            .map(|r| r.message.clone())
            .collect();
        format!("{name}: {what} failed: {e} ({})", logs.join(" | "))
    })
}

impl<'a> Master<'a> {
    /// Instantiates every component, sets its parameters of the set `parameter_set`, sets up
    /// the experiment from `start` (no stop time) and initialises, propagating the initial
    /// outputs to the inputs once per component in initialisation mode.
    pub fn new(
        system: &System,
        fmus: &[LoadedFmu<'a>],
        parameter_set: &str,
        start: f64,
    ) -> Result<Master<'a>, String> {
        let descriptions: Vec<(&str, FmiModelDescription)> = fmus
            .iter()
            .map(|f| (f.identifier, f.description.clone()))
            .collect();
        system.check(&descriptions)?;
        if !system.components.iter().any(|c| {
            c.parameter_sets
                .iter()
                .any(|(name, _)| name == parameter_set)
        }) {
            return Err(format!(
                "no component has the parameter set {parameter_set:?}"
            ));
        }
        let mut names = Vec::new();
        let mut descs = Vec::new();
        let mut instances = Vec::new();
        for c in &system.components {
            let f = fmus
                .iter()
                .find(|f| f.identifier == c.identifier)
                .ok_or_else(|| format!("no FMU {}", c.identifier))?;
            let mut inst = Instance::instantiate(
                f.library,
                &c.name,
                &f.description.guid,
                &f.resources,
                false,
                false,
            )
            .map_err(|e| format!("{}: fmi2Instantiate failed: {e}", c.name))?;
            for (name, value) in &system.parameters(c, parameter_set) {
                let vr = value_reference(f.description, &c.name, name)?;
                let st = match value {
                    ParamValue::Real(x) => inst.set_real(&[vr], &[*x]),
                    ParamValue::Integer(i) => inst.set_integer(&[vr], &[*i]),
                };
                checked(&inst, &c.name, format_args!("setting {name}"), st)?;
            }
            let st = inst.setup_experiment(None, start, None);
            checked(&inst, &c.name, "fmi2SetupExperiment", st)?;
            let st = inst.enter_initialization_mode();
            checked(&inst, &c.name, "fmi2EnterInitializationMode", st)?;
            names.push(c.name.clone());
            descs.push(f.description);
            instances.push(inst);
        }
        let index = |n: &str| {
            names
                .iter()
                .position(|m| m == n)
                .ok_or(format!("no component {n}"))
        };
        let vr = |i: usize, var: &str| value_reference(descs[i], &names[i], var);
        let mut links = Vec::new();
        for k in &system.connections {
            let (a, b) = (index(&k.from.0)?, index(&k.to.0)?);
            links.push((a, vr(a, &k.from.1)?, b, vr(b, &k.to.1)?));
        }
        let (reads, writes) = batches(&links);
        let mut master = Master {
            names,
            descriptions: descs,
            instances,
            values: vec![0.0; links.len()],
            scratch: Vec::with_capacity(links.len()),
            links,
            reads,
            writes,
            t: start,
        };
        for _ in 0..master.instances.len() {
            master.transfer()?;
        }
        for (inst, name) in master.instances.iter_mut().zip(&master.names) {
            let st = inst.exit_initialization_mode();
            checked(inst, name, "fmi2ExitInitializationMode", st)?;
        }
        master.transfer()?;
        Ok(master)
    }

    /// Copies every connected output to its input: every read, then every write.
    fn transfer(&mut self) -> Result<(), String> {
        for r in &self.reads {
            let start = r.slots.first().copied().unwrap_or(0);
            let out = &mut self.values[start..start + r.vrs.len()];
            let a = r.instance;
            self.instances[a]
                .get_real_into(&r.vrs, out)
                .check()
                .map_err(|e| format!("{}: fmi2GetReal failed: {e}", self.names[a]))?;
        }
        for w in &self.writes {
            self.scratch.clear();
            self.scratch.extend(w.slots.iter().map(|&k| self.values[k]));
            let b = w.instance;
            let st = self.instances[b].set_real(&w.vrs, &self.scratch);
            checked(&self.instances[b], &self.names[b], "fmi2SetReal", st)?;
        }
        Ok(())
    }

    /// One communication step of `h` s: every instance steps with the inputs it holds, then
    /// every connection transfers.
    pub fn step(&mut self, h: f64) -> Result<(), String> {
        let t = self.t;
        for (inst, name) in self.instances.iter_mut().zip(&self.names) {
            let st = inst.do_step(t, h, true);
            checked(inst, name, format_args!("fmi2DoStep(t = {t}, h = {h})"), st)?;
        }
        self.transfer()?;
        self.t = t + h;
        Ok(())
    }

    /// The time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The Real variable `var` of component `comp`.
    pub fn get(&self, comp: &str, var: &str) -> Result<f64, String> {
        let i = self
            .names
            .iter()
            .position(|n| n == comp)
            .ok_or_else(|| format!("no component {comp}"))?;
        let vr = value_reference(self.descriptions[i], comp, var)?;
        self.instances[i]
            .get_real(&[vr])
            .map(|v| v[0])
            .map_err(|e| format!("{comp}.{var}: fmi2GetReal failed: {e}"))
    }

    /// Sets the Real input `var` of component `comp` (an input no connection drives).
    pub fn set(&mut self, comp: &str, var: &str, value: f64) -> Result<(), String> {
        let i = self
            .names
            .iter()
            .position(|n| n == comp)
            .ok_or_else(|| format!("no component {comp}"))?;
        let vr = value_reference(self.descriptions[i], comp, var)?;
        if self
            .links
            .iter()
            .any(|&(_, _, b, vr_b)| b == i && vr_b == vr)
        {
            return Err(format!("{comp}.{var} is driven by a connection"));
        }
        let st = self.instances[i].set_real(&[vr], &[value]);
        checked(&self.instances[i], comp, format_args!("setting {var}"), st)
    }

    /// Terminates every instance.
    pub fn terminate(&mut self) -> Result<(), String> {
        for (inst, name) in self.instances.iter_mut().zip(&self.names) {
            let st = inst.terminate();
            checked(inst, name, "fmi2Terminate", st)?;
        }
        Ok(())
    }
}
