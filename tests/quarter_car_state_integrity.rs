//! State integrity through the packaged shared library: a saved FMU state,
//! restored in the same instance or serialised and deserialised into a fresh one, continues bit
//! for bit like the original run, for every contact model and road method. Every Real output is
//! compared (the ride-metric accumulators a_w_rms, mtvv, vdv, z_peak included) and the Boolean
//! in_contact; for `soil_hysteretic` the soil memory (the ruts) is part of the state.
//!
//! Also holds `valgrind_lifecycle`, the full C-ABI lifecycle that `tests/valgrind.sh` runs under
//! memcheck (it is a normal, short test of the suite as well).

mod common;

use common::model::{Base, model, vr};
use common::run::{Inst, Value, enum_value, initialized, instantiate};
use fmi2_importer::{FmuState, Status};
use model_description::schema::Causality;

const H: f64 = 1e-3;

/// Every Real output and every Boolean output (as 0/1), as bit patterns.
fn snapshot_outputs(inst: &Inst) -> Vec<u64> {
    let reals: Vec<u32> = model().real_outputs().iter().map(|v| v.vr).collect();
    let bools: Vec<u32> = model()
        .filter(|v| v.base == Base::Boolean && v.causality == Causality::Output)
        .iter()
        .map(|v| v.vr)
        .collect();
    let mut out: Vec<u64> = inst
        .get_real(&reals)
        .unwrap_or_else(|s| panic!("fmi2GetReal returned {s}: {:?}", inst.logs()))
        .into_iter()
        .map(f64::to_bits)
        .collect();
    out.extend(
        inst.get_boolean(&bools)
            .unwrap_or_else(|s| panic!("fmi2GetBoolean returned {s}"))
            .into_iter()
            .map(u64::from),
    );
    out
}

/// Names of the columns of [`snapshot_outputs`].
fn output_names() -> Vec<String> {
    let mut n: Vec<String> = model()
        .real_outputs()
        .iter()
        .map(|v| v.name.clone())
        .collect();
    n.extend(
        model()
            .filter(|v| v.base == Base::Boolean && v.causality == Causality::Output)
            .iter()
            .map(|v| v.name.clone()),
    );
    n
}

/// The inputs applied before communication step `k` (identical in every replay): a varying speed,
/// a varying external road height (used by road_method = external) and a force pulse.
fn inputs_at(k: usize) -> [(u32, f64); 3] {
    let t = k as f64 * H;
    [
        (vr("v"), 2.5 + 1.5 * lunar_rover::math::sin(3.0 * t)),
        (
            vr("q_ext"),
            0.03 * lunar_rover::math::sin(7.0 * t) + if (k / 150) % 2 == 1 { 0.02 } else { 0.0 },
        ),
        (vr("F_ext"), if (k / 250) % 3 == 1 { -120.0 } else { 0.0 }),
    ]
}

/// Steps `k0..k1` with the inputs of [`inputs_at`], recording every output after each step.
fn run_steps(inst: &mut Inst, k0: usize, k1: usize) -> Vec<Vec<u64>> {
    let mut rows = Vec::with_capacity(k1 - k0);
    for k in k0..k1 {
        for (r, x) in inputs_at(k) {
            let s = inst.set_real(&[r], &[x]);
            assert_eq!(s, Status::Ok, "set vr {r} = {x}: {:?}", inst.logs());
        }
        let t = k as f64 * H;
        let s = inst.do_step(t, H, false);
        assert_eq!(s, Status::Ok, "fmi2DoStep({t}, {H}): {:?}", inst.logs());
        rows.push(snapshot_outputs(inst));
    }
    rows
}

