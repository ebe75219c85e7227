//! `LunarRoverChassis.fmu`, the rover's body as an FMU of its own, through the importer on its
//! packaged binary: its model description passes the FMI 2.0 rules and declares what it does
//! (Co-Simulation only, its capabilities, the dependencies of its outputs), the lifecycle,
//! refusals of parameters and inputs naming the variable, FMU states that continue bit for
//! bit, a discarded step that changes nothing, and its results (rest, a force under one corner)
//! equal to the physics run in-process.

mod common;

use common::fmu::{chassis_dir, load_chassis};
use common::run::{errors, expect_ok};
use fmi2::export::envelope::fnv1a64;
use fmi2_importer::{Instance, Status, StatusKind};
use lunar_rover::model_description::rover_chassis::{GUID, MODEL_DESCRIPTION_XML, TABLE, vr};
use lunar_rover::model_description::rover_chassis::{Params, VARIABLE_VRS};
use lunar_rover::rover::chassis::ChassisRun;
use model_description::schema::FmiModelDescription;
use model_description::table::Causality;

type Inst = Instance<'static>;

fn resources() -> String {
    format!("file://{}/resources", chassis_dir().display())
}

fn instantiate(name: &str) -> Inst {
    Instance::instantiate(load_chassis(), name, GUID, &resources(), false, false)
        .unwrap_or_else(|e| panic!("fmi2Instantiate of LunarRoverChassis failed: {e}"))
}

/// A chassis with the parameters `reals` set before initialisation, initialised at t = 0 with
/// no stop time.
fn chassis(name: &str, reals: &[(u32, f64)]) -> Inst {
    let mut c = instantiate(name);
    for &(v, x) in reals {
        let s = c.set_real(&[v], &[x]);
        expect_ok(&c, s, "set parameter");
    }
    let s = c.setup_experiment(None, 0.0, None);
    expect_ok(&c, s, "fmi2SetupExperiment");
    let s = c.enter_initialization_mode();
    expect_ok(&c, s, "fmi2EnterInitializationMode");
    let s = c.exit_initialization_mode();
    expect_ok(&c, s, "fmi2ExitInitializationMode");
    c
}

/// (name, value reference) of every output, in table order.
fn outputs() -> Vec<(&'static str, u32)> {
    TABLE
        .variables
        .iter()
        .zip(VARIABLE_VRS)
        .filter(|(v, _)| v.causality == Causality::Output)
        .map(|(v, r)| (v.name, r))
        .collect()
}

fn get(inst: &Inst, vrs: &[u32]) -> Vec<f64> {
    inst.get_real(vrs)
        .unwrap_or_else(|s| panic!("fmi2GetReal returned {s}; log: {:?}", inst.logs()))
}

