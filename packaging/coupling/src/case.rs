//! The cases of the study: the road (the class C road of the SSPs, or one bump under the front
//! left wheel), the body (the LRV-class body or the decoupled one) and the contact (soil or
//! rigid), each a [`RoverSetup`] so that every design and the monolithic reference run the
//! same vehicle.

use lunar_rover::math;
use lunar_rover::model_description::enums::{CornerContactModel, CornerRoadMethod};
use lunar_rover::model_description::rover_corner::Inputs as CornerInputs;
use lunar_rover::rover::corner::Corner;
use lunar_rover::rover::system::RoverSetup;

/// Height of the bump, m.
pub const BUMP_HEIGHT: f64 = 0.05;
/// Length of the bump along the road, m.
pub const BUMP_LENGTH: f64 = 0.5;
/// Where the bump starts, the front left wheel's distance along its track, m.
pub const BUMP_START: f64 = 1.0;
/// Duration of the bump case, s (the wheel reaches the bump at 0.36 s; the body's modes have
/// decayed well before 4 s).
pub const BUMP_STOP: f64 = 4.0;

/// The road.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Road {
    /// The corners' own road: class C, independent left and right tracks (the SSPs').
    ClassC,
    /// Flat roads, and a cosine bump of [`BUMP_HEIGHT`] and [`BUMP_LENGTH`] under the front
    /// left wheel only (road method external, the height given at every evaluation).
    Bump,
}

/// The body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// The Apollo LRV-class body (`RoverSetup::default()`).
    Lrv,
    /// The decoupled body (`RoverSetup::decoupled()`).
    Decoupled,
}

/// The contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    /// Bekker soil (the corners' default).
    Soil,
    /// The stiff rigid contact.
    Rigid,
}

/// One case of the study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Case {
    /// The road.
    pub road: Road,
    /// The body.
    pub body: BodyKind,
    /// The contact.
    pub contact: ContactKind,
    /// Standing still (speed 0) instead of driving at the corners' default speed: the check
    /// of the static start.
    pub standing: bool,
}

impl Case {
    /// Every case, the main one (class C, LRV body, soil) first.
    pub fn all() -> Vec<Case> {
        let mut out = Vec::new();
        for road in [Road::ClassC, Road::Bump] {
            for body in [BodyKind::Lrv, BodyKind::Decoupled] {
                for contact in [ContactKind::Soil, ContactKind::Rigid] {
                    out.push(Case {
                        road,
                        body,
                        contact,
                        standing: false,
                    });
                }
            }
        }
        out
    }

    /// The LRV-class rover standing still on the flat road with `contact`.
    pub fn standing(contact: ContactKind) -> Case {
        Case {
            road: Road::Bump,
            body: BodyKind::Lrv,
            contact,
            standing: true,
        }
    }

    /// A short label, e.g. `class C 10 km/h / LRV body / soil`.
    pub fn label(&self) -> String {
        format!(
            "{}{} / {} / {}",
            if self.standing { "standing, " } else { "" },
            match self.road {
                Road::ClassC => "class C 10 km/h",
                Road::Bump => "50 mm bump FL",
            },
            match self.body {
                BodyKind::Lrv => "LRV body",
                BodyKind::Decoupled => "decoupled body",
            },
            match self.contact {
                ContactKind::Soil => "soil",
                ContactKind::Rigid => "rigid",
            }
        )
    }

    /// The vehicle: the SSPs' setup with this body, contact and road.
    pub fn setup(&self) -> RoverSetup {
        let mut s = match self.body {
            BodyKind::Lrv => RoverSetup::default(),
            BodyKind::Decoupled => RoverSetup::default().decoupled(),
        };
        s.corner.contact_model = match self.contact {
            ContactKind::Soil => CornerContactModel::Soil,
            ContactKind::Rigid => CornerContactModel::Rigid,
        };
        if self.road == Road::Bump {
            s.corner.road_method = CornerRoadMethod::External;
            s.stop = BUMP_STOP;
        }
        s
    }

    /// Duration, s (1 s standing).
    pub fn stop(&self) -> f64 {
        if self.standing {
            1.0
        } else {
            self.setup().stop
        }
    }

    /// The four corners FL, FR, RL, RR of the vehicle, each at its static equilibrium.
    pub fn corners(&self) -> [Corner; 4] {
        let setup = self.setup();
        let u = CornerInputs::default();
        std::array::from_fn(|i| {
            setup
                .corner_params(i)
                .corner((0.0, u.s))
                .expect("the study's corners are valid")
        })
    }

    /// The forward speed (m/s) and the slip of every corner (the corners' default inputs).
    pub fn drive(&self) -> (f64, f64) {
        let u = CornerInputs::default();
        (if self.standing { 0.0 } else { u.v }, u.s)
    }

    /// Sets corner `i`'s road for an evaluation at time `t` s with the vehicle's reference
    /// point at `x` m and speed `v` m/s: on the bump road, the height and rate under the wheel
    /// (the class C road is the corner's own and needs nothing).
    pub fn prepare_road(&self, corner: &mut Corner, i: usize, t: f64, x: f64, v: f64) {
        if self.road == Road::Bump && i == 0 {
            let (q, slope) = bump(corner.wheel_position(x));
            corner.set_road_sample(q, slope * v, t);
        }
    }
}

/// Height (m) and slope of the bump road at distance `x` m: `H (1 - cos(2 pi (x - x0)/L))/2`
/// on `[x0, x0 + L]`, zero elsewhere (continuous with its slope).
pub fn bump(x: f64) -> (f64, f64) {
    let u = (x - BUMP_START) / BUMP_LENGTH;
    if !(0.0..=1.0).contains(&u) {
        return (0.0, 0.0);
    }
    let w = 2.0 * std::f64::consts::PI;
    (
        0.5 * BUMP_HEIGHT * (1.0 - math::cos(w * u)),
        0.5 * BUMP_HEIGHT * w / BUMP_LENGTH * math::sin(w * u),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bump_is_smooth_and_as_high_as_said() {
        assert_eq!(bump(BUMP_START - 0.1), (0.0, 0.0));
        assert!((bump(BUMP_START + BUMP_LENGTH / 2.0).0 - BUMP_HEIGHT).abs() < 1e-15);
        // The slope is the derivative of the height.
        let (x, e) = (BUMP_START + 0.13, 1e-6);
        let d = (bump(x + e).0 - bump(x - e).0) / (2.0 * e);
        assert!((d - bump(x).1).abs() < 1e-8, "{d} {}", bump(x).1);
    }

    #[test]
    fn every_case_builds_its_corners() {
        for case in Case::all() {
            let c = case.corners();
            assert!(c[0].static_height() > 0.0, "{}", case.label());
        }
    }
}
