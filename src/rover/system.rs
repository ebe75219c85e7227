//! The rover as a system of FMUs (`LunarRover.ssp`): one `LunarRoverChassis` and four
//! `LunarRoverCorner`s, force/displacement coupled: the chassis gives each corner its
//! attachment point's height and velocity (`z_XX`, `v_XX` to `z_a`, `v_a`), each corner gives
//! the chassis its suspension's force (`F` to `F_XX`), all deviations from static, so that a
//! master starting them at zero starts at the exact static equilibrium. Every Real and Integer
//! parameter of the five FMUs comes from one [`RoverSetup`], which also gives the monolithic
//! reference ([`super::Rover`]) the same vehicle: no master can connect a parameter to
//! another, so the SSD binds each one. Enumerations cannot be bound (ecos sets none), so a
//! setup whose enumerations differ from the tables' defaults has no SSD.

use super::body::{Body, CORNERS};
use super::{RoverParams, Tracks};
use crate::model_description::rover_chassis::Params as ChassisParams;
use crate::model_description::rover_corner::{Params as CornerParams, TABLE as CORNER_TABLE};
use crate::table_params::TableParams;
use model_description::system::{Component, Connection, ParamValue, System};
use model_description::table::{BaseKind, Causality};

/// modelIdentifier of the chassis FMU.
pub const CHASSIS_IDENTIFIER: &str = "LunarRoverChassis";
/// modelIdentifier of the corner FMU.
pub const CORNER_IDENTIFIER: &str = CORNER_TABLE.model_identifier;
/// Name of the chassis component.
pub const CHASSIS: &str = "chassis";
/// Name of the SSD's parameter set (ecos applies a set when `init` names it).
pub const PARAMETER_SET: &str = "rover";

/// The vehicle and its run.
#[derive(Clone, Debug)]
pub struct RoverSetup {
    /// The chassis' parameters (the body, the seats, the force prediction, the step).
    pub chassis: ChassisParams,
    /// The corners' parameters (each corner's `m1`, `x_offset` and `track` are set per corner
    /// from the chassis: a quarter of its mass, the wheelbase, the side).
    pub corner: CornerParams,
    /// Stop time of the SSD's DefaultExperiment, s.
    pub stop: f64,
}

impl Default for RoverSetup {
    /// The LRV-class body with the chassis' force prediction (stable at 10 ms and 1.5 to 2.8
    /// times more accurate at 1 ms than held forces with this light body, measured in the
    /// README) on four default corners (class C road at 10 km/h), for 10 s.
    fn default() -> RoverSetup {
        RoverSetup {
            chassis: ChassisParams::default(),
            corner: CornerParams::default(),
            stop: 10.0,
        }
    }
}

impl RoverSetup {
    /// The body.
    pub fn body(&self) -> Body {
        self.chassis.body()
    }

    /// The same rover with the decoupled body ([`Body::decoupled`]).
    pub fn decoupled(&self) -> RoverSetup {
        let b = self.body().decoupled();
        let mut s = self.clone();
        s.chassis.i_pitch = b.pitch_inertia;
        s.chassis.i_roll = b.roll_inertia;
        s
    }

    /// The same rover with the chassis' force prediction on (the corners' k and c) or off
    /// (the forces held over each step).
    pub fn with_force_prediction(&self, on: bool) -> RoverSetup {
        let mut s = self.clone();
        let c = self.corner_params(0);
        (s.chassis.k_coupling, s.chassis.c_coupling) = if on { (c.k, c.c) } else { (0.0, 0.0) };
        s
    }

    /// The parameters of corner `i` (FL, FR, RL, RR): the body's share as m1, the rear
    /// corners a wheelbase behind, the right ones on the right track.
    pub fn corner_params(&self, i: usize) -> CornerParams {
        CornerParams {
            m1: self.body().mass / 4.0,
            x_offset: if i < 2 { 0.0 } else { -self.body().wheelbase },
            track: (i % 2) as i32,
            ..self.corner.clone()
        }
    }

    /// The monolithic rover of the same vehicle (independent left and right tracks, the
    /// corners' default speed and slip).
    pub fn monolithic(&self) -> RoverParams {
        let inputs = crate::model_description::rover_corner::Inputs::default();
        RoverParams {
            corner: self.corner_params(0).spec(),
            body: self.body(),
            tracks: Tracks::Independent,
            speed: inputs.v,
            slip: inputs.s,
        }
    }