/// Panics at the first differing bit pattern, naming the output and the step.
fn assert_same(what: &str, expected: &[Vec<u64>], got: &[Vec<u64>], k0: usize) {
    assert_eq!(
        expected.len(),
        got.len(),
        "{what}: different number of rows"
    );
    let names = output_names();
    for (i, (a, b)) in expected.iter().zip(got).enumerate() {
        if let Some(j) = a.iter().zip(b).position(|(x, y)| x != y) {
            panic!(
                "{what}: {} differs after step {} (t = {} s): expected {:e}, got {:e}",
                names[j],
                k0 + i,
                (k0 + i + 1) as f64 * H,
                f64::from_bits(a[j]),
                f64::from_bits(b[j])
            );
        }
    }
}

fn settings(contact: &str, road: &str) -> Vec<(&'static str, Value)> {
    vec![
        (
            "contact_model",
            Value::Int(enum_value("contact_model", contact)),
        ),
        ("road_method", Value::Int(enum_value("road_method", road))),
        ("road_class", Value::Int(enum_value("road_class", "F"))),
        ("seed", Value::Int(11)),
    ]
}

const K1: usize = 700;
const K2: usize = 1500;

/// Save at t1, run to t2, restore, run to t2 again; serialise the t1 state, deserialise it into
/// a fresh instance and run to t2 there: all three runs must agree bit for bit.
fn check_round_trips(contact: &str, road: &str) {
    let what = format!("{contact}/{road}");
    let mut a = initialized(&format!("a_{contact}_{road}"), &settings(contact, road));
    run_steps(&mut a, 0, K1);
    let at_t1 = snapshot_outputs(&a);
    let state = a
        .get_fmu_state()
        .unwrap_or_else(|s| panic!("{what}: fmi2GetFMUstate returned {s}"));
    let bytes = a
        .serialize_fmu_state(&state)
        .unwrap_or_else(|s| panic!("{what}: fmi2SerializeFMUstate returned {s}"));
    let first = run_steps(&mut a, K1, K2);
    assert_ne!(
        first.last(),
        Some(&at_t1),
        "{what}: the run did not move between t1 and t2"
    );

    let s = a.set_fmu_state(&state);
    assert_eq!(s, Status::Ok, "{what}: fmi2SetFMUstate: {:?}", a.logs());
    assert_eq!(
        snapshot_outputs(&a),
        at_t1,
        "{what}: outputs right after fmi2SetFMUstate differ from those at t1"
    );
    let again = run_steps(&mut a, K1, K2);
    assert_same(&format!("{what}, restored in place"), &first, &again, K1);

    // The same state restored a second time (a state is not consumed by fmi2SetFMUstate).
    let s = a.set_fmu_state(&state);
    assert_eq!(
        s,
        Status::Ok,
        "{what}: second fmi2SetFMUstate: {:?}",
        a.logs()
    );
    let third = run_steps(&mut a, K1, K2);
    assert_same(&format!("{what}, restored twice"), &first, &third, K1);

    let mut fresh = instantiate(&format!("fresh_{contact}_{road}"));
    let st2 = fresh.deserialize_fmu_state(&bytes).unwrap_or_else(|s| {
        panic!(
            "{what}: fmi2DeSerializeFMUstate returned {s}: {:?}",
            fresh.logs()
        )
    });
    let s = fresh.set_fmu_state(&st2);
    assert_eq!(
        s,
        Status::Ok,
        "{what}: fmi2SetFMUstate (fresh): {:?}",
        fresh.logs()
    );
    assert_eq!(
        snapshot_outputs(&fresh),
        at_t1,
        "{what}: outputs of the fresh instance after deserialisation differ from those at t1"
    );
    let resumed = run_steps(&mut fresh, K1, K2);
    assert_same(
        &format!("{what}, deserialised into a fresh instance"),
        &first,
        &resumed,
        K1,
    );

    // Serialising the deserialised state gives the same bytes.
    let bytes2 = fresh
        .serialize_fmu_state(&st2)
        .unwrap_or_else(|s| panic!("{what}: re-serialise returned {s}"));
    assert_eq!(bytes, bytes2, "{what}: serialise(deserialise(b)) != b");

    assert_eq!(fresh.free_fmu_state(st2), Status::Ok);
    assert_eq!(a.free_fmu_state(state), Status::Ok);
}

