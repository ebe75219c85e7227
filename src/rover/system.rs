//! The rover as a system of FMUs (`LunarRover.ssp`): one `LunarRoverChassis` and four
//! `LunarRoverCorner`s, force/displacement coupled: the chassis gives each corner its
//! attachment point's height and velocity (`z_XX`, `v_XX` to `z_a`, `v_a`), each corner gives
//! the chassis its suspension's force (`F` to `F_XX`), all deviations from static, so that a
//! master starting them at zero starts at the exact static equilibrium. Every number of the
//! five FMUs' parameters comes from one [`RoverSetup`], which also gives the monolithic
//! reference ([`super::Rover`]) the same vehicle: no master can connect a parameter to
//! another, so the SSD binds each one.

use super::body::{Body, CORNERS};
use super::{RoverParams, Tracks};
use crate::model_description::rover_corner::{Params as CornerParams, TABLE as CORNER_TABLE};
use model_description::system::{Component, Connection, ParamValue, System};

/// modelIdentifier of the chassis FMU.
pub const CHASSIS_IDENTIFIER: &str = "LunarRoverChassis";
/// modelIdentifier of the corner FMU.
pub const CORNER_IDENTIFIER: &str = CORNER_TABLE.model_identifier;
/// Name of the chassis component.
pub const CHASSIS: &str = "chassis";
/// Name of the SSD's parameter set of the setup (ecos applies a set when `init` names it).
pub const PARAMETER_SET: &str = "rover";
/// Name of the SSD's parameter set of the same rover with the decoupled body.
pub const DECOUPLED_SET: &str = "rover_decoupled";

/// The vehicle and its run.
#[derive(Clone, Debug)]
pub struct RoverSetup {
    /// The body.
    pub body: Body,
    /// The corners' parameters (each corner's position and track are set per corner; `m1`
    /// is replaced by a quarter of the body's mass).
    pub corner: CornerParams,
    /// Whether the chassis predicts the corner forces over a step from its own motion with
    /// the corners' k and c (`k_coupling`, `c_coupling`; otherwise 0: the forces are held).
    pub force_prediction: bool,
    /// Stop time of the SSD's DefaultExperiment, s.
    pub stop: f64,
}

impl Default for RoverSetup {
    /// The LRV-class body on four default corners (class C road at 10 km/h), with the
    /// chassis' force prediction (stable at 10 ms and 2 to 3 times more accurate at 1 ms than
    /// held forces with this light body, measured in the README), for 10 s.
    fn default() -> RoverSetup {
        RoverSetup {
            body: Body::default(),
            corner: CornerParams::default(),
            force_prediction: true,
            stop: 10.0,
        }
    }
}

impl RoverSetup {
    /// The corners' parameters with the body's share as m1.
    pub fn corner_params(&self) -> CornerParams {
        CornerParams {
            m1: self.body.mass / 4.0,
            ..self.corner.clone()
        }
    }

    /// The monolithic rover of the same vehicle (independent left and right tracks, the
    /// corners' default speed and slip).
    pub fn monolithic(&self) -> RoverParams {
        let inputs = crate::model_description::rover_corner::Inputs::default();
        RoverParams {
            corner: self.corner_params().quarter_car(),
            body: self.body,
            tracks: Tracks::Independent,
            speed: inputs.v,
            slip: inputs.s,
        }
    }

    /// The parameters of each component, the chassis first, then FL, FR, RL, RR.
    fn parameters(&self) -> Vec<Vec<(String, ParamValue)>> {
        let b = &self.body;
        let c = self.corner_params();
        let (k_coupling, c_coupling) = if self.force_prediction {
            (c.k, c.c)
        } else {
            (0.0, 0.0)
        };
        let real = |n: &str, v: f64| (n.to_string(), ParamValue::Real(v));
        let mut all = vec![vec![
            real("M", b.mass),
            real("I_pitch", b.pitch_inertia),
            real("I_roll", b.roll_inertia),
            real("wheelbase", b.wheelbase),
            real("track", b.track),
            real("k_coupling", k_coupling),
            real("c_coupling", c_coupling),
        ]];
        for i in 0..4 {
            let x_offset = if i < 2 { 0.0 } else { -b.wheelbase };
            all.push(vec![
                real("m1", c.m1),
                real("k", c.k),
                real("c", c.c),
                real("X0", c.x_start),
                real("x_offset", x_offset),
                ("seed".into(), ParamValue::Integer(c.seed)),
                ("track".into(), ParamValue::Integer(i % 2)),
            ]);
        }
        all
    }

    /// The system: the chassis and the corners FL, FR, RL, RR, the twelve connections, and
    /// two parameter sets: [`PARAMETER_SET`] of this setup and [`DECOUPLED_SET`], the same with
    /// the decoupled body ([`Body::decoupled`]).
    pub fn system(&self) -> System {
        let decoupled = RoverSetup {
            body: Body::decoupled(self.body.mass),
            ..self.clone()
        };
        let mut sets: Vec<_> = self
            .parameters()
            .into_iter()
            .zip(decoupled.parameters())
            .map(|(own, dec)| {
                vec![
                    (PARAMETER_SET.to_string(), own),
                    (DECOUPLED_SET.to_string(), dec),
                ]
            })
            .collect();
        let chassis = Component {
            name: CHASSIS.into(),
            identifier: CHASSIS_IDENTIFIER,
            parameter_sets: sets.remove(0),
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
        for (name, parameter_sets) in CORNERS.iter().zip(sets) {
            components.push(Component {
                name: name.to_string(),
                identifier: CORNER_IDENTIFIER,
                parameter_sets,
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
        System {
            name: "LunarRover".into(),
            components,
            connections,
            experiment: (0.0, self.stop),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_system_and_the_monolithic_rover_are_the_same_vehicle() {
        let setup = RoverSetup::default();
        let mono = setup.monolithic();
        let sys = setup.system();
        assert_eq!(sys.components.len(), 5);
        assert_eq!(sys.connections.len(), 12);
        for (i, comp) in sys.components[1..].iter().enumerate() {
            let (x_offset, track) = mono.corner_placement(i);
            let own = sys.parameters(comp, PARAMETER_SET);
            let get = |n: &str| {
                own.iter()
                    .find(|(m, _)| m == n)
                    .map(|(_, v)| *v)
                    .expect("bound")
            };
            assert_eq!(get("x_offset"), ParamValue::Real(x_offset), "{}", comp.name);
            let right = matches!(track, super::super::corner::Track::Right);
            assert_eq!(
                get("track"),
                ParamValue::Integer(right as i32),
                "{}",
                comp.name
            );
            assert_eq!(get("m1"), ParamValue::Real(mono.body.mass / 4.0));
            assert_eq!(get("k"), ParamValue::Real(mono.corner.k));
            assert_eq!(get("c"), ParamValue::Real(mono.corner.c));
        }
        assert_eq!(mono.corner_params().m1, setup.corner_params().m1);
    }
}
