//! What a wheel station of a vehicle is made of, in the physics' own types: a corner (the
//! wheel, its suspension, its contact and its road under a share of the sprung mass) and the
//! quarter car (a corner whose sprung mass is a free body, with its ride metrics' window).
//! The FMUs' adapters convert their tables' parameters into these (the quarter car's
//! `Params::quarter_car`, the corner's `Params::spec`); the physics checks the rules that tie
//! their values together where it takes them.

use crate::contact::ContactSpec;
use crate::error::ParamError;
use crate::road::RoadSpec;
use crate::suspension::Suspension;

/// What a corner is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerSpec {
    /// The corner's static share of the sprung mass, kg.
    pub m1: f64,
    /// Gravitational acceleration, m/s^2.
    pub g: f64,
    /// The suspension.
    pub suspension: Suspension,
    /// The wheel and its contact with the ground.
    pub contact: ContactSpec,
    /// The road (a rover corner's left track; the right track's is
    /// [`crate::rover::corner::Track::road`]).
    pub road: RoadSpec,
    /// The vehicle's reference point's start position, m.
    pub x0: f64,
    /// Largest integration step, s.
    pub h_max: f64,
}

impl CornerSpec {
    /// The rules of its contact and of its road (the ranges of each value are its table's).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.contact.validate()?;
        self.road.validate()
    }

    /// The wheel's static contact load `(m1 + m2)*g`, N.
    pub fn static_load(&self) -> f64 {
        (self.m1 + self.contact.wheel.m2) * self.g
    }
}

/// A quarter car: one corner whose sprung mass `m1` is a free body on the suspension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarSpec {
    /// The corner (its `m1` the sprung mass).
    pub corner: CornerSpec,
    /// Window of the running RMS of the weighted acceleration (MTVV), s.
    pub rms_window: f64,
}

impl QuarterCarSpec {
    /// The rules of the corner, and the running RMS's window of at most 1e7 grid steps (its
    /// history is kept per step).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.corner.validate()?;
        let h_max = self.corner.h_max;
        if self.rms_window / h_max > 1e7 {
            return Err(ParamError::new(
                "rms_window",
                self.rms_window,
                format!("rms_window <= 1e7 * h_max = {} s", 1e7 * h_max),
            ));
        }
        Ok(())
    }

    /// Weight carried by the wheel, (m1 + m2)*g, N.
    pub fn weight(&self) -> f64 {
        self.corner.static_load()
    }
}
