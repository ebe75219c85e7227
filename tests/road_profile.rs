//! `RoadProfile.fmu`, the workspace's second FMU, through the importer on its packaged binary:
//! its road is the quarter car's road, its distance is exact, `x_offset` moves the wheel along
//! the same road, the generic FMI layer enforces its own table (ranges, variabilities, GUID,
//! states), it drives a quarter car whose `road_method` is external as a master couples
//! them, and it refuses Model Exchange (its binary loads without the ME functions).

mod common;

use common::fmu::{load_road_profile, road_profile_dir};
use common::run::{Value, enum_value, errors, expect_ok, initialized, set};
use fmi2_importer::{Instance, Status};
use lunar_rover::model_description::road_profile::{GUID, vr};

type Inst = Instance<'static>;

fn resources() -> String {
    format!("file://{}/resources", road_profile_dir().display())
}

/// A road instance, parameters `ints`/`reals` set before initialisation, initialised at t = 0.
fn road(name: &str, ints: &[(u32, i32)], reals: &[(u32, f64)]) -> Inst {
    let mut r = Instance::instantiate(load_road_profile(), name, GUID, &resources(), false, false)
        .unwrap_or_else(|e| panic!("fmi2Instantiate of RoadProfile failed: {e}"));
    for &(v, x) in ints {
        let s = r.set_integer(&[v], &[x]);
        expect_ok(&r, s, "set integer");
    }
    for &(v, x) in reals {
        let s = r.set_real(&[v], &[x]);
        expect_ok(&r, s, "set real");
    }
    let s = r.setup_experiment(None, 0.0, None);
    expect_ok(&r, s, "fmi2SetupExperiment");
    let s = r.enter_initialization_mode();
    expect_ok(&r, s, "fmi2EnterInitializationMode");
    let s = r.exit_initialization_mode();
    expect_ok(&r, s, "fmi2ExitInitializationMode");
    r
}

fn get(inst: &Inst, vrs: &[u32]) -> Vec<f64> {
    inst.get_real(vrs)
        .unwrap_or_else(|s| panic!("fmi2GetReal returned {s}; log: {:?}", inst.logs()))
}

#[test]
fn its_road_is_the_quarter_cars_road_at_the_same_distance() {
    // Both with their defaults (ar1, class E, seed 1, 1 cm grid) and the same speed: at every
    // communication point the quarter car's position and road height are the road FMU's; and
    // for a rear wheel 2.5 m behind (the quarter car's X0, the road's x_offset) as well.
    for offset in [0.0, -2.5] {
        let mut qc = initialized("quarter", &[("X0", Value::Real(offset))]);
        let mut rp = road("road", &[], &[(vr::x_offset, offset)]);
        let (h, n) = (1e-3, 3000);
        for k in 0..n {
            let t = k as f64 * h;
            let s = qc.do_step(t, h, true);
            expect_ok(&qc, s, "quarter car step");
            let s = rp.do_step(t, h, true);
            expect_ok(&rp, s, "road step");
            let ours = get(&rp, &[vr::X, vr::q]);
            let theirs = common::run::read(&qc, &["X", "q"]);
            let wheel = ours[0] + offset;
            assert!(
                (wheel - theirs[0]).abs() <= 1e-12 * (1.0 + theirs[0].abs()),
                "offset {offset}, t = {}: wheel on the road at {wheel} vs quarter car X {}",
                t + h,
                theirs[0]
            );
            // The same position on the same road: the same height up to its slope times the
            // rounding of the position.
            assert!(
                (ours[1] - theirs[1]).abs() <= 1e-9,
                "offset {offset}, q at t = {}: road {} vs quarter car {}",
                t + h,
                ours[1],
                theirs[1]
            );
        }
    }
}

