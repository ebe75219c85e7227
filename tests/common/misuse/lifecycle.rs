//! Case builders of the lifecycle, from the model description alone: steps
//! ([`do_step_cases`]), debug logging ([`debug_logging_cases`]), instantiation
//! ([`instantiate_cases`], [`null_logger_survived`]), FMU states ([`serialization_cases`],
//! [`allowed_everywhere_cases`], [`foreign_state_pointers_refused`]).

use std::ffi::{c_char, c_void};

use super::*;
use crate::common::fmu::{FMU_DIR_ENV, WORKSPACE_FMUS, workspace_fmu};
use fmi2::{FMI2_COSIMULATION, FMI2_MODEL_EXCHANGE, fmi2FMUstate};
use fmi2_importer::Fmi2Functions;

/// fmi2DoStep with bad step sizes and communication points (at t = T_SC), and past a stop
/// time; after each refusal the instance steps on (nothing here depends on the model).
pub fn do_step_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let bad: &[(f64, f64, &str)] = &[
        (T_SC, 0.0, "h = 0"),
        (T_SC, -1e-3, "h < 0"),
        (T_SC, f64::NAN, "h = NaN"),
        (T_SC, f64::INFINITY, "h = inf"),
        (T_SC, f64::NEG_INFINITY, "h = -inf"),
        (f64::NAN, STEP, "tc = NaN"),
        (f64::INFINITY, STEP, "tc = inf"),
        (0.5, STEP, "tc ahead of the FMU's time"),
        (2e-3, STEP, "tc one step ahead"),
        (5e-4, STEP, "tc behind the FMU's time"),
        (0.0, STEP, "tc = the previous communication point"),
    ];
    for &(tc, h, what) in bad {
        let offending = if tc == T_SC { h } else { tc };
        cases.push(inst_case(
            "do_step",
            "fmi2DoStep",
            St::StepComplete,
            format!("tc = {tc}, h = {h} ({what})"),
            Status::Error,
            vec![value(offending)],
            cont(),
            Box::new(move |i: &mut Inst| ("fmi2DoStep", i.do_step(tc, h, true))),
        ));
    }
    // Past a defined stop time: steps accumulated like a master (t += h) reach it, one more is
    // refused (also a step straddling it).
    for (stop, steps, what) in [
        (0.01, 10, "after reaching stopTime"),
        (0.0105, 10, "straddling stopTime"),
    ] {
        cases.push(inst_case(
            "do_step",
            "fmi2DoStep",
            St::Instantiated,
            format!("stopTime = {stop}, a step {what}"),
            Status::Error,
            vec![value(stop)],
            After::Terminate,
            Box::new(move |i: &mut Inst| {
                let s = i.setup_experiment(Some(1e-4), 0.0, Some(stop));
                if s != Status::Ok {
                    return ("fmi2SetupExperiment", s);
                }
                let s = i.enter_initialization_mode();
                if s != Status::Ok {
                    return ("fmi2EnterInitializationMode", s);
                }
                let s = i.exit_initialization_mode();
                if s != Status::Ok {
                    return ("fmi2ExitInitializationMode", s);
                }
                let mut t = 0.0;
                for _ in 0..steps {
                    let s = i.do_step(t, STEP, true);
                    if s != Status::Ok {
                        // Reported as fmi2SetupExperiment so that the table flags it clearly.
                        return ("fmi2SetupExperiment", s);
                    }
                    t += STEP;
                }
                ("fmi2DoStep", i.do_step(t, STEP, true))
            }),
        ));
    }
    cases
}

