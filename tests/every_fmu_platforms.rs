//! The same numbers on Linux and Windows: every registered FMU's DefaultExperiment (the corner
//! and the chassis driven through their inputs) and 60 s of each of the quarter car's contact models,
//! recorded bit for bit, and FMU states that one platform's binary saves and the other's
//! restores.
//!
//! Each run writes, under `<dir>/<platform>/` (`linux64` or `win64`, the binary this test loads;
//! `<dir>` is `LUNAR_PLATFORM_DIR` or a folder of this test binary):
//! - `records.txt`: per case and per Real output (and calculated parameter), an FNV-1a hash of
//!   its bits at every communication point and its last value, one line each, so that a
//!   difference names the case and the output;
//! - `<id>.state`: the FMU state of each DefaultExperiment, serialised at its middle.
//!
//! Then it compares with the other platform's folder when it is there: the records line by
//! line, and each of the other platform's states, restored into this platform's binary, must
//! continue to the stop time with the outputs of this platform's own second half, bit for bit.
//! `tests/win64/run.sh` runs this test on Linux, under Wine, and on Linux again with
//! `LUNAR_PLATFORM_REQUIRE_OTHER=1` (the other platform's files must then exist). Alone (`cargo
//! test`), it restores each state into a fresh instance of the same binary.

mod common;

use common::fmu::{PLATFORM, WORKSPACE_FMUS, WorkspaceFmu, workspace_fmu};
use common::model::{Base, Var};
use fmi2_importer::{Instance, Status};
use lunar_rover::model_description::MODEL_IDENTIFIER;
use model_description::schema::Causality;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The folder of both platforms' files.
fn dir() -> PathBuf {
    std::env::var_os("LUNAR_PLATFORM_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("platforms"),
        PathBuf::from,
    )
}

/// The platform whose files this run compares with.
const OTHER: &str = if cfg!(windows) { "linux64" } else { "win64" };

/// A deterministic input signal: (name, amplitude, angular frequency rad/s, phase rad), added to
/// the input's start value. The functions are `lunar_rover::math`'s, the same bits everywhere.
type Signal = (&'static str, f64, f64, f64);

/// One recorded run.
struct Case {
    /// Its name in the records.
    name: String,
    /// The FMU.
    id: &'static str,
    /// Parameters set before initialisation: (name, item of an enumeration).
    enums: Vec<(&'static str, &'static str)>,
    /// Inputs driven at every communication point.
    signals: &'static [Signal],
    /// Stop time, s (None: the DefaultExperiment's).
    stop: Option<f64>,
    /// Whether the state is saved at the middle (the DefaultExperiment of each FMU).
    saves_state: bool,
}

const CORNER_SIGNALS: &[Signal] = &[
    ("z_a", 0.01, 7.0, 0.0),
    ("v_a", 0.07, 7.0, std::f64::consts::FRAC_PI_2),
];
const CHASSIS_SIGNALS: &[Signal] = &[
    ("F_FL", 300.0, 5.0, 0.0),
    ("F_FR", 200.0, 3.0, 1.0),
    ("F_RL", 250.0, 4.0, 2.0),
    ("F_RR", 150.0, 6.0, 0.5),
];

/// The signals that drive FMU `id`'s inputs in its DefaultExperiment (none: their start values).
fn signals_of(id: &str) -> &'static [Signal] {
    match id {
        "LunarRoverCorner" => CORNER_SIGNALS,
        "LunarRoverChassis" => CHASSIS_SIGNALS,
        _ => &[],
    }
}

/// The DefaultExperiment of every registered FMU (`WORKSPACE_FMUS`), then the quarter car's
/// contact models over 60 s.
fn cases() -> Vec<Case> {
    let mut out: Vec<Case> = WORKSPACE_FMUS
        .iter()
        .map(|&id| Case {
            name: format!("{id}/default"),
            id,
            enums: Vec::new(),
            signals: signals_of(id),
            stop: None,
            saves_state: true,
        })
        .collect();
    for model in ["rigid", "soil", "soil_hysteretic"] {
        out.push(Case {
            name: format!("{MODEL_IDENTIFIER}/{model}-60s"),
            id: MODEL_IDENTIFIER,
            enums: vec![("contact_model", model)],
            signals: &[],
            stop: Some(60.0),
            saves_state: false,
        });
    }
    out
}

/// The Real outputs and calculated parameters of `fmu`, by name.
fn recorded(fmu: &WorkspaceFmu) -> Vec<&Var> {
    let mut vars = fmu.model.filter(|v| {
        v.base == Base::Real
            && matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
    });
    vars.sort_by(|a, b| a.name.cmp(&b.name));
    vars
}

