//! The suspension between a body (or the chassis' attachment point) and a wheel: a linear
//! spring and a linear viscous damper in parallel (MODEL.md section 1). One rule for the
//! quarter car's right-hand side and the rover's corners.

/// The suspension's spring and damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Suspension {
    /// Spring rate, N/m.
    pub k: f64,
    /// Damping coefficient, N*s/m.
    pub c: f64,
}

impl Suspension {
    /// Its force on the wheel, up, N: see [`force`].
    #[inline(always)]
    pub fn force(&self, deflection: f64, rate: f64) -> f64 {
        force(self.k, self.c, deflection, rate)
    }
}

/// The suspension's force on the wheel, up (minus that on the body), N: the spring `k` N/m on
/// the `deflection` m (body side minus wheel side, positive when extended) and the damper `c`
/// N*s/m on its rate `rate` m/s.
#[inline(always)]
pub fn force(k: f64, c: f64, deflection: f64, rate: f64) -> f64 {
    k * deflection + c * rate
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_force_is_the_spring_on_the_deflection_plus_the_damper_on_its_rate() {
        assert_eq!(super::force(6260.0, 5753.0, 0.01, -0.002), 62.6 - 11.506);
        assert_eq!(super::force(6260.0, 5753.0, 0.0, 0.0), 0.0);
    }
}