/// Unknown categories (alone and after a declared one) refused naming them, and the accepted
/// forms of fmi2SetDebugLogging: the first declared category, none (all), off, every declared
/// category.
pub fn debug_logging_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let declared: Vec<&'static str> = fmu
        .model
        .md
        .log_categories
        .as_ref()
        .map(|c| c.categories.iter().map(|c| c.name.as_str()).collect())
        .unwrap_or_default();
    let first = *declared
        .first()
        .unwrap_or_else(|| panic!("{}: no <LogCategories>", fmu.id));
    let mut cases = Vec::new();
    for s in [St::Instantiated, St::StepComplete] {
        cases.push(inst_case(
            "debug_logging",
            "fmi2SetDebugLogging",
            s,
            "on, [\"logNoSuchCategory\"]",
            Status::Error,
            vec![text("logNoSuchCategory")],
            cont(),
            Box::new(|i: &mut Inst| {
                (
                    "fmi2SetDebugLogging",
                    i.set_debug_logging(true, &["logNoSuchCategory"]),
                )
            }),
        ));
        cases.push(inst_case(
            "debug_logging",
            "fmi2SetDebugLogging",
            s,
            format!("on, [{first:?}, \"logBogus\"]"),
            Status::Error,
            vec![text("logBogus")],
            cont(),
            Box::new(move |i: &mut Inst| {
                (
                    "fmi2SetDebugLogging",
                    i.set_debug_logging(true, &[first, "logBogus"]),
                )
            }),
        ));
        for (on, cats) in [
            (true, vec![first]),
            (true, vec![]),
            (false, vec![]),
            (true, declared.clone()),
        ] {
            cases.push(inst_case(
                "debug_logging",
                "fmi2SetDebugLogging",
                s,
                format!("{on}, {cats:?} (allowed)"),
                Status::Ok,
                vec![],
                cont(),
                Box::new(move |i: &mut Inst| {
                    ("fmi2SetDebugLogging", i.set_debug_logging(on, &cats))
                }),
            ));
        }
    }
    cases
}

/// fmi2Instantiate with bad arguments (a wrong, NULL or empty GUID, a NULL or empty name, an
/// unknown fmuType, Model Exchange where the model description does not declare it, NULL
/// callbacks, malformed resource URIs), and the resource URI forms that must be accepted.
pub fn instantiate_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let g = fmu.guid().to_string();
    let dir = fmu.dir.display().to_string();
    let uri = fmu.resource_uri();
    let wrong_guid = "{01234567-89ab-cdef-0123-456789abcdef}";
    let spaced = fmu.dir.join("res with space");
    std::fs::create_dir_all(&spaced).expect("create a directory with a space");
    let case = |args: &str, expect: Status, log: Vec<Group>, a: InstArgs| Case {
        category: "instantiate",
        funcs: vec!["fmi2Instantiate"],
        args: args.to_string(),
        expect,
        log,
        kind: Kind::Instantiate(a),
    };
    let cs = FMI2_COSIMULATION;
    let cap = Callbacks::Capture;
    let mut cases = vec![
        case(
            "wrong GUID",
            Status::Error,
            vec![text("guid"), text(wrong_guid)],
            inst_args(Some("i"), cs, Some(wrong_guid), Some(uri.clone()), cap),
        ),
        case(
            "GUID = NULL",
            Status::Error,
            vec![text("guid")],
            inst_args(Some("i"), cs, None, Some(uri.clone()), cap),
        ),
        case(
            "GUID = \"\"",
            Status::Error,
            vec![text("guid")],
            inst_args(Some("i"), cs, Some(""), Some(uri.clone()), cap),
        ),
        case(
            "instanceName = \"\"",
            Status::Error,
            vec![vec![
                M::Text("instanceName".into()),
                M::Text("instance name".into()),
            ]],
            inst_args(Some(""), cs, Some(&g), Some(uri.clone()), cap),
        ),
        case(
            "instanceName = NULL",
            Status::Error,
            vec![vec![
                M::Text("instanceName".into()),
                M::Text("instance name".into()),
            ]],
            inst_args(None, cs, Some(&g), Some(uri.clone()), cap),
        ),
        case(
            "fmuType = 7 (no such type)",
            Status::Error,
            vec![
                vec![M::Text("fmuType".into()), M::Text("type".into())],
                text("7"),
            ],
            inst_args(Some("i"), 7, Some(&g), Some(uri.clone()), cap),
        ),
        case(
            "functions = NULL",
            Status::Error,
            vec![],
            inst_args(
                Some("i"),
                cs,
                Some(&g),
                Some(uri.clone()),
                Callbacks::NullPointer,
            ),
        ),
    ];
    if fmu.model.md.model_exchange.is_none() {
        cases.push(case(
            "fmuType = fmi2ModelExchange (not declared)",
            Status::Error,
            vec![text("ModelExchange")],
            inst_args(
                Some("i"),
                FMI2_MODEL_EXCHANGE,
                Some(&g),
                Some(uri.clone()),
                cap,
            ),
        ));
    }
    for bad in [
        "resources",
        "http://example.com/resources/",
        "file:relative/resources",
        "ftp:///tmp/resources",
    ] {
        cases.push(case(
            &format!("fmuResourceLocation = {bad:?}"),
            Status::Error,
            vec![vec![M::Text(bad.into()), M::Text("resource".into())]],
            inst_args(Some("i"), cs, Some(&g), Some(bad.to_string()), cap),
        ));
    }
    let accepted = [
        format!("file://{dir}/resources"),
        format!("file://{dir}/resources/"),
        format!("file:{dir}/resources"),
        format!("file://localhost{dir}/resources/"),
        format!("file://{dir}/res%20with%20space/"),
        format!("file:{dir}/res%20with%20space"),
        "file:///nonexistent/lunar_rover/resources/".to_string(),
    ];
    for good in accepted {
        cases.push(case(
            &format!("fmuResourceLocation = {good:?} (accepted)"),
            Status::Ok,
            vec![],
            inst_args(Some("i"), cs, Some(&g), Some(good), cap),
        ));
    }
    // A NULL logger must not crash the FMU (it may refuse or run silently): checked by
    // `null_logger_survived`.
    cases
}