#[test]
fn restore_and_deserialise_continue_bit_for_bit_every_contact_model_ar1_road() {
    for contact in ["rigid", "soil", "soil_hysteretic"] {
        check_round_trips(contact, "ar1");
    }
}

#[test]
fn restore_and_deserialise_continue_bit_for_bit_harmonic_road() {
    for contact in ["rigid", "soil", "soil_hysteretic"] {
        check_round_trips(contact, "harmonic");
    }
}

#[test]
fn restore_and_deserialise_continue_bit_for_bit_time_filter_road() {
    for contact in ["rigid", "soil", "soil_hysteretic"] {
        check_round_trips(contact, "time_filter");
    }
}

#[test]
fn restore_and_deserialise_continue_bit_for_bit_external_road() {
    for contact in ["rigid", "soil", "soil_hysteretic"] {
        check_round_trips(contact, "external");
    }
}

/// Steps `k0..k1` standing still (v = 0) with the force `f_ext(k)` on the sprung mass, recording
/// (Fz, z, y2) after each step.
fn stand(inst: &mut Inst, k0: usize, k1: usize, f_ext: impl Fn(usize) -> f64) -> Vec<[f64; 3]> {
    let (v, f, fz, z, y2) = (vr("v"), vr("F_ext"), vr("Fz"), vr("z"), vr("y2"));
    let mut rows = Vec::new();
    for k in k0..k1 {
        let s = inst.set_real(&[v, f], &[0.0, f_ext(k)]);
        assert_eq!(s, Status::Ok, "set v, F_ext: {:?}", inst.logs());
        let s = inst.do_step(k as f64 * H, H, false);
        assert_eq!(s, Status::Ok, "fmi2DoStep at step {k}: {:?}", inst.logs());
        let r = inst.get_real(&[fz, z, y2]).expect("fmi2GetReal Fz, z, y2");
        rows.push([r[0], r[1], r[2]]);
    }
    rows
}

/// The hysteretic soil remembers its deepest compaction. A state saved before a bump (a
/// downward push on the standing rover that digs the rut deeper) must restore the pre-bump rut:
/// after restoring, the standing rover sits exactly as it did without the bump, and not in the
/// deeper rut that the bump left behind.
#[test]
fn a_state_saved_before_a_bump_restores_the_pre_bump_rut() {
    let contact = Value::Int(enum_value("contact_model", "soil_hysteretic"));
    let mut a = initialized("rut", &[("contact_model", contact)]);
    // Drive 1 s so that the wheel rolls on soil it has compacted itself, then stop.
    run_steps(&mut a, 0, 1000);
    let k_save = 1300;
    stand(&mut a, 1000, k_save, |_| 0.0);
    let saved = a.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = a
        .serialize_fmu_state(&saved)
        .expect("fmi2SerializeFMUstate");
    let end = k_save + 1200;
    let no_bump = |_: usize| 0.0;
    // The bump: 3 kN down for 0.3 s (well above the corner weight of ~270 N), then 0.9 s at rest.
    let bump = |k: usize| {
        if (k_save + 100..k_save + 400).contains(&k) {
            -3000.0
        } else {
            0.0
        }
    };

    let plain = stand(&mut a, k_save, end, no_bump);
    assert_eq!(a.set_fmu_state(&saved), Status::Ok, "{:?}", a.logs());
    let bumped = stand(&mut a, k_save, end, bump);
    let (zp, zb) = (
        plain.last().expect("rows")[1],
        bumped.last().expect("rows")[1],
    );
    let (yp, yb) = (
        plain.last().expect("rows")[2],
        bumped.last().expect("rows")[2],
    );
    println!(
        "standing after 1.2 s: without the bump z = {zp:.6} m, y2 = {yp:.6} m; \
         after the bump z = {zb:.6} m, y2 = {yb:.6} m"
    );
    // The bump dug a deeper rut: after it is released the wheel rests lower.
    assert!(
        yb < yp - 1e-4,
        "the bump left no deeper rut (y2 {yb} vs {yp}): the test would not see the soil memory"
    );

    assert_eq!(a.set_fmu_state(&saved), Status::Ok, "{:?}", a.logs());
    let restored = stand(&mut a, k_save, end, no_bump);
    assert_eq!(
        plain, restored,
        "after restoring the pre-bump state, Fz/z/y2 differ from the run without the bump"
    );

    let mut fresh = instantiate("rut_fresh");
    let st = fresh
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    assert_eq!(fresh.set_fmu_state(&st), Status::Ok, "{:?}", fresh.logs());
    let resumed = stand(&mut fresh, k_save, end, no_bump);
    assert_eq!(
        plain, resumed,
        "the deserialised pre-bump state does not restore the pre-bump rut"
    );
    assert_eq!(fresh.free_fmu_state(st), Status::Ok);
    assert_eq!(a.free_fmu_state(saved), Status::Ok);
}