/// Every output now.
fn all(inst: &Inst) -> Vec<f64> {
    let vrs: Vec<u32> = outputs().iter().map(|(_, r)| *r).collect();
    get(inst, &vrs)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn step(inst: &mut Inst, t: f64, h: f64) {
    let s = inst.do_step(t, h, true);
    expect_ok(inst, s, &format!("fmi2DoStep({t}, {h})"));
}

/// The log lines of errors since the last take, joined.
fn error_text(inst: &Inst) -> String {
    let logs = inst.take_logs();
    errors(&logs)
        .iter()
        .map(|l| l.message.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_model_description_validates_and_declares_what_the_fmu_does() {
    // The archive holds the very XML compiled into the binary.
    let unpacked = std::fs::read(chassis_dir().join("modelDescription.xml")).expect("XML");
    assert_eq!(unpacked, MODEL_DESCRIPTION_XML.as_bytes());
    let md = FmiModelDescription::from_xml(MODEL_DESCRIPTION_XML).expect("parses");
    let problems = common::validate::problems(&md);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(md.guid, GUID);
    assert!(md.model_exchange.is_none(), "Co-Simulation only");
    let cs = md.co_simulation.as_ref().expect("<CoSimulation>");
    assert_eq!(cs.model_identifier, "LunarRoverChassis");
    assert!(cs.can_handle_variable_communication_step_size());
    assert!(cs.can_get_and_set_fmu_state() && cs.can_serialize_fmu_state());
    assert!(!cs.can_interpolate_inputs() && !cs.provides_directional_derivative());
    assert_eq!(cs.max_output_derivative_order(), 0);
    // Dependencies: the accelerations on the four forces, everything else on no input.
    let forces: Vec<u32> = ["F_FL", "F_FR", "F_RL", "F_RR"]
        .iter()
        .map(|n| md.variable(n).expect(n).0)
        .collect();
    let direct = ["a_heave", "a_pitch", "a_roll", "a_seat_L", "a_seat_R"];
    assert_eq!(md.model_structure.outputs().len(), outputs().len());
    for u in md.model_structure.outputs() {
        let name = &md.variable_by_index(u.index).expect("output").name;
        let deps = u.dependency_indices().expect("declared").expect("valid");
        if direct.contains(&name.as_str()) {
            assert_eq!(deps, forces, "{name}");
        } else {
            assert!(deps.is_empty(), "{name} depends on {deps:?}");
        }
    }
}

#[test]
fn the_dependencies_are_the_outputs_that_follow_each_input() {
    // At a communication point, a new input changes exactly the outputs that declare it.
    let md = FmiModelDescription::from_xml(MODEL_DESCRIPTION_XML).expect("parses");
    let mut c = chassis("dependencies", &[]);
    let s = c.set_real(&[vr::F_FL, vr::F_RR], &[40.0, -25.0]);
    expect_ok(&c, s, "inputs");
    for k in 0..50 {
        step(&mut c, f64::from(k) * 1e-3, 1e-3);
    }
    for input in ["F_FL", "F_FR", "F_RL", "F_RR"] {
        let (index, var) = md.variable(input).expect(input);
        let before = all(&c);
        let s = c.set_real(&[var.value_reference], &[77.0]);
        expect_ok(&c, s, "input");
        let after = all(&c);
        for (u, (x, y)) in md
            .model_structure
            .outputs()
            .iter()
            .zip(before.iter().zip(&after))
        {
            let name = &md.variable_by_index(u.index).unwrap().name;
            let declared = u.dependency_indices().unwrap().unwrap().contains(&index);
            assert_eq!(x != y, declared, "{name} after {input}: {x} -> {y}");
        }
    }
}

#[test]
fn lifecycle_from_instantiation_to_reset_and_free() {
    let lib = load_chassis();
    // Another FMU's GUID, and Model Exchange, are refused.
    let road = lunar_rover::model_description::road_profile::GUID;
    assert!(Instance::instantiate(lib, "wrong_guid", road, &resources(), false, false).is_err());
    assert!(
        Instance::instantiate_model_exchange(lib, "me", GUID, &resources(), false, false).is_err()
    );
    let mut c = instantiate("lifecycle");
    let s = c.setup_experiment(Some(1e-4), 0.0, Some(0.5));
    expect_ok(&c, s, "fmi2SetupExperiment");
    let s = c.enter_initialization_mode();
    expect_ok(&c, s, "fmi2EnterInitializationMode");
    // Parameters, inputs and the outputs at rest are readable in initialisation mode.
    assert_eq!(
        get(&c, &[vr::M, vr::I_pitch, vr::h_max]),
        vec![600.0, 300.0, 1e-4]
    );
    let s = c.set_real(&[vr::F_RL], &[60.0]);
    expect_ok(&c, s, "input in initialisation mode");
    let o = get(&c, &[vr::z_RL, vr::a_heave]);
    assert_eq!(o, vec![0.0, 60.0 / 600.0]);
    let s = c.exit_initialization_mode();
    expect_ok(&c, s, "fmi2ExitInitializationMode");
    for k in 0..500 {
        step(&mut c, f64::from(k) * 1e-3, 1e-3);
    }
    assert!(get(&c, &[vr::z_RL])[0] > 0.0);
    // Past the stop time: refused, the instance usable.
    assert_eq!(c.do_step(0.5, 1e-3, true), Status::Error);
    assert!(error_text(&c).contains("stopTime"));
    assert_eq!(c.get_real(&[vr::time]), Ok(vec![0.5]));
    let s = c.terminate();
    expect_ok(&c, s, "fmi2Terminate");
    // Reset: every variable at its start value, ready for another run.
    let s = c.reset();
    expect_ok(&c, s, "fmi2Reset");
    let s = c.setup_experiment(None, 0.0, None);
    expect_ok(&c, s, "fmi2SetupExperiment after reset");
    let s = c.enter_initialization_mode();
    expect_ok(&c, s, "fmi2EnterInitializationMode");
    assert_eq!(get(&c, &[vr::F_RL, vr::z_RL, vr::a_heave]), vec![0.0; 3]);
    let s = c.exit_initialization_mode();
    expect_ok(&c, s, "fmi2ExitInitializationMode");
    step(&mut c, 0.0, 0.25);
    assert_eq!(all(&c), vec![0.0; outputs().len()]);
    let logs = c.free_instance();
    assert!(errors(&logs).is_empty(), "{logs:?}");
}

#[test]
fn parameters_are_refused_with_their_name_value_and_range() {
    let mut c = instantiate("parameters");
    for (v, x, want) in [
        (
            vr::M,
            0.0,
            "M = 0 is outside its declared range [1, 100000]",
        ),
        (
            vr::h_max,
            0.05,
            "h_max = 0.05 is outside its declared range [0.000001, 0.01]",
        ),
        (
            vr::x_seat,
            1.5,
            "x_seat = 1.5 is out of range (allowed: |x_seat| <= wheelbase/2 = 1.145 m",
        ),
    ] {
        assert_eq!(c.set_real(&[v], &[x]), Status::Error, "{want}");
        let e = error_text(&c);
        assert!(e.contains(want), "{want:?} not in {e:?}");
    }
    // A rule of two parameters: the wheelbase is accepted, the initialisation refused naming
    // the seat beyond it; once the seat moves onto the short body the run starts.
    let s = c.set_real(&[vr::wheelbase], &[0.2]);
    expect_ok(&c, s, "a short wheelbase");
    let s = c.setup_experiment(None, 0.0, None);
    expect_ok(&c, s, "fmi2SetupExperiment");
    let s = c.enter_initialization_mode();
    expect_ok(&c, s, "fmi2EnterInitializationMode");
    // The refused values were not applied.
    assert_eq!(
        get(&c, &[vr::M, vr::h_max, vr::x_seat]),
        vec![600.0, 1e-4, -0.15]
    );
    assert_eq!(c.exit_initialization_mode(), Status::Error);
    let e = error_text(&c);
    assert!(e.contains("x_seat = -0.15 is out of range"), "{e}");
    let s = c.set_real(&[vr::x_seat], &[0.05]);
    expect_ok(&c, s, "the seat on the short body");
    // RK4's stability, at the initialisation (every declared h_max can be set): the largest
    // step that works.
    let s = c.set_real(&[vr::h_max], &[0.005]);
    expect_ok(&c, s, "h_max within its declared range");
    assert_eq!(c.exit_initialization_mode(), Status::Error);
    let e = error_text(&c);
    assert!(
        e.contains("h_max = 0.005 is out of range (allowed: h_max <= 3.979e-3 s"),
        "{e}"
    );
    let s = c.set_real(&[vr::h_max], &[2e-3]);
    expect_ok(&c, s, "a stable h_max");
    let s = c.exit_initialization_mode();
    expect_ok(&c, s, "fmi2ExitInitializationMode");
    // Fixed parameters cannot change once running.
    assert_eq!(c.set_real(&[vr::k_coupling], &[0.0]), Status::Error);
    assert!(error_text(&c).contains("k_coupling"));
}

#[test]
fn out_of_range_and_non_finite_inputs_are_refused() {
    let mut c = chassis("inputs", &[]);
    let s = c.set_real(&[vr::F_FR], &[250.0]);
    expect_ok(&c, s, "input");
    step(&mut c, 0.0, 1e-3);
    let before = all(&c);
    for (x, want) in [
        (
            1.5e7,
            "F_FR = 15000000 is outside its declared range [-10000000, 10000000]",
        ),
        (-1e300, "F_FR = -1e300 is outside"),
        (f64::NAN, "F_FR = NaN is not a finite number"),
        (f64::INFINITY, "F_FR = inf is not a finite number"),
    ] {
        assert_eq!(c.set_real(&[vr::F_FR], &[x]), Status::Error, "{want}");
        let e = error_text(&c);
        assert!(e.contains(want), "{want:?} not in {e:?}");
        assert_eq!(bits(&all(&c)), bits(&before), "after {x}");
        assert_eq!(get(&c, &[vr::F_FR]), vec![250.0]);
    }
    // The ends of the range are inputs like any other.
    let s = c.set_real(&[vr::F_FR, vr::F_RL], &[1e7, -1e7]);
    expect_ok(&c, s, "the declared ends");
    step(&mut c, 1e-3, 1e-3);
    assert!(all(&c).iter().all(|x| x.is_finite()));
}

/// The in-process physics run with the same parameters, inputs and steps.
fn reference(params: &Params, forces: [f64; 4], h: f64, n: usize) -> Vec<Vec<f64>> {
    let mut r = ChassisRun::start(params, 0.0).expect("starts");
    (0..n)
        .map(|k| {
            let o = r.step(k as f64 * h, h, &forces).expect("step");
            o.reals().iter().map(|(_, v)| *v).collect()
        })
        .collect()
}

#[test]
fn at_rest_every_output_is_exactly_zero_for_ten_seconds() {
    let mut c = chassis("rest", &[]);
    let zero = vec![0.0; outputs().len()];
    assert_eq!(all(&c), zero);
    for k in 0..10_000 {
        step(&mut c, f64::from(k) * 1e-3, 1e-3);
        let o = all(&c);
        assert!(o == zero, "t = {}: {:?}", f64::from(k + 1) * 1e-3, o);
    }
}

#[test]
fn a_force_under_one_corner_lifts_it_most_as_the_physics_run_does() {
    // The documentation run: F_FL = 10 N from t = 0 over the DefaultExperiment.
    let mut c = chassis("one_corner", &[]);
    let s = c.set_real(&[vr::F_FL], &[10.0]);
    expect_ok(&c, s, "F_FL");
    let de = TABLE.default_experiment;
    let n = ((de.stop_time - de.start_time) / de.step_size).round() as usize;
    let want = reference(&Params::default(), [10.0, 0.0, 0.0, 0.0], de.step_size, n);
    for (k, row) in want.iter().enumerate() {
        step(&mut c, k as f64 * de.step_size, de.step_size);
        assert_eq!(
            bits(&all(&c)),
            bits(row),
            "step {k}: the FMU against the physics run"
        );
    }
    let o = get(
        &c,
        &[vr::z_FL, vr::z_FR, vr::z_RL, vr::z_RR, vr::pitch, vr::roll],
    );
    assert!(o[0] > o[1] && o[0] > o[2] && o[0] > o[3], "{o:?}");
    // The nose lifts (pitch < 0) and the left side rises (roll > 0), as the page says.
    assert!(o[4] < 0.0 && o[5] > 0.0, "{o:?}");
    let seats = get(&c, &[vr::a_seat_L, vr::a_seat_R, vr::a_w_rms_L, vr::mtvv_L]);
    assert!(
        seats[0] > seats[1] && seats[2] > 0.0 && seats[3] > 0.0,
        "{seats:?}"
    );
}

#[test]
fn fmu_states_get_set_and_serialise_continue_bit_for_bit() {
    let mut c = chassis("states", &[]);
    let drive = |c: &mut Inst, k: u32| {
        let f = 60.0 * lunar_rover::math::sin(f64::from(k) * 0.07);
        let s = c.set_real(&[vr::F_FL, vr::F_RR, vr::F_RL], &[f, -0.5 * f, 10.0]);
        expect_ok(c, s, "inputs");
    };
    for k in 0..120 {
        drive(&mut c, k);
        step(&mut c, f64::from(k) * 1e-3, 1e-3);
    }
    let saved = c.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = c
        .serialize_fmu_state(&saved)
        .expect("fmi2SerializeFMUstate");
    let mut ahead = Vec::new();
    for k in 120..400 {
        drive(&mut c, k);
        step(&mut c, f64::from(k) * 1e-3, 1e-3);
        ahead.push(bits(&all(&c)));
    }
    let s = c.set_fmu_state(&saved);
    expect_ok(&c, s, "fmi2SetFMUstate");
    let mut fresh = instantiate("fresh");
    let restored = fresh
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    let s = fresh.set_fmu_state(&restored);
    expect_ok(&fresh, s, "fmi2SetFMUstate in a fresh instance");
    for inst in [&mut c, &mut fresh] {
        for (i, k) in (120..400).enumerate() {
            drive(inst, k);
            step(inst, f64::from(k) * 1e-3, 1e-3);
            assert_eq!(bits(&all(inst)), ahead[i], "step {k}");
        }
    }
    // A corrupted buffer, a truncated one and another FMU's state are refused.
    let mut bad = bytes.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    assert!(fresh.deserialize_fmu_state(&bad).is_err());
    assert!(
        fresh
            .deserialize_fmu_state(&bytes[..bytes.len() - 9])
            .is_err()
    );
    let mut road = Instance::instantiate(
        common::fmu::load_road_profile(),
        "road",
        lunar_rover::model_description::road_profile::GUID,
        &format!(
            "file://{}/resources",
            common::fmu::road_profile_dir().display()
        ),
        false,
        false,
    )
    .expect("road");
    let rs = road.get_fmu_state().expect("road state");
    let rbytes = road.serialize_fmu_state(&rs).expect("road bytes");
    assert!(fresh.deserialize_fmu_state(&rbytes).is_err());
    let s = road.free_fmu_state(rs);
    expect_ok(&road, s, "fmi2FreeFMUstate");
    for (inst, st) in [(&mut c, saved), (&mut fresh, restored)] {
        let s = inst.free_fmu_state(st);
        expect_ok(inst, s, "fmi2FreeFMUstate");
    }
}

/// `bytes` (a serialised FMU state) with its checksum recomputed after a change of its
/// payload: magic (8), version (4), GUID length (8), GUID, payload length (8), payload,
/// checksum (8).
fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    let glen = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    let start = 20 + glen + 8;
    let end = bytes.len() - 8;
    let sum = fnv1a64(&bytes[start..end]);
    bytes[end..].copy_from_slice(&sum.to_le_bytes());
    bytes
}

#[test]
fn forged_states_are_refused_and_a_step_that_would_overflow_is_discarded() {
    // A push at the rear axle: the pitch grows, so its peak is the pitch itself, the same bits
    // twice in the serialised state.
    let mut c = chassis("forged", &[]);
    let s = c.set_real(&[vr::F_RL, vr::F_RR], &[50.0, 50.0]);
    expect_ok(&c, s, "inputs");
    for k in 0..100 {
        step(&mut c, f64::from(k) * 1e-3, 1e-3);
    }
    let st = c.get_fmu_state().expect("state");
    let bytes = c.serialize_fmu_state(&st).expect("bytes");
    let pitch = get(&c, &[vr::pitch])[0];
    let pattern = pitch.to_le_bytes();
    let places: Vec<usize> = (0..bytes.len() - 8)
        .filter(|&i| bytes[i..i + 8] == pattern)
        .collect();
    assert_eq!(places.len(), 2, "the pitch and its peak");
    let forged = |value: f64, at: &[usize]| {
        let mut b = bytes.clone();
        for &i in at {
            b[i..i + 8].copy_from_slice(&value.to_le_bytes());
        }
        reseal(b)
    };
    // Resealed but no state of this model: the pitch above its peak.
    let e = c.deserialize_fmu_state(&forged(2.0 * pitch, &places[..1]));
    assert!(e.is_err());
    assert!(error_text(&c).contains("pitch_peak"));
    // A state at the edge of the floats: accepted (every value finite), and the next step,
    // whose pitch^2 overflows, is discarded with the reason and changes nothing.
    let edge = c
        .deserialize_fmu_state(&forged(1e300, &places))
        .expect("a finite state");
    let s = c.set_fmu_state(&edge);
    expect_ok(&c, s, "fmi2SetFMUstate");
    let before = all(&c);
    assert_eq!(c.do_step(0.1, 1e-3, true), Status::Discard);
    let logs = c.take_logs();
    assert!(
        logs.iter().any(|l| l
            .message
            .contains("integral of pitch^2 = inf is not a finite number")),
        "{logs:?}"
    );
    assert_eq!(c.get_boolean_status(StatusKind::Terminated), Ok(true));
    assert_eq!(c.get_real_status(StatusKind::LastSuccessfulTime), Ok(0.1));
    assert_eq!(bits(&all(&c)), bits(&before));
    // Back to the genuine state: the run goes on.
    let s = c.set_fmu_state(&st);
    expect_ok(&c, s, "fmi2SetFMUstate");
    step(&mut c, 0.1, 1e-3);
    for s in [st, edge] {
        let r = c.free_fmu_state(s);
        expect_ok(&c, r, "fmi2FreeFMUstate");
    }
}