/// Truncated, corrupted and foreign buffers to fmi2DeSerializeFMUstate, and a too small buffer
/// to fmi2SerializeFMUstate.
pub fn serialization_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let f = fmu.library.functions();
    // A sample state, to know its size and where (if anywhere) the GUID sits.
    let sample = sample_state(fmu);
    assert!(
        sample.len() > 16,
        "serialized state of {} bytes",
        sample.len()
    );
    let guid_at = {
        let g = fmu.guid().as_bytes();
        sample.windows(g.len()).position(|w| w == g)
    };
    let mut mutations: Vec<(String, Mutate)> = vec![
        ("empty buffer (size 0)".into(), Box::new(|_| Vec::new())),
        ("1 byte".into(), Box::new(|b| b[..1].to_vec())),
        ("8 bytes".into(), Box::new(|b| b[..8].to_vec())),
        ("first half".into(), Box::new(|b| b[..b.len() / 2].to_vec())),
        (
            "last byte missing".into(),
            Box::new(|b| b[..b.len() - 1].to_vec()),
        ),
        ("magic byte 0 flipped".into(), Box::new(|b| flip(b, 0))),
        ("all zeros".into(), Box::new(|b| vec![0; b.len()])),
        ("all 0xFF".into(), Box::new(|b| vec![0xFF; b.len()])),
        (
            "text".into(),
            Box::new(|_| b"this is not a serialized state of any FMU".to_vec()),
        ),
        (
            "shifted by one byte".into(),
            Box::new(|b| [&b[1..], &[0u8][..]].concat()),
        ),
    ];
    if let Some(at) = guid_at {
        // Another model's state: same layout, different GUID.
        mutations.push(("GUID changed".into(), Box::new(move |b| flip(b, at + 2))));
    }
    let mut cases = Vec::new();
    for (what, mutate) in mutations {
        cases.push(refused_buffer(f, what, mutate(&sample).len(), mutate));
    }
    cases.push(inst_case(
        "deserialize",
        "fmi2SerializeFMUstate",
        St::StepComplete,
        "size one byte smaller than fmi2SerializedFMUstateSize",
        Status::Error,
        vec![],
        cont(),
        Box::new(move |i: &mut Inst| {
            let st = match i.get_fmu_state() {
                Ok(st) => st,
                Err(s) => return ("fmi2GetFMUstate", s),
            };
            let n = match i.serialized_fmu_state_size(&st) {
                Ok(n) => n,
                Err(s) => return ("fmi2SerializedFMUstateSize", s),
            };
            let mut buf = vec![0 as c_char; n];
            // SAFETY: buf has n >= n - 1 bytes.
            let s =
                st_of(unsafe { (f.fmi2SerializeFMUstate)(i.raw(), st.0, buf.as_mut_ptr(), n - 1) });
            let _ = i.free_fmu_state(st);
            ("fmi2SerializeFMUstate", s)
        }),
    ));
    cases
}

/// A mutation of a good serialized state into a bad one.
pub type Mutate = Box<dyn Fn(&[u8]) -> Vec<u8>>;