#[test]
fn distance_is_exact_and_the_offset_moves_the_wheel_along_the_same_road() {
    // v = 2 m/s, steps of 0.25 s: every distance is a multiple of 0.5 m, exact in binary. The
    // rear wheel (x_offset = -2.5 m) at t + 1.25 s is where the front one was at t.
    let front = &mut road("front", &[], &[(vr::v, 2.0)]);
    let rear = &mut road("rear", &[], &[(vr::v, 2.0), (vr::x_offset, -2.5)]);
    let (mut q_front, mut q_rear) = (Vec::new(), Vec::new());
    for k in 0..40 {
        let t = f64::from(k) * 0.25;
        for inst in [&mut *front, &mut *rear] {
            let s = inst.do_step(t, 0.25, true);
            expect_ok(inst, s, "step");
        }
        let f = get(front, &[vr::X, vr::q, vr::q_rate]);
        assert_eq!(f[0], 0.5 * f64::from(k + 1), "X after {} steps", k + 1);
        assert!(f[1].is_finite() && f[2].is_finite());
        q_front.push(f[1]);
        q_rear.push(get(rear, &[vr::q])[0]);
    }
    for k in 0..35 {
        assert_eq!(q_rear[k + 5].to_bits(), q_front[k].to_bits(), "step {k}");
    }
    // A different seed is a different road.
    let other = &mut road("other", &[(vr::seed, 2)], &[(vr::v, 2.0)]);
    let s = other.do_step(0.0, 0.25, true);
    expect_ok(other, s, "step");
    assert_ne!(get(other, &[vr::q])[0], q_front[0]);
}

#[test]
fn its_own_table_is_enforced() {
    let lib = load_road_profile();
    // Another FMU's GUID is refused.
    let qc_guid = lunar_rover::model_description::GUID;
    assert!(Instance::instantiate(lib, "wrong_guid", qc_guid, &resources(), false, false).is_err());
    let mut r = Instance::instantiate(lib, "table", GUID, &resources(), false, false)
        .expect("instantiates");
    // Declared ranges: v in [0, 30], dx_road in [1e-3, 1].
    assert_eq!(r.set_real(&[vr::v], &[31.0]), Status::Error);
    assert_eq!(r.set_real(&[vr::dx_road], &[1e-4]), Status::Error);
    assert_eq!(r.set_real(&[vr::v], &[f64::NAN]), Status::Error);
    let logs = r.take_logs();
    assert!(
        logs.iter()
            .any(|l| l.message.contains("dx_road") && l.message.contains("0.0001")),
        "{logs:?}"
    );
    // A road in time is not a road in distance: its method's type has no such item, so the
    // quarter car's time_filter value is refused, naming the variable, and the instance goes
    // on with its valid road.
    let time_filter = enum_value("road_method", "time_filter");
    assert_eq!(
        r.set_integer(&[vr::road_method], &[time_filter]),
        Status::Error
    );
    let logs = r.take_logs();
    assert!(
        errors(&logs)
            .iter()
            .any(|l| l.message.contains("road_method") && l.message.contains("ProfileMethod")),
        "{logs:?}"
    );
    let s = r.setup_experiment(None, 0.0, None);
    expect_ok(&r, s, "fmi2SetupExperiment");
    let s = r.enter_initialization_mode();
    expect_ok(&r, s, "fmi2EnterInitializationMode");
    assert_eq!(r.get_integer(&[vr::road_method]), Ok(vec![1]));
    assert_eq!(
        r.get_real(&[vr::v, vr::dx_road]),
        Ok(vec![2.7777777777777777, 0.01])
    );
    // Fixed parameters cannot change once running; the input can.
    let mut r = road("running", &[], &[]);
    assert_eq!(r.set_integer(&[vr::seed], &[3]), Status::Error);
    assert_eq!(r.set_real(&[vr::x_offset], &[1.0]), Status::Error);
    assert_eq!(r.set_real(&[vr::v], &[5.0]), Status::Ok);
    // Unknown value references.
    assert!(r.get_real(&[vr::q_rate + 1]).is_err());
}

