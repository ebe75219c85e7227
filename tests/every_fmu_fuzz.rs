//! Fuzzing of every FMU of the workspace (the registry, `lunar_rover::for_each_fmu!`), driven by its model description
//! alone: random call sequences (set any Real or Integer variable to any value, including
//! values outside the declared ranges, NaN and infinities; step by any step size; read every
//! variable; get, set, serialise, deserialise and corrupt FMU states; reset) never crash the
//! process, a refused call is logged, and every value returned with fmi2OK is finite. The
//! quarter car's own, deeper properties are in `tests/quarter_car_fuzz.rs`.
//!
//! `PROPTEST_CASES` sets the number of sequences per FMU (default 64), `PROPTEST_RNG_SEED` the
//! seed (default fixed).

mod common;

use common::fmu::workspace_fmu;
use common::model::{Base, Model};
use fmi2_importer::{Instance, Status};
use model_description::schema::Causality;
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError};
use std::cell::Cell;

thread_local! {
    /// Steps accepted, FMU states restored and values set in this thread's property: the
    /// sequences must reach the running states, or the property shows nothing.
    static ACCEPTED: Cell<(usize, usize, usize)> = const { Cell::new((0, 0, 0)) };
}

/// The suite's configuration: the case count and seed from the environment.
fn config() -> ProptestConfig {
    let base = ProptestConfig::default();
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64);
    let rng_seed = if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        RngSeed::Fixed(0x4c52_4d4f_4445_4c53)
    } else {
        base.rng_seed
    };
    ProptestConfig {
        cases,
        rng_seed,
        failure_persistence: None,
        ..base
    }
}

/// One call of a sequence.
#[derive(Clone, Debug)]
enum Op {
    /// fmi2SetReal of the Real variable picked by the index, to the value.
    SetReal(usize, f64),
    /// fmi2SetInteger of the Integer (or Enumeration) variable picked by the index.
    SetInteger(usize, i32),
    /// fmi2DoStep of this size from the current time.
    Step(f64),
    /// fmi2GetReal of every Real variable.
    GetAll,
    /// fmi2GetFMUstate, then later fmi2SetFMUstate of it.
    SaveRestore,
    /// Serialise the current state, flip the byte at the index (modulo the length) by the
    /// mask, deserialise it and set it if accepted.
    Corrupt(usize, u8),
    /// fmi2Reset and a new initialisation.
    Reset,
    /// fmi2Reset, fmi2SetReal of the picked variable before initialisation (parameters can
    /// be set only then), and a new initialisation (which the value may make fail).
    Restart(usize, f64),
}

/// A Real value: mostly moderate, sometimes extreme or not finite.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -2.0f64..2.0,
        4 => -1e4f64..1e4,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1e300),
        1 => Just(0.0),
    ]
}

/// A call.
fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        6 => (any::<usize>(), real()).prop_map(|(i, v)| Op::SetReal(i, v)),
        2 => (any::<usize>(), -3i32..12).prop_map(|(i, v)| Op::SetInteger(i, v)),
        6 => prop_oneof![
            4 => 1e-4f64..2e-2,
            1 => Just(0.0),
            1 => Just(-1e-3),
            1 => Just(f64::NAN),
            1 => 1.0f64..3.0,
        ]
        .prop_map(Op::Step),
        3 => Just(Op::GetAll),
        1 => Just(Op::SaveRestore),
        1 => (any::<usize>(), 1u8..=255).prop_map(|(i, m)| Op::Corrupt(i, m)),
        1 => Just(Op::Reset),
        2 => (any::<usize>(), real()).prop_map(|(i, v)| Op::Restart(i, v)),
    ]
}

/// A sequence driver over one FMU.
struct Driver {
    inst: Instance<'static>,
    model: &'static Model,
    t: f64,
    running: bool,
}

/// The statuses a call may return (never fmi2Fatal, never a crash).
fn allowed(s: Status, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        matches!(
            s,
            Status::Ok | Status::Warning | Status::Discard | Status::Error
        ),
        "{what}: {s:?}"
    );
    Ok(())
}

impl Driver {
    fn start(id: &str) -> Driver {
        let fmu = workspace_fmu(id);
        let mut d = Driver {
            inst: fmu.instantiate("fuzz"),
            model: &fmu.model,
            t: 0.0,
            running: false,
        };
        d.initialize();
        d
    }

    /// Set up and initialise from time 0 (a refusal, after bad parameters, leaves it not
    /// running: the sequence goes on with calls that must then be refused).
    fn initialize(&mut self) {
        self.t = 0.0;
        let ok = self.inst.setup_experiment(None, 0.0, None) == Status::Ok
            && self.inst.enter_initialization_mode() == Status::Ok
            && self.inst.exit_initialization_mode() == Status::Ok;
        self.running = ok;
    }

    fn pick(&self, base: Base, i: usize) -> Option<u32> {
        let vars = self.model.filter(|v| v.base == base);
        (!vars.is_empty()).then(|| vars[i % vars.len()].vr)
    }

    fn get_all(&mut self) -> Result<(), TestCaseError> {
        let vars = self.model.filter(|v| v.base == Base::Real);
        for v in vars {
            match self.inst.get_real(&[v.vr]) {
                Ok(x) => prop_assert!(x[0].is_finite(), "{} = {} with fmi2OK", v.name, x[0]),
                Err(s) => allowed(s, &format!("fmi2GetReal({})", v.name))?,
            }
        }
        Ok(())
    }