/// fmi2DeSerializeFMUstate of `mutate` applied to a state serialized just before, in
/// stepComplete: refused with a line that gives the buffer's `size` (the offending value), and
/// the instance steps on.
pub fn refused_buffer(
    f: &'static Fmi2Functions,
    what: String,
    size: usize,
    mutate: Mutate,
) -> Case {
    inst_case(
        "deserialize",
        "fmi2DeSerializeFMUstate",
        St::StepComplete,
        format!("{what}, {size} bytes"),
        Status::Error,
        vec![text(&size.to_string())],
        cont(),
        Box::new(move |i: &mut Inst| {
            let good = match i.get_fmu_state().and_then(|st| {
                let b = i.serialize_fmu_state(&st);
                let _ = i.free_fmu_state(st);
                b
            }) {
                Ok(b) => b,
                Err(s) => return ("fmi2SerializeFMUstate", s),
            };
            let bad = mutate(&good);
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: bad has bad.len() bytes (a dangling-but-aligned pointer for 0).
            let s = st_of(unsafe {
                (f.fmi2DeSerializeFMUstate)(
                    i.raw(),
                    bad.as_ptr() as *const c_char,
                    bad.len(),
                    &mut st,
                )
            });
            if !st.is_null() {
                // SAFETY: a state the FMU returned, freed once.
                let _ = unsafe { (f.fmi2FreeFMUstate)(i.raw(), &mut st) };
            }
            ("fmi2DeSerializeFMUstate", s)
        }),
    )
}

/// A state serialized by an instance of `fmu` in stepComplete.
pub fn sample_state(fmu: &'static WorkspaceFmu) -> Vec<u8> {
    let mut inst = bring(fmu, St::StepComplete).expect("prepare a sample state");
    let st = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = inst.serialize_fmu_state(&st).expect("serialize");
    let _ = inst.free_fmu_state(st);
    bytes
}

/// Functions allowed in every reachable state (fmi2Reset, the FMU-state functions) must not be
/// refused: positive controls of the state machine.
pub fn allowed_everywhere_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let co_simulation = fmu.model.md.co_simulation.as_ref().expect("<CoSimulation>");
    assert!(
        co_simulation.can_get_and_set_fmu_state() && co_simulation.can_serialize_fmu_state(),
        "{}: canGetAndSetFMUstate and canSerializeFMUstate are expected (the generic layer provides both)",
        fmu.id
    );
    let mut cases = Vec::new();
    for s in CS_STATES {
        cases.push(inst_case(
            "allowed_everywhere",
            "fmi2Reset",
            s,
            "(allowed)",
            Status::Ok,
            vec![],
            After::ContinueFrom(St::Instantiated),
            Box::new(|i: &mut Inst| ("fmi2Reset", i.reset())),
        ));
        cases.push(inst_case(
            "allowed_everywhere",
            "fmi2SetFMUstate",
            s,
            "fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate (allowed)",
            Status::Ok,
            vec![],
            cont(),
            Box::new(|i: &mut Inst| {
                let st = match i.get_fmu_state() {
                    Ok(st) => st,
                    Err(e) => return ("fmi2GetFMUstate", e),
                };
                let set = i.set_fmu_state(&st);
                let freed = i.free_fmu_state(st);
                if set == Status::Ok && freed != Status::Ok {
                    return ("fmi2FreeFMUstate", freed);
                }
                ("fmi2SetFMUstate", set)
            }),
        ));
        cases.push(inst_case(
            "allowed_everywhere",
            "fmi2DeSerializeFMUstate",
            s,
            "serialize, deserialize, set, free (allowed)",
            Status::Ok,
            vec![],
            cont(),
            Box::new(|i: &mut Inst| {
                let st = match i.get_fmu_state() {
                    Ok(st) => st,
                    Err(e) => return ("fmi2GetFMUstate", e),
                };
                let bytes = i.serialize_fmu_state(&st);
                let _ = i.free_fmu_state(st);
                let bytes = match bytes {
                    Ok(b) => b,
                    Err(e) => return ("fmi2SerializeFMUstate", e),
                };
                let back = match i.deserialize_fmu_state(&bytes) {
                    Ok(b) => b,
                    Err(e) => return ("fmi2DeSerializeFMUstate", e),
                };
                let set = i.set_fmu_state(&back);
                let _ = i.free_fmu_state(back);
                if set != Status::Ok {
                    return ("fmi2SetFMUstate", set);
                }
                ("fmi2DeSerializeFMUstate", Status::Ok)
            }),
        ));
    }
    cases
}

