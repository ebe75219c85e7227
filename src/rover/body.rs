//! The rover's body as a rigid body in heave, pitch and roll on four suspension attachment
//! points: its geometry, the kinematics of the attachment points and the accelerations the
//! four suspension forces give it. Shared by the monolithic rover ([`super::Rover`]) and the
//! chassis FMU, so that both integrate the same equations.
//!
//! Axes (ISO 8855): x forward, y to the left, z up, rotations right-handed, small angles. So
//! the pitch `theta` is positive **nose down** and the roll `phi` positive **left side up**:
//! the point at (x, y) from the centre of gravity is at `z - x*theta + y*phi`.
//!
//! Every quantity is a deviation from static equilibrium: the body's weight is carried by the
//! corners' static suspension forces (each corner's share of the sprung mass), so at rest the
//! heave, pitch, roll and the suspension forces here are all zero. The centre of gravity is at
//! the middle of the wheelbase and of the track, so the four corners carry a quarter each.

use crate::error::ParamError;

/// Corners in the order front left, front right, rear left, rear right.
pub const CORNERS: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// Index of the heave z (m) in a [`BodyState`].
pub const HEAVE: usize = 0;
/// Index of the heave rate (m/s).
pub const HEAVE_RATE: usize = 1;
/// Index of the pitch theta (rad, nose down).
pub const PITCH: usize = 2;
/// Index of the pitch rate (rad/s).
pub const PITCH_RATE: usize = 3;
/// Index of the roll phi (rad, left side up).
pub const ROLL: usize = 4;
/// Index of the roll rate (rad/s).
pub const ROLL_RATE: usize = 5;

/// The body's state `[z, z', theta, theta', phi, phi']`, deviations from static, m, m/s, rad,
/// rad/s, rad, rad/s.
pub type BodyState = [f64; 6];

/// Sprung mass of an Apollo LRV-class rover, kg: the loaded LRV (210 kg empty, 650-700 kg
/// with two crew, tools and samples) less four wheels of 15 kg; the quarter car's m1 = 150 kg
/// per corner.
pub const LRV_SPRUNG_MASS: f64 = 600.0;
/// Wheelbase of the Apollo LRV (7.5 ft), m.
pub const LRV_WHEELBASE: f64 = 2.29;
/// Track of the Apollo LRV, wheel centre to wheel centre (6 ft), m.
pub const LRV_TRACK: f64 = 1.83;
/// Pitch moment of inertia of the loaded LRV-class body about its centre of gravity, kg*m^2:
/// an estimate (no published value): the chassis as a 3.0 m x 1.1 m plate of 150 kg, two crew
/// of 175 kg near the middle, 100 kg of payload at the ends.
pub const LRV_PITCH_INERTIA: f64 = 300.0;
/// Roll moment of inertia of the same body, kg*m^2 (estimate, as the pitch inertia).
pub const LRV_ROLL_INERTIA: f64 = 85.0;
/// Crew seat positions from the centre of gravity (left, right), m: an estimate, the two
/// seats side by side slightly aft of the middle.
pub const LRV_SEATS: [(f64, f64); 2] = [(-0.15, 0.33), (-0.15, -0.33)];

/// The rigid body and where its corners are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Sprung (body) mass M, kg.
    pub mass: f64,
    /// Pitch moment of inertia about the centre of gravity, kg*m^2.
    pub pitch_inertia: f64,
    /// Roll moment of inertia about the centre of gravity, kg*m^2.
    pub roll_inertia: f64,
    /// Wheelbase, m.
    pub wheelbase: f64,
    /// Track (wheel centre to wheel centre), m.
    pub track: f64,
}

impl Default for Body {
    /// The Apollo LRV-class body ([`LRV_SPRUNG_MASS`], [`LRV_PITCH_INERTIA`],
    /// [`LRV_ROLL_INERTIA`], [`LRV_WHEELBASE`], [`LRV_TRACK`]).
    fn default() -> Body {
        Body {
            mass: LRV_SPRUNG_MASS,
            pitch_inertia: LRV_PITCH_INERTIA,
            roll_inertia: LRV_ROLL_INERTIA,
            wheelbase: LRV_WHEELBASE,
            track: LRV_TRACK,
        }
    }
}

impl Body {
    /// The same mass and geometry with the inertias that make each corner move as a quarter
    /// car of sprung mass `mass / 4` when the left and right roads are the same:
    /// `mass*(wheelbase/2)^2` and `mass*(track/2)^2` (then a corner force without a warp part,
    /// `f_FL - f_FR - f_RL + f_RR = 0`, accelerates its own corner only, as `mass/4`).
    pub fn decoupled(&self) -> Body {
        let (m, a, b) = (self.mass, self.wheelbase / 2.0, self.track / 2.0);
        Body {
            pitch_inertia: m * a * a,
            roll_inertia: m * b * b,
            ..*self
        }
    }