    /// The system: the chassis and the corners FL, FR, RL, RR with every Real and Integer
    /// parameter bound (set [`PARAMETER_SET`]), and the twelve connections. An error names an
    /// Enumeration parameter that differs from its default (it cannot be bound).
    pub fn system(&self) -> Result<System, String> {
        let chassis = Component {
            name: CHASSIS.into(),
            identifier: CHASSIS_IDENTIFIER,
            parameter_sets: vec![(PARAMETER_SET.into(), bindings(&self.chassis)?)],
            recorded: [
                "heave",
                "pitch",
                "roll",
                "a_seat_L",
                "a_seat_R",
                "a_w_rms_L",
                "a_w_rms_R",
            ]
            .map(String::from)
            .to_vec(),
        };
        let mut components = vec![chassis];
        let mut connections = Vec::new();
        for (i, name) in CORNERS.iter().enumerate() {
            components.push(Component {
                name: name.to_string(),
                identifier: CORNER_IDENTIFIER,
                parameter_sets: vec![(PARAMETER_SET.into(), bindings(&self.corner_params(i))?)],
                recorded: ["Fz", "y2", "q", "X"].map(String::from).to_vec(),
            });
            let link = |from: (&str, String), to: (&str, String)| Connection {
                from: (from.0.to_string(), from.1),
                to: (to.0.to_string(), to.1),
            };
            connections.push(link((CHASSIS, format!("z_{name}")), (name, "z_a".into())));
            connections.push(link((CHASSIS, format!("v_{name}")), (name, "v_a".into())));
            connections.push(link((name, "F".into()), (CHASSIS, format!("F_{name}"))));
        }
        Ok(System {
            name: "LunarRover".into(),
            components,
            connections,
            experiment: (0.0, self.stop),
        })
    }
}

/// Every Real and Integer parameter of `params`, by name; an error for an Enumeration that
/// is not at its default.
fn bindings<P: TableParams>(params: &P) -> Result<Vec<(String, ParamValue)>, String> {
    let defaults = P::default();
    let mut out = Vec::new();
    for (i, v) in P::VARIABLES.iter().enumerate() {
        if v.causality != Causality::Parameter {
            continue;
        }
        match (v.kind(), &v.base) {
            (BaseKind::Real, _) => out.push((
                v.name.to_string(),
                ParamValue::Real(params.real(i).ok_or("unbound Real (internal error)")?),
            )),
            (_, model_description::table::BaseType::Enumeration(_)) => {
                if params.integer(i) != defaults.integer(i) {
                    return Err(format!(
                        "{} = {:?}: an Enumeration cannot be bound in the SSD (ecos sets none); only its default {:?} can be used",
                        v.name,
                        params.integer(i),
                        defaults.integer(i)
                    ));
                }
            }
            _ => out.push((
                v.name.to_string(),
                ParamValue::Integer(
                    params
                        .integer(i)
                        .ok_or("unbound Integer (internal error)")?,
                ),
            )),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::rover_chassis::TABLE as CHASSIS_TABLE;

    fn bound(sys: &System, component: &str) -> Vec<(String, ParamValue)> {
        sys.parameters(sys.component(component).unwrap(), PARAMETER_SET)
    }

    #[test]
    fn the_system_and_the_monolithic_rover_are_the_same_vehicle() {
        let setup = RoverSetup::default();
        let mono = setup.monolithic();
        let sys = setup.system().expect("system");
        assert_eq!(sys.components.len(), 5);
        assert_eq!(sys.connections.len(), 12);
        // Every Real and Integer parameter of both tables is bound, with the setup's value.
        let count = |t: &model_description::table::ModelTable| {
            t.variables
                .iter()
                .filter(|v| {
                    v.causality == Causality::Parameter
                        && !matches!(v.base, model_description::table::BaseType::Enumeration(_))
                })
                .count()
        };
        assert_eq!(bound(&sys, CHASSIS).len(), count(&CHASSIS_TABLE));
        for (i, name) in CORNERS.iter().enumerate() {
            let b = bound(&sys, name);
            assert_eq!(b.len(), count(&CORNER_TABLE), "{name}");
            let p = setup.corner_params(i);
            let (x_offset, track) = mono.corner_placement(i);
            assert_eq!(p.x_offset, x_offset, "{name}");
            assert_eq!(
                p.track == 1,
                track == super::super::corner::Track::Right,
                "{name}"
            );
            // The corner is the monolithic rover's, but for its place.
            assert_eq!(p.spec(), mono.corner_spec(), "{name}");
            for (n, v) in &b {
                let j = CORNER_TABLE
                    .variables
                    .iter()
                    .position(|w| w.name == n)
                    .unwrap();
                let want = match v {
                    ParamValue::Real(x) => p.real(j) == Some(*x),
                    ParamValue::Integer(k) => p.integer(j) == Some(*k),
                };
                assert!(want, "{name}.{n} = {v:?}");
            }
        }
        assert_eq!(mono.body, setup.body());
    }

    #[test]
    fn a_non_default_enumeration_has_no_ssd_and_the_variants_are_what_they_say() {
        let mut setup = RoverSetup::default();
        setup.corner.road_class = crate::road::RoadClass::E;
        let e = setup.system().unwrap_err();
        assert!(e.contains("road_class") && e.contains("Enumeration"), "{e}");
        let d = RoverSetup::default().decoupled().body();
        assert_eq!(d.roll_inertia, d.mass * (d.track / 2.0) * (d.track / 2.0));
        let held = RoverSetup::default().with_force_prediction(false);
        assert_eq!(
            (held.chassis.k_coupling, held.chassis.c_coupling),
            (0.0, 0.0)
        );
        let on = held.with_force_prediction(true);
        assert_eq!(
            (on.chassis.k_coupling, on.chassis.c_coupling),
            (6260.0, 5753.0)
        );
    }
}
