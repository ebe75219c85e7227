//! The quarter car as an explicit ODE: the state vector layout and the right-hand side.
//!
//! ```text
//! m1 * y1'' = -k*d - c*d' + F_ext                       (sprung mass)
//! m2 * y2'' =  k*d + c*d' - (m1 + m2)*g + Fz            (wheel)
//! ```
//! with `d = y1 - y2` (the static suspension length is taken as zero, so `y1 = y2` at rest and
//! the static preload `m1*g` is built into the wheel equation). The state also carries the ISO
//! 2631-1 Wk filter and the time integrals of the ride metrics, so that they are integrated with
//! the same accuracy as the vehicle and do not depend on how a master slices time. The model is
//! kept as state + right-hand side + event indicator so that Model Exchange can be added later.

use crate::contact::{Contact, ContactForce, WheelState};
use crate::metrics::WkFilter;
use crate::params::Inputs;
use crate::terrain::{Terrain, TimeGrid};

/// Sprung-mass position y1, m.
pub const Y1: usize = 0;
/// Sprung-mass velocity, m/s.
pub const V1: usize = 1;
/// Wheel-centre position y2, m.
pub const Y2: usize = 2;
/// Wheel-centre velocity, m/s.
pub const V2: usize = 3;
/// Distance travelled X, m.
pub const X: usize = 4;
/// First of the 8 Wk filter states.
pub const WK: usize = 5;
/// Integral of a_w^2, m^2/s^3.
pub const I_AW2: usize = WK + WkFilter::ORDER;
/// Integral of a_w^4, m^4/s^7.
pub const I_AW4: usize = I_AW2 + 1;
/// Integral of the unweighted y1''^2, m^2/s^3.
pub const I_A2: usize = I_AW2 + 2;
/// Integral of Fz, N*s.
pub const I_FZ: usize = I_AW2 + 3;
/// Integral of Fz^2, N^2*s.
pub const I_FZ2: usize = I_AW2 + 4;
/// Integral of d^2, m^2*s.
pub const I_D2: usize = I_AW2 + 5;
/// Integral of the positive sinkage squared, m^2*s.
pub const I_Z2: usize = I_AW2 + 6;
/// Time spent airborne, s.
pub const I_AIR: usize = I_AW2 + 7;
/// Length of the state vector.
pub const NS: usize = I_AW2 + 8;

/// The state vector.
pub type State = [f64; NS];

/// Constant coefficients of the right-hand side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Sprung mass, kg.
    pub m1: f64,
    /// Unsprung mass, kg.
    pub m2: f64,
    /// Suspension stiffness, N/m.
    pub k: f64,
    /// Suspension damping, N*s/m.
    pub c: f64,
    /// Weight (m1 + m2)*g, N.
    pub weight: f64,
    /// Wheel radius, m.
    pub r: f64,
}

/// Everything the right-hand side reads besides the state.
pub struct Environment<'a> {
    /// Constant coefficients.
    pub coef: &'a Coefficients,
    /// Inputs held over the step.
    pub inputs: &'a Inputs,
    /// The contact law (memory read-only).
    pub contact: &'a Contact,
    /// The terrain (its caches may be filled).
    pub terrain: &'a mut Terrain,
    /// The integrator's time grid.
    pub grid: &'a TimeGrid,
    /// The Wk filter.
    pub wk: &'a WkFilter,
}

/// Quantities computed along with the derivatives at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Instant {
    /// The contact evaluation.
    pub contact: ContactForce,
    /// Sprung-mass acceleration y1'', m/s^2.
    pub a1: f64,
    /// Wheel acceleration y2'', m/s^2.
    pub a2: f64,
    /// Wk-weighted sprung acceleration, m/s^2.
    pub a_w: f64,
    /// Suspension deflection from static, m.
    pub d: f64,
}

/// The wheel's state as the contact sees it.
#[inline]
pub fn wheel_state(t: f64, x: &State, inputs: &Inputs) -> WheelState {
    WheelState {
        x: x[X],
        y2: x[Y2],
        v2: x[V2],
        v: inputs.v,
        s: inputs.s,
        t,
    }
}

/// Right-hand side: writes dx/dt into `dx` and returns the instantaneous quantities.
#[inline]
pub fn derivatives(t: f64, x: &State, env: &mut Environment<'_>, dx: &mut State) -> Instant {
    let coef = env.coef;
    let w = wheel_state(t, x, env.inputs);
    let contact = env.contact.force(coef.r, &w, env.terrain, env.grid);
    let d = x[Y1] - x[Y2];
    let dd = x[V1] - x[V2];
    let spring = coef.k * d + coef.c * dd;
    let a1 = (env.inputs.f_ext - spring) / coef.m1;
    let a2 = (spring - coef.weight + contact.fz) / coef.m2;
    dx[Y1] = x[V1];
    dx[V1] = a1;
    dx[Y2] = x[V2];
    dx[V2] = a2;
    dx[X] = env.inputs.v;
    let wk_state: &[f64; WkFilter::ORDER] = x[WK..WK + WkFilter::ORDER]
        .try_into()
        .expect("slice of ORDER states");
    let mut wk_rate = [0.0; WkFilter::ORDER];
    env.wk.derivatives(wk_state, a1, &mut wk_rate);
    dx[WK..WK + WkFilter::ORDER].copy_from_slice(&wk_rate);
    let a_w = env.wk.output(wk_state, a1);
    let aw2 = a_w * a_w;
    dx[I_AW2] = aw2;
    dx[I_AW4] = aw2 * aw2;
    dx[I_A2] = a1 * a1;
    dx[I_FZ] = contact.fz;
    dx[I_FZ2] = contact.fz * contact.fz;
    dx[I_D2] = d * d;
    let zp = contact.sinkage.max(0.0);
    dx[I_Z2] = zp * zp;
    dx[I_AIR] = if contact.in_contact() { 0.0 } else { 1.0 };
    Instant {
        contact,
        a1,
        a2,
        a_w,
        d,
    }
}

/// Event indicator of the contact (for a later Model Exchange interface): the penetration of the
/// rim into the ground, m; its sign changes at touchdown and lift-off.
pub fn contact_indicator(instant: &Instant) -> f64 {
    instant.contact.sinkage
}