#[test]
fn states_round_trip_and_serialise() {
    let mut r = road("states", &[], &[]);
    for k in 0..10 {
        let s = r.do_step(f64::from(k) * 0.01, 0.01, true);
        expect_ok(&r, s, "step");
    }
    let saved = r.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = r
        .serialize_fmu_state(&saved)
        .expect("fmi2SerializeFMUstate");
    let mut ahead = Vec::new();
    for k in 10..20 {
        let s = r.do_step(f64::from(k) * 0.01, 0.01, true);
        expect_ok(&r, s, "step");
        ahead.push(get(&r, &[vr::X, vr::q, vr::q_rate]));
    }
    // Back to the saved state, and from its serialised bytes in a fresh instance: the same run.
    let s = r.set_fmu_state(&saved);
    expect_ok(&r, s, "fmi2SetFMUstate");
    let mut fresh = road("fresh", &[], &[]);
    let restored = fresh
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    let s = fresh.set_fmu_state(&restored);
    expect_ok(&fresh, s, "fmi2SetFMUstate");
    for inst in [&mut r, &mut fresh] {
        for (i, k) in (10..20).enumerate() {
            let s = inst.do_step(f64::from(k) * 0.01, 0.01, true);
            expect_ok(inst, s, "step");
            assert_eq!(get(inst, &[vr::X, vr::q, vr::q_rate]), ahead[i], "step {k}");
        }
    }
    // A corrupted buffer is refused.
    let mut bad = bytes.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x40;
    assert!(fresh.deserialize_fmu_state(&bad).is_err());
    // The quarter car's state is not a road's.
    let mut qc = initialized("qc_state", &[]);
    let qs = qc.get_fmu_state().expect("state");
    let qbytes = qc.serialize_fmu_state(&qs).expect("bytes");
    assert!(fresh.deserialize_fmu_state(&qbytes).is_err());
    for (inst, st) in [(&mut r, saved), (&mut fresh, restored)] {
        let s = inst.free_fmu_state(st);
        expect_ok(inst, s, "fmi2FreeFMUstate");
    }
    let s = qc.free_fmu_state(qs);
    expect_ok(&qc, s, "fmi2FreeFMUstate");
}

#[test]
fn it_drives_a_quarter_car_as_a_master_couples_them() {
    // road.q -> quarter.q_ext with the quarter car's road_method external, both at the same
    // speed, 1 ms communication steps for 5 s: the quarter car rolls over the road FMU's road.
    let external = enum_value("road_method", "external");
    let mut qc = initialized("coupled", &[("road_method", Value::Int(external))]);
    let mut own = initialized("own_road", &[]);
    let mut rp = road("source", &[], &[]);
    let (h, n) = (1e-3, 5000);
    let (mut sq_coupled, mut sq_own, mut max_dq) = (0.0, 0.0, 0.0_f64);
    let mut own_q_before = common::run::read(&own, &["q"])[0];
    for k in 0..n {
        let t = k as f64 * h;
        let q = get(&rp, &[vr::q])[0];
        let s = set(&mut qc, "q_ext", Value::Real(q));
        expect_ok(&qc, s, "set q_ext");
        for (inst, what) in [(&mut qc, "coupled"), (&mut own, "own road")] {
            let s = inst.do_step(t, h, true);
            expect_ok(inst, s, what);
        }
        let s = rp.do_step(t, h, true);
        expect_ok(&rp, s, "road step");
        let c = common::run::read(&qc, &["q", "a1"]);
        let o = common::run::read(&own, &["q", "a1"]);
        assert!(c.iter().all(|x| x.is_finite()), "t = {t}: {c:?}");
        assert_eq!(c[0], q, "the coupled car's road is the input at t = {t}");
        // The input is held over the step: the coupled car's road at t + h is its own road
        // at t, one step behind.
        max_dq = max_dq.max((c[0] - own_q_before).abs());
        own_q_before = o[0];
        sq_coupled += c[1] * c[1];
        sq_own += o[1] * o[1];
    }
    assert!(max_dq < 1e-9, "largest road difference {max_dq} m");
    // The quarter car takes an external road as held over the step with zero rate (a
    // staircase), so its ride differs from the one on its own road (MODEL.md 3: the soil's
    // damping sees the road rate); here only that it runs, on the road it is given.
    assert!(sq_coupled > 0.0 && sq_own > 0.0);
}

#[test]
fn road_profile_loads_without_model_exchange_and_refuses_it() {
    let lib = load_road_profile();
    println!(
        "RoadProfile: ME functions missing from the binary: {:?}",
        lib.missing_model_exchange_functions()
    );
    let (uri, guid) = (resources(), GUID);
    let r = Instance::instantiate_model_exchange(lib, "road_me", guid, &uri, false, false);
    assert!(r.is_err(), "RoadProfile accepted fmi2ModelExchange");
    // The CS instance still works.
    let mut cs = Instance::instantiate(lib, "road_cs", guid, &uri, false, false)
        .unwrap_or_else(|e| panic!("RoadProfile CS: {e}"));
    assert_eq!(cs.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(cs.enter_initialization_mode(), Status::Ok);
    assert_eq!(cs.exit_initialization_mode(), Status::Ok);
    assert_eq!(cs.do_step(0.0, 1e-3, true), Status::Ok);
}
