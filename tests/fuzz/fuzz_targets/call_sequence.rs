//! Sequences of FMI calls decoded from the fuzzer's bytes: setters and getters of every base
//! type with valid and invalid value references and special or arbitrary values, steps with
//! right and wrong communication points and sizes, FMU states (get, set, serialise and
//! deserialise, also resealed after a mutation), reset, experiment set-up, initialisation and
//! termination, from a fresh or an initialised instance of any contact model and road method.
//! The oracles are those of `lunar_rover_fuzz` (checked after every call).

#![no_main]

use fmi2::export::functions::*;
use libfuzzer_sys::fuzz_target;
use lunar_rover::fmu::quarter_car::LunarRoverQuarterCar as M;
use lunar_rover::model_description::BaseKind;
use lunar_rover_fuzz::{Bytes, Fmu, SPECIAL_REALS, STEP_SIZES, payload_of, sealed, vr, vrs_of};

/// A value reference of `kind` (mostly), of another kind, or any number.
fn pick_vr(b: &mut Bytes, kind: BaseKind) -> u32 {
    let sel = b.u8();
    let own = vrs_of(kind);
    match sel % 8 {
        0 => u32::from_le_bytes(b.array()),
        1 => {
            let other = [BaseKind::Real, BaseKind::Integer, BaseKind::Boolean]
                .into_iter()
                .filter(|k| *k != kind)
                .flat_map(vrs_of)
                .collect::<Vec<_>>();
            other[usize::from(b.u8()) % other.len()]
        }
        _ => own[usize::from(b.u8()) % own.len()],
    }
}

fn pick_real(b: &mut Bytes) -> f64 {
    match b.u8() % 3 {
        0 => f64::from_le_bytes(b.array()),
        1 => SPECIAL_REALS[usize::from(b.u8()) % SPECIAL_REALS.len()],
        // Scaled start-like magnitudes.
        _ => f64::from(i16::from_le_bytes(b.array())) * 10f64.powi(i32::from(b.u8() % 16) - 8),
    }
}

fn pick_int(b: &mut Bytes) -> i32 {
    match b.u8() % 3 {
        0 => i32::from_le_bytes(b.array()),
        _ => i32::from(b.u8() % 12) - 1,
    }
}

fn prelude(fmu: &Fmu, b: &mut Bytes) {
    let sel = b.u8();
    if sel.is_multiple_of(4) {
        return;
    }
    let contact = i32::from(sel / 4 % 3) + 1;
    let road = i32::from(sel / 12 % 4) + 1;
    let c = fmu.raw();
    let vrs = [vr("contact_model"), vr("road_method")];
    unsafe {
        fmu.checked(
            fmi2SetInteger::<M>(c, vrs.as_ptr(), 2, [contact, road].as_ptr()),
            "prelude",
        );
        fmu.checked(fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), "prelude");
        fmu.checked(fmi2EnterInitializationMode::<M>(c), "prelude");
        fmu.checked(fmi2ExitInitializationMode::<M>(c), "prelude");
    }
}

fn run(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mut fmu = Fmu::new();
    prelude(&fmu, &mut b);
    let c = fmu.raw();
    let mut ops = 0;
    while !b.is_empty() && ops < 64 {
        ops += 1;
        match b.u8() % 16 {
            0 | 1 => {
                let n = 1 + usize::from(b.u8() % 3);
                let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut b, BaseKind::Real)).collect();
                let vals: Vec<f64> = (0..n).map(|_| pick_real(&mut b)).collect();
                let s = unsafe { fmi2SetReal::<M>(c, vrs.as_ptr(), n, vals.as_ptr()) };
                fmu.checked(s, &format!("fmi2SetReal({vrs:?}, {vals:?})"));
            }
            2 => {
                let vrs = [pick_vr(&mut b, BaseKind::Integer)];
                let vals = [pick_int(&mut b)];
                let s = unsafe { fmi2SetInteger::<M>(c, vrs.as_ptr(), 1, vals.as_ptr()) };
                fmu.checked(s, &format!("fmi2SetInteger({vrs:?}, {vals:?})"));
            }
            3 => {
                let vrs = [pick_vr(&mut b, BaseKind::Boolean)];
                let vals = [i32::from(b.u8() % 2)];
                let s = unsafe { fmi2SetBoolean::<M>(c, vrs.as_ptr(), 1, vals.as_ptr()) };
                fmu.checked(s, "fmi2SetBoolean");
            }
            4 => {
                let n = 1 + usize::from(b.u8() % 5);
                let vrs: Vec<u32> = (0..n).map(|_| pick_vr(&mut b, BaseKind::Real)).collect();
                fmu.get_real(&vrs, &format!("fmi2GetReal({vrs:?})"));
            }
            5 => {
                let vrs = [pick_vr(&mut b, BaseKind::Integer)];
                let mut v = [0];
                let s = unsafe { fmi2GetInteger::<M>(c, vrs.as_ptr(), 1, v.as_mut_ptr()) };
                fmu.checked(s, "fmi2GetInteger");
            }
            6..=9 => {
                let now = fmu.time().unwrap_or(0.0);
                let t = match b.u8() % 6 {
                    0 => now + 1e-12,
                    1 => now + 0.5,
                    2 => f64::NAN,
                    _ => now,
                };
                let h = STEP_SIZES[usize::from(b.u8()) % STEP_SIZES.len()];
                fmu.do_step(t, h);
            }
            10 => {
                fmu.get_state();
            }
            11 => {
                if !fmu.states.is_empty() {
                    let st = fmu.states[usize::from(b.u8()) % fmu.states.len()];
                    let s = unsafe { fmi2SetFMUstate::<M>(c, st) };
                    fmu.checked(s, "fmi2SetFMUstate");
                }
            }
            12 => {
                // Serialise a state and read it back, as it is or with a few payload bytes
                // changed and the buffer resealed.
                let Some(bytes) = fmu.serialize(usize::from(b.u8())) else {
                    continue;
                };
                let edits = b.u8() % 4;
                if edits == 0 {
                    let (s, _) = fmu.deserialize(&bytes);
                    assert_eq!(s, 0, "a state serialised by this instance was refused");
                } else if let Some(p) = payload_of(&bytes) {
                    let mut p = p.to_vec();
                    for _ in 0..edits {
                        let at = usize::from(u16::from_le_bytes(b.array())) % p.len().max(1);
                        if let Some(x) = p.get_mut(at) {
                            *x = b.u8();
                        }
                    }
                    fmu.deserialize(&sealed(&p));
                }
            }
            13 => {
                let s = unsafe { fmi2Reset::<M>(c) };
                fmu.checked(s, "fmi2Reset");
            }
            14 => {
                let sel = b.u8();
                let s = unsafe {
                    fmi2SetupExperiment::<M>(
                        c,
                        i32::from(sel & 1),
                        1e-4,
                        0.0,
                        i32::from(sel & 2),
                        10.0,
                    )
                };
                fmu.checked(s, "fmi2SetupExperiment");
            }
            _ => {
                let s = unsafe {
                    match b.u8() % 3 {
                        0 => fmi2EnterInitializationMode::<M>(c),
                        1 => fmi2ExitInitializationMode::<M>(c),
                        _ => fmi2Terminate::<M>(c),
                    }
                };
                fmu.checked(s, "fmi2Enter/ExitInitializationMode/Terminate");
            }
        }
    }
}

fuzz_target!(|data: &[u8]| run(data));