/// A state overwritten with `fmi2GetFMUstate(c, &existing)` holds the new instant, not the old.
#[test]
fn overwriting_a_state_saves_the_new_instant() {
    let mut a = initialized(
        "overwrite",
        &[(
            "contact_model",
            Value::Int(enum_value("contact_model", "soil_hysteretic")),
        )],
    );
    run_steps(&mut a, 0, 200);
    let mut st = a.get_fmu_state().expect("fmi2GetFMUstate");
    run_steps(&mut a, 200, 500);
    assert_eq!(a.update_fmu_state(&mut st), Status::Ok, "{:?}", a.logs());
    let at_500 = snapshot_outputs(&a);
    let first = run_steps(&mut a, 500, 800);
    assert_eq!(a.set_fmu_state(&st), Status::Ok, "{:?}", a.logs());
    assert_eq!(
        snapshot_outputs(&a),
        at_500,
        "restored outputs are not those of step 500"
    );
    let again = run_steps(&mut a, 500, 800);
    assert_same("overwritten state", &first, &again, 500);
    assert_eq!(a.free_fmu_state(st), Status::Ok);
}

/// A state saved while the inputs hold values the run accepted (here F_ext = 400 N up, more
/// than the corner weight of 267 N, so the rover is lifted off the ground) must deserialise
/// and continue like the original: rebuilding must not re-run checks that only concern the
/// static equilibrium at the start.
#[test]
fn a_state_saved_while_f_ext_lifts_the_rover_deserialises_and_continues() {
    for contact in ["rigid", "soil", "soil_hysteretic"] {
        let cm = Value::Int(enum_value("contact_model", contact));
        let mut a = initialized(&format!("lift_{contact}"), &[("contact_model", cm)]);
        let f = vr("F_ext");
        let lift = |inst: &mut Inst, k0: usize, k1: usize| -> Vec<Vec<u64>> {
            (k0..k1)
                .map(|k| {
                    assert_eq!(
                        inst.set_real(&[f], &[400.0]),
                        Status::Ok,
                        "{:?}",
                        inst.logs()
                    );
                    let s = inst.do_step(k as f64 * H, H, false);
                    assert_eq!(s, Status::Ok, "{contact}: step {k}: {:?}", inst.logs());
                    snapshot_outputs(inst)
                })
                .collect()
        };
        lift(&mut a, 0, 400);
        let st = a.get_fmu_state().expect("fmi2GetFMUstate");
        let bytes = a.serialize_fmu_state(&st).expect("fmi2SerializeFMUstate");
        let first = lift(&mut a, 400, 800);
        let mut fresh = instantiate(&format!("lift_fresh_{contact}"));
        let copy = fresh.deserialize_fmu_state(&bytes).unwrap_or_else(|s| {
            panic!(
                "{contact}: fmi2DeSerializeFMUstate of a state saved with F_ext = 400 N returned \
                 {s}: {:?}",
                fresh.logs()
            )
        });
        assert_eq!(fresh.set_fmu_state(&copy), Status::Ok, "{:?}", fresh.logs());
        let resumed = lift(&mut fresh, 400, 800);
        assert_same(
            &format!("{contact}: lifted, deserialised"),
            &first,
            &resumed,
            400,
        );
        assert_eq!(fresh.free_fmu_state(copy), Status::Ok);
        assert_eq!(a.free_fmu_state(st), Status::Ok);
    }
}