fn fnv(h: u64, x: f64) -> u64 {
    x.to_bits().to_le_bytes().iter().fold(h, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

const FNV_START: u64 = 0xcbf2_9ce4_8422_2325;

/// Hashes of each recorded output over a span of communication points, and the last values.
struct Span {
    hashes: Vec<u64>,
    last: Vec<f64>,
}

impl Span {
    fn new(n: usize) -> Span {
        Span {
            hashes: vec![FNV_START; n],
            last: vec![0.0; n],
        }
    }

    fn push(&mut self, row: &[f64]) {
        for (i, x) in row.iter().enumerate() {
            self.hashes[i] = fnv(self.hashes[i], *x);
            self.last[i] = *x;
        }
    }

    fn lines(&self, case: &str, vars: &[&Var]) -> Vec<String> {
        vars.iter()
            .enumerate()
            .map(|(i, v)| {
                format!(
                    "{case} {} {:016x} {:016x}",
                    v.name,
                    self.hashes[i],
                    self.last[i].to_bits()
                )
            })
            .collect()
    }
}

/// An instance of `c`'s FMU set up and initialised at the DefaultExperiment's start.
fn initialized(c: &Case, fmu: &'static WorkspaceFmu, name: &str) -> Instance<'static> {
    let mut inst = fmu.instantiate(name);
    let (start, _, _, tol) = fmu.model.default_experiment();
    for (var, item) in &c.enums {
        let v = fmu.model.var(var);
        let value = common::run::enum_value_of(&fmu.model, var, item);
        assert_eq!(
            inst.set_integer(&[v.vr], &[value]),
            Status::Ok,
            "{}: set {var}",
            c.name
        );
    }
    assert_eq!(inst.setup_experiment(Some(tol), start, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

/// Sets `c`'s inputs for the step from `t`.
fn drive(c: &Case, fmu: &WorkspaceFmu, inst: &mut Instance<'_>, t: f64) {
    for (name, amplitude, omega, phase) in c.signals {
        let v = fmu.model.var(name);
        let value =
            v.start_f64().unwrap_or(0.0) + amplitude * lunar_rover::math::sin(omega * t + phase);
        assert_eq!(
            inst.set_real(&[v.vr], &[value]),
            Status::Ok,
            "{}: set {name}",
            c.name
        );
    }
}

fn read(c: &Case, inst: &Instance<'_>, vrs: &[u32], t: f64) -> Vec<f64> {
    inst.get_real(vrs)
        .unwrap_or_else(|s| panic!("{}: fmi2GetReal at {t} s: {s}", c.name))
}

/// What a run leaves: the record lines of the whole run and of its second half, and the state
/// saved at the middle, serialised.
struct Run {
    lines: Vec<String>,
    second_half: Vec<String>,
    state: Option<Vec<u8>>,
}

/// Steps `inst` over communication points `k0..n` (step `h` from `start`), handing each row of
/// outputs to `record`.
#[allow(clippy::too_many_arguments)]
fn steps(
    c: &Case,
    fmu: &WorkspaceFmu,
    inst: &mut Instance<'_>,
    vrs: &[u32],
    (start, h): (f64, f64),
    (k0, n): (usize, usize),
    mut record: impl FnMut(&[f64]),
) {
    for k in k0..n {
        let t = start + k as f64 * h;
        drive(c, fmu, inst, t);
        assert_eq!(
            inst.do_step(t, h, true),
            Status::Ok,
            "{}: fmi2DoStep at {t} s",
            c.name
        );
        record(&read(c, inst, vrs, t + h));
    }
}

/// The communication grid of `c`: (start, step, number of steps).
fn grid(c: &Case, fmu: &WorkspaceFmu) -> (f64, f64, usize) {
    let (start, stop, h, _) = fmu.model.default_experiment();
    let stop = c.stop.unwrap_or(stop);
    (start, h, ((stop - start) / h).round() as usize)
}

fn run(c: &Case) -> Run {
    let fmu = workspace_fmu(c.id);
    let vars = recorded(fmu);
    let vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
    let (start, h, n) = grid(c, fmu);
    let middle = n / 2;
    let mut inst = initialized(c, fmu, "platforms");
    let mut whole = Span::new(vars.len());
    let mut second = Span::new(vars.len());
    whole.push(&read(c, &inst, &vrs, start));
    steps(c, fmu, &mut inst, &vrs, (start, h), (0, middle), |row| {
        whole.push(row)
    });
    let state = c.saves_state.then(|| {
        let s = inst.get_fmu_state().expect("fmi2GetFMUstate");
        let bytes = inst.serialize_fmu_state(&s).expect("fmi2SerializeFMUstate");
        assert_eq!(inst.free_fmu_state(s), Status::Ok);
        bytes
    });
    steps(c, fmu, &mut inst, &vrs, (start, h), (middle, n), |row| {
        whole.push(row);
        second.push(row);
    });
    Run {
        lines: whole.lines(&c.name, &vars),
        second_half: second.lines(&format!("{}/second-half", c.name), &vars),
        state,
    }
}

/// The record lines of `c`'s second half, run from a state serialised by some binary of the FMU
/// and restored into a fresh instance of this one.
fn continue_from(c: &Case, bytes: &[u8], label: &str) -> Vec<String> {
    let fmu = workspace_fmu(c.id);
    let vars = recorded(fmu);
    let vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
    let (start, h, n) = grid(c, fmu);
    let mut inst = initialized(c, fmu, "platforms_restored");
    let s = inst.deserialize_fmu_state(bytes).unwrap_or_else(|e| {
        panic!(
            "{}: fmi2DeSerializeFMUstate of the {label} state: {e}",
            c.name
        )
    });
    assert_eq!(
        inst.set_fmu_state(&s),
        Status::Ok,
        "{}: fmi2SetFMUstate",
        c.name
    );
    assert_eq!(inst.free_fmu_state(s), Status::Ok);
    let mut second = Span::new(vars.len());
    steps(c, fmu, &mut inst, &vrs, (start, h), (n / 2, n), |row| {
        second.push(row)
    });
    second.lines(&format!("{}/second-half", c.name), &vars)
}

/// The first line where `a` and `b` differ, or a difference in their lengths.
fn first_difference(a: &[String], b: &[String]) -> Option<String> {
    if let Some((x, y)) = a.iter().zip(b).find(|(x, y)| x != y) {
        return Some(format!("{x}\n   against {y}"));
    }
    (a.len() != b.len()).then(|| format!("{} lines against {}", a.len(), b.len()))
}

fn state_file(platform: &str, id: &str) -> PathBuf {
    dir().join(platform).join(format!("{id}.state"))
}

#[test]
fn runs_and_states_are_the_same_on_linux_and_windows() {
    let own = dir().join(PLATFORM);
    std::fs::create_dir_all(&own).unwrap_or_else(|e| panic!("{}: {e}", own.display()));
    let cases = cases();
    let mut records = Vec::new();
    let mut second_halves = BTreeMap::new();
    for c in &cases {
        let r = run(c);
        records.extend(r.lines);
        if let Some(bytes) = r.state {
            std::fs::write(state_file(PLATFORM, c.id), &bytes).expect("write the state");
            // The state restored into a fresh instance of the same binary continues identically.
            let again = continue_from(c, &bytes, PLATFORM);
            if let Some(d) = first_difference(&r.second_half, &again) {
                panic!(
                    "{}: continued from its own state on {PLATFORM}: {d}",
                    c.name
                );
            }
            second_halves.insert(c.id, r.second_half);
        }
    }
    let text = records.join("\n") + "\n";
    std::fs::write(own.join("records.txt"), &text).expect("write the records");
    println!(
        "{PLATFORM}: {} record lines of {} cases in {}",
        records.len(),
        cases.len(),
        own.display()
    );

    let other = dir().join(OTHER);
    let required = std::env::var("LUNAR_PLATFORM_REQUIRE_OTHER").as_deref() == Ok("1");
    let other_records = other.join("records.txt");
    if !other_records.is_file() {
        assert!(!required, "{} is missing", other_records.display());
        println!(
            "no {} yet: nothing to compare with",
            other_records.display()
        );
        return;
    }
    let theirs: Vec<String> = std::fs::read_to_string(&other_records)
        .expect("read the other records")
        .lines()
        .map(String::from)
        .collect();
    if let Some(d) = first_difference(&records, &theirs) {
        panic!(
            "{PLATFORM} against {OTHER} ({}):\n  {d}",
            other_records.display()
        );
    }
    for c in cases.iter().filter(|c| c.saves_state) {
        let path = state_file(OTHER, c.id);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let restored = continue_from(c, &bytes, OTHER);
        if let Some(d) = first_difference(&second_halves[c.id], &restored) {
            panic!("{}: the {OTHER} state restored on {PLATFORM}: {d}", c.name);
        }
    }
    println!(
        "{PLATFORM}: the same {} record lines as {OTHER}; its {} states restore and continue bit for bit",
        records.len(),
        second_halves.len()
    );
}