    /// Checks that every quantity is finite and positive; the error names the first that is
    /// not, with the FMU's parameter name.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("M", self.mass),
            ("I_pitch", self.pitch_inertia),
            ("I_roll", self.roll_inertia),
            ("wheelbase", self.wheelbase),
            ("track", self.track),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ParamError::new(name, v, format!("{name} finite and > 0")));
            }
        }
        Ok(())
    }

    /// (x, y) of each corner's attachment point from the centre of gravity, m.
    pub fn corner_positions(&self) -> [(f64, f64); 4] {
        let (a, b) = (self.wheelbase / 2.0, self.track / 2.0);
        [(a, b), (a, -b), (-a, b), (-a, -b)]
    }

    /// Height and vertical velocity of the body point at `at` = (x, y) m from the centre of
    /// gravity in state `s`, deviations from static, m, m/s.
    pub fn point(at: (f64, f64), s: &BodyState) -> (f64, f64) {
        let (x, y) = at;
        (
            s[HEAVE] - x * s[PITCH] + y * s[ROLL],
            s[HEAVE_RATE] - x * s[PITCH_RATE] + y * s[ROLL_RATE],
        )
    }

    /// Heights and velocities of the four attachment points, m, m/s.
    pub fn attachments(&self, s: &BodyState) -> [(f64, f64); 4] {
        self.corner_positions().map(|at| Body::point(at, s))
    }

    /// Heave, pitch and roll accelerations (m/s^2, rad/s^2, rad/s^2) under the suspension
    /// forces `forces` on the four attachment points (N, up, deviations from static) and an
    /// extra vertical force `f_ext` N at the centre of gravity.
    pub fn accelerations(&self, forces: &[f64; 4], f_ext: f64) -> [f64; 3] {
        let (mut heave, mut pitch, mut roll) = (f_ext, 0.0, 0.0);
        for (f, (x, y)) in forces.iter().zip(self.corner_positions()) {
            // The generalised forces are the virtual work of F at z - x*theta + y*phi.
            heave += f;
            pitch -= x * f;
            roll += y * f;
        }
        [
            heave / self.mass,
            pitch / self.pitch_inertia,
            roll / self.roll_inertia,
        ]
    }

    /// Vertical acceleration of the body point at `at` = (x, y) m for the body accelerations
    /// `acc` (heave, pitch, roll), m/s^2 (small angles: the centripetal terms, of second order
    /// in the rates, are left out).
    pub fn point_acceleration(at: (f64, f64), acc: &[f64; 3]) -> f64 {
        acc[0] - at.0 * acc[1] + at.1 * acc[2]
    }

    /// The state derivative under the body accelerations `acc`.
    pub fn derivative(s: &BodyState, acc: &[f64; 3]) -> BodyState {
        [
            s[HEAVE_RATE],
            acc[0],
            s[PITCH_RATE],
            acc[1],
            s[ROLL_RATE],
            acc[2],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_force_at_a_corner_moves_that_corner_most_and_by_the_right_amount() {
        let body = Body::default();
        for i in 0..4 {
            let mut f = [0.0; 4];
            f[i] = 100.0;
            let acc = body.accelerations(&f, 0.0);
            let at = body.corner_positions();
            let own = Body::point_acceleration(at[i], &acc);
            // The corner's effective mass 1/(1/M + x^2/I_pitch + y^2/I_roll).
            let (x, y) = at[i];
            let m_eff =
                1.0 / (1.0 / body.mass + x * x / body.pitch_inertia + y * y / body.roll_inertia);
            assert!((own - 100.0 / m_eff).abs() < 1e-12, "{i}: {own}");
            for (j, p) in at.iter().enumerate() {
                if j != i {
                    assert!(Body::point_acceleration(*p, &acc) < own, "{i} {j}");
                }
            }
        }
        // Nose down is positive pitch: a push up at the rear axle.
        let acc = body.accelerations(&[0.0, 0.0, 50.0, 50.0], 0.0);
        assert!(acc[1] > 0.0 && acc[2] == 0.0, "{acc:?}");
        // Left side up is positive roll.
        let acc = body.accelerations(&[50.0, 0.0, 50.0, 0.0], 0.0);
        assert!(acc[2] > 0.0 && acc[1] == 0.0, "{acc:?}");
    }

    #[test]
    fn the_decoupled_body_moves_each_corner_by_its_own_force_only() {
        let body = Body::default().decoupled();
        // Any forces without a warp part (f_FL - f_FR - f_RL + f_RR = 0: a rigid body on four
        // points has three degrees of freedom), such as those of identical left and right roads.
        let f = [30.0, -10.0, 5.0, -35.0];
        let acc = body.accelerations(&f, 0.0);
        for (i, at) in body.corner_positions().iter().enumerate() {
            let a = Body::point_acceleration(*at, &acc);
            assert!((a - f[i] / 150.0).abs() < 1e-13, "{i}: {a}");
        }
    }

    #[test]
    fn a_non_positive_inertia_is_refused_by_name() {
        let body = Body {
            roll_inertia: 0.0,
            ..Body::default()
        };
        let e = body.validate().unwrap_err().to_string();
        assert!(e.contains("I_roll = 0"), "{e}");
        Body::default().validate().expect("the default body");
    }
}