/// No log record of `inst` reports an error or a caught panic.
fn assert_clean_log(inst: &Inst, what: &str) {
    let bad: Vec<_> = inst
        .logs()
        .into_iter()
        .filter(|r| {
            matches!(r.status, Status::Error | Status::Fatal) || r.message.contains("panic")
        })
        .collect();
    assert!(bad.is_empty(), "{what}: unexpected log records {bad:?}");
}

/// One full lifecycle through the C ABI, the workload of `tests/valgrind.sh`: instantiate,
/// logging on, setup, initialisation, 2000 steps, get/set FMU state, serialise/deserialise,
/// one refused call (the error path), reset, a second short run, free; for soil and
/// soil_hysteretic.
#[test]
fn valgrind_lifecycle() {
    for contact in ["soil", "soil_hysteretic"] {
        let mut inst = instantiate(&format!("vg_{contact}"));
        assert_eq!(
            inst.set_debug_logging(true, &[]),
            Status::Ok,
            "{contact}: fmi2SetDebugLogging: {:?}",
            inst.logs()
        );
        let cm = enum_value("contact_model", contact);
        assert_eq!(inst.set_integer(&[vr("contact_model")], &[cm]), Status::Ok);
        assert_eq!(
            inst.setup_experiment(Some(1e-4), 0.0, Some(10.0)),
            Status::Ok
        );
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(
            inst.exit_initialization_mode(),
            Status::Ok,
            "{:?}",
            inst.logs()
        );
        run_steps(&mut inst, 0, 2000);
        let state: FmuState = inst.get_fmu_state().expect("fmi2GetFMUstate");
        let at_2 = snapshot_outputs(&inst);
        let first = run_steps(&mut inst, 2000, 2200);
        assert_eq!(inst.set_fmu_state(&state), Status::Ok);
        assert_eq!(snapshot_outputs(&inst), at_2, "{contact}: restore");
        let bytes = inst
            .serialize_fmu_state(&state)
            .expect("fmi2SerializeFMUstate");
        let copy = inst
            .deserialize_fmu_state(&bytes)
            .expect("fmi2DeSerializeFMUstate");
        assert_eq!(inst.set_fmu_state(&copy), Status::Ok);
        let again = run_steps(&mut inst, 2000, 2200);
        assert_same(
            &format!("{contact}: valgrind lifecycle"),
            &first,
            &again,
            2000,
        );
        // A state left unfreed must be released by fmi2FreeInstance (valgrind checks that).
        assert_eq!(inst.free_fmu_state(state), Status::Ok);
        assert_clean_log(&inst, contact);
        // The error path: an unknown value reference is refused with a log line.
        let bad = model().unused_vr(Base::Real);
        assert_eq!(inst.set_real(&[bad], &[1.0]), Status::Error);
        assert!(
            inst.take_logs().iter().any(|r| r.status == Status::Error),
            "{contact}: the refused call logged nothing"
        );
        assert_eq!(inst.terminate(), Status::Ok);
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.set_integer(&[vr("contact_model")], &[cm]), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        run_steps(&mut inst, 0, 100);
        assert_eq!(inst.terminate(), Status::Ok);
        assert_clean_log(&inst, contact);
        // `copy` is still allocated: fmi2FreeInstance must release it.
        inst.free_instance();
    }
}