    fn run(&mut self, op: &Op) -> Result<(), TestCaseError> {
        match op {
            Op::SetReal(i, x) => {
                if let Some(vr) = self.pick(Base::Real, *i) {
                    let s = self.inst.set_real(&[vr], &[*x]);
                    allowed(s, "fmi2SetReal")?;
                    if !x.is_finite() {
                        prop_assert_ne!(s, Status::Ok, "a non-finite value accepted");
                    }
                    if s == Status::Ok {
                        ACCEPTED.with(|a| a.set((a.get().0, a.get().1, a.get().2 + 1)));
                    }
                    self.recover(s)?;
                }
            }
            Op::SetInteger(i, x) => {
                if let Some(vr) = self.pick(Base::Integer, *i) {
                    let s = self.inst.set_integer(&[vr], &[*x]);
                    allowed(s, "fmi2SetInteger")?;
                    self.recover(s)?;
                }
            }
            Op::Step(h) => {
                let s = self.inst.do_step(self.t, *h, true);
                allowed(s, "fmi2DoStep")?;
                if s == Status::Ok {
                    prop_assert!(
                        self.running && h.is_finite() && *h > 0.0,
                        "step {h} accepted"
                    );
                    self.t += h;
                    ACCEPTED.with(|a| a.set((a.get().0 + 1, a.get().1, a.get().2)));
                }
                self.recover(s)?;
            }
            Op::GetAll => self.get_all()?,
            Op::SaveRestore => {
                if let Ok(mut state) = self.inst.get_fmu_state() {
                    let s = self.inst.set_fmu_state(&state);
                    allowed(s, "fmi2SetFMUstate")?;
                    if s == Status::Ok {
                        ACCEPTED.with(|a| a.set((a.get().0, a.get().1 + 1, a.get().2)));
                    }
                    allowed(
                        self.inst.update_fmu_state(&mut state),
                        "fmi2GetFMUstate again",
                    )?;
                    allowed(self.inst.free_fmu_state(state), "fmi2FreeFMUstate")?;
                }
            }
            Op::Corrupt(at, mask) => {
                if let Ok(state) = self.inst.get_fmu_state() {
                    if let Ok(mut bytes) = self.inst.serialize_fmu_state(&state) {
                        let n = bytes.len();
                        bytes[at % n] ^= mask;
                        if let Ok(bad) = self.inst.deserialize_fmu_state(&bytes) {
                            // Accepted: it must be a usable state (the checksum covers every
                            // byte, so this is rare).
                            let s = self.inst.set_fmu_state(&bad);
                            allowed(s, "fmi2SetFMUstate of a corrupted state")?;
                            allowed(self.inst.free_fmu_state(bad), "fmi2FreeFMUstate")?;
                            self.get_all()?;
                        }
                    }
                    allowed(self.inst.free_fmu_state(state), "fmi2FreeFMUstate")?;
                }
            }
            Op::Reset => self.reset()?,
            Op::Restart(i, x) => {
                allowed(self.inst.reset(), "fmi2Reset")?;
                if let Some(vr) = self.pick(Base::Real, *i) {
                    let s = self.inst.set_real(&[vr], &[*x]);
                    allowed(s, "fmi2SetReal before initialisation")?;
                    if s == Status::Ok {
                        ACCEPTED.with(|a| a.set((a.get().0, a.get().1, a.get().2 + 1)));
                    } else if s == Status::Error {
                        allowed(self.inst.reset(), "fmi2Reset")?;
                    }
                }
                self.initialize();
                if !self.running {
                    // A refused initialisation leaves the instance in Error.
                    self.reset()?;
                }
            }
        }
        Ok(())
    }

    /// After fmi2Error the instance is in its error state, which only fmi2Reset (or freeing
    /// it) leaves: a master resets, and so does the sequence.
    fn recover(&mut self, s: Status) -> Result<(), TestCaseError> {
        if s == Status::Error {
            self.reset()?;
        }
        Ok(())
    }

    fn reset(&mut self) -> Result<(), TestCaseError> {
        allowed(self.inst.reset(), "fmi2Reset")?;
        self.initialize();
        Ok(())
    }
}

/// Runs the property over the FMU `id`.
fn fuzz(id: &'static str) {
    let model = &workspace_fmu(id).model;
    // Every FMU of the workspace has FMU states, which the sequences use.
    assert!(
        model.md.co_simulation.is_some(),
        "{id} declares no Co-Simulation"
    );
    assert!(
        model.vars.iter().any(|v| v.causality == Causality::Output),
        "{id} has no output"
    );
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let result = runner.run(&proptest::collection::vec(op(), 1..60), |ops| {
        let mut d = Driver::start(id);
        for op in &ops {
            d.run(op)?;
        }
        d.get_all()?;
        allowed(d.inst.terminate(), "fmi2Terminate")?;
        Ok(())
    });
    if let Err(e) = result {
        panic!("{id}: {e}");
    }
    let (steps, restored, set) = ACCEPTED.with(Cell::get);
    eprintln!("{id}: {steps} steps accepted, {restored} FMU states restored, {set} Reals set");
    assert!(
        steps > 0 && restored > 0 && set > 0,
        "{id}: {steps} steps, {restored} states restored, {set} Reals set"
    );
}

/// One property per FMU of the list, so that a failure names the FMU.
macro_rules! fuzz_suites {
    ($($module:ident: $id:literal),* $(,)?) => {$(
        #[test]
        fn $module() {
            fuzz($id);
        }
    )*};
}

lunar_rover::for_each_fmu!(fuzz_suites);