/// A callbacks struct with a NULL logger: the FMU may refuse it (NULL) or run without logging,
/// but must not crash, also not on a call it has to refuse. `Err` if it did neither.
pub fn null_logger_survived(fmu: &'static WorkspaceFmu) -> Result<(), String> {
    let case = Case {
        category: "instantiate",
        funcs: vec!["fmi2Instantiate"],
        args: "functions->logger = NULL".into(),
        expect: Status::Error,
        log: vec![],
        kind: Kind::Instantiate(inst_args(
            Some("i"),
            FMI2_COSIMULATION,
            Some(fmu.guid()),
            Some(fmu.resource_uri()),
            Callbacks::NullLogger,
        )),
    };
    let refused = run_case(fmu, &case);
    let accepted = run_case(
        fmu,
        &Case {
            expect: Status::Ok,
            ..case
        },
    );
    if refused.is_ok() || accepted.is_ok() {
        Ok(())
    } else {
        Err(format!(
            "neither refused nor usable: {refused:?} / {accepted:?}"
        ))
    }
}

/// Runs test `child` of this test binary (ignored, run only this way) in a child process with
/// the FMUs this process unpacked ([`FMU_DIR_ENV`]) and `env`; `Err` with its output unless it
/// passed. For calls that may crash a careless FMU.
pub fn run_child(child: &str, env: &[(&str, &str)]) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    let out = std::process::Command::new(exe)
        .args([
            "--exact",
            child,
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(FMU_DIR_ENV, crate::common::fmu::fmu_dir())
        .envs(env.iter().copied())
        .output()
        .map_err(|e| format!("spawn the child test: {e}"))?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if out.status.success() && stdout.contains("1 passed") {
        Ok(())
    } else {
        Err(format!(
            "child {child}: {}\nstdout:\n{stdout}\nstderr:\n{stderr}",
            out.status
        ))
    }
}

/// fmi2SetFMUstate with pointers the FMU never handed out (a zeroed block, the component
/// itself): fmi2Error with one line naming the function, and the instance steps on. Run it in
/// a child process ([`run_child`]): a careless FMU crashes.
pub fn foreign_state_pointers_refused(fmu: &'static WorkspaceFmu) {
    let f = fmu.library.functions();
    let zeros = vec![0u64; 1 << 13];
    for what in [
        "a zeroed block that was never a state",
        "the component pointer itself",
    ] {
        let mut inst = bring(fmu, St::StepComplete).expect("prepare");
        let p = if what.starts_with("a zeroed") {
            zeros.as_ptr() as *mut c_void
        } else {
            inst.raw()
        };
        // SAFETY: the point of the test; a correct FMU checks the pointer before using it.
        let s = st_of(unsafe { (f.fmi2SetFMUstate)(inst.raw(), p) });
        let logs = inst.take_logs();
        assert_eq!(
            s,
            Status::Error,
            "{}: fmi2SetFMUstate({what}) returned {s}: {logs:?}",
            fmu.id
        );
        let e = errors(&logs);
        assert_eq!(e.len(), 1, "{what}: {logs:?}");
        assert!(
            e[0].message.contains("fmi2SetFMUstate"),
            "{what}: {:?}",
            e[0]
        );
        assert_eq!(
            inst.do_step(T_SC, STEP, true),
            Status::Ok,
            "DoStep after a refused foreign state ({what})"
        );
    }
}

/// Single-byte corruptions spread over a good serialized state (at eight evenly spaced
/// offsets and the last byte): the envelope's checksum, or its header checks, must refuse
/// every one.
pub fn corrupt_state_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let f = fmu.library.functions();
    let size = sample_state(fmu).len();
    let mut offsets: Vec<usize> = (0..8).map(|k| (2 * k + 1) * size / 16).collect();
    offsets.push(size - 1);
    offsets.dedup();
    offsets
        .into_iter()
        .map(|at| {
            refused_buffer(
                f,
                format!("byte {at} of {size} flipped"),
                size,
                Box::new(move |b| flip(b, at.min(b.len() - 1))),
            )
        })
        .collect()
}

/// A state serialized by each other workspace FMU, fed to `fmu`: refused (another model's
/// GUID, layout and length), and the instance steps on.
pub fn foreign_model_state_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let f = fmu.library.functions();
    WORKSPACE_FMUS
        .iter()
        .filter(|id| **id != fmu.id)
        .map(|id| {
            let bytes = sample_state(workspace_fmu(id));
            refused_buffer(
                f,
                format!("a state of {id}"),
                bytes.len(),
                Box::new(move |_| bytes.clone()),
            )
        })
        .collect()
}
