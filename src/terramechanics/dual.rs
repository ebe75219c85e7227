//! A small forward-mode automatic-differentiation number: a value with its derivatives along two
//! directions (for the wheel-soil laws: sinkage z and slip s). Every operation is the exact
//! derivative of the operation on the value, so a function written with [`Dual`] in the same
//! order of operations as its `f64` original returns the original's value bit for bit together
//! with its exact partial derivatives (never a finite difference).
//!
//! At the kinks of non-smooth operations (`abs`, `max`, `clamp`) one side is chosen, as each
//! method documents.

use crate::math;
use std::ops::{Add, Mul, Neg, Sub};

/// Number of derivative directions carried.
pub const DIRECTIONS: usize = 2;

/// A value `v` and its partial derivatives `d[k]` along the directions `k` (units: those of `v`
/// per unit of the direction's variable).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual {
    /// The value.
    pub v: f64,
    /// Its partial derivatives.
    pub d: [f64; DIRECTIONS],
}

impl Dual {
    /// A constant (zero derivatives).
    #[inline]
    pub const fn constant(v: f64) -> Dual {
        Dual {
            v,
            d: [0.0; DIRECTIONS],
        }
    }

    /// The independent variable of direction `k` at value `v` (derivative 1 along `k`).
    #[inline]
    pub fn variable(v: f64, k: usize) -> Dual {
        let mut d = [0.0; DIRECTIONS];
        d[k] = 1.0;
        Dual { v, d }
    }

    /// The chain rule: a function with value `v` and derivative `slope` at `self.v`.
    #[inline]
    fn chain(self, v: f64, slope: f64) -> Dual {
        Dual {
            v,
            d: self.d.map(|x| slope * x),
        }
    }

    /// `sin` and `cos` together.
    #[inline]
    pub fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = math::sin_cos(self.v);
        (self.chain(s, c), self.chain(c, -s))
    }

    /// `sin`.
    #[inline]
    pub fn sin(self) -> Dual {
        self.sin_cos().0
    }

    /// `cos`.
    #[inline]
    pub fn cos(self) -> Dual {
        self.sin_cos().1
    }

    /// `sqrt`; derivative 0 at 0 (where the one-sided derivative is infinite).
    #[inline]
    pub fn sqrt(self) -> Dual {
        let r = self.v.sqrt();
        self.chain(r, if r > 0.0 { 0.5 / r } else { 0.0 })
    }

    /// `asin` (derivative `1/sqrt(1 - x^2)`).
    #[inline]
    pub fn asin(self) -> Dual {
        self.chain(math::asin(self.v), 1.0 / (1.0 - self.v * self.v).sqrt())
    }

    /// `x^n` for a constant exponent `n`; derivative 0 at `x = 0`.
    #[inline]
    pub fn powf(self, n: f64) -> Dual {
        let p = math::powf(self.v, n);
        let slope = if self.v != 0.0 {
            n * math::powf(self.v, n - 1.0)
        } else {
            0.0
        };
        self.chain(p, slope)
    }

    /// `exp(x) - 1`.
    #[inline]
    pub fn exp_m1(self) -> Dual {
        self.chain(math::exp_m1(self.v), math::exp(self.v))
    }

    /// `|x|`; derivative 0 at `x = 0` (the mean of the two one-sided derivatives, what a
    /// central difference sees).
    #[inline]
    pub fn abs(self) -> Dual {
        let slope = if self.v > 0.0 {
            1.0
        } else if self.v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.chain(self.v.abs(), slope)
    }

    /// `max(x, c)` for a constant `c`, as `f64::max`; at `x == c` the derivative of `x` is kept.
    #[inline]
    pub fn max_const(self, c: f64) -> Dual {
        if self.v >= c {
            Dual {
                v: self.v.max(c),
                d: self.d,
            }
        } else {
            Dual::constant(c)
        }
    }

    /// `x.clamp(lo, hi)` for constants; on the bounds the derivative of `x` is kept (the side
    /// inside the interval).
    #[inline]
    pub fn clamp_const(self, lo: f64, hi: f64) -> Dual {
        if self.v < lo {
            Dual::constant(lo)
        } else if self.v > hi {
            Dual::constant(hi)
        } else {
            Dual {
                v: self.v.clamp(lo, hi),
                d: self.d,
            }
        }
    }

    /// `x / c` for a constant `c`.
    #[inline]
    pub fn div_const(self, c: f64) -> Dual {
        Dual {
            v: self.v / c,
            d: self.d.map(|x| x / c),
        }
    }

    /// The partial derivative along direction `k`.
    #[inline]
    pub fn partial(self, k: usize) -> f64 {
        self.d[k]
    }
}

impl Add for Dual {
    type Output = Dual;
    #[inline]
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: [self.d[0] + o.d[0], self.d[1] + o.d[1]],
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    #[inline]
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: [self.d[0] - o.d[0], self.d[1] - o.d[1]],
        }
    }
}

impl Mul for Dual {
    type Output = Dual;
    #[inline]
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: [
                self.d[0] * o.v + self.v * o.d[0],
                self.d[1] * o.v + self.v * o.d[1],
            ],
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    #[inline]
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

impl Add<f64> for Dual {
    type Output = Dual;
    #[inline]
    fn add(self, c: f64) -> Dual {
        Dual {
            v: self.v + c,
            d: self.d,
        }
    }
}

impl Sub<f64> for Dual {
    type Output = Dual;
    #[inline]
    fn sub(self, c: f64) -> Dual {
        Dual {
            v: self.v - c,
            d: self.d,
        }
    }
}

impl Sub<Dual> for f64 {
    type Output = Dual;
    #[inline]
    fn sub(self, x: Dual) -> Dual {
        Dual {
            v: self - x.v,
            d: x.d.map(|d| -d),
        }
    }
}

impl Add<Dual> for f64 {
    type Output = Dual;
    #[inline]
    fn add(self, x: Dual) -> Dual {
        Dual {
            v: self + x.v,
            d: x.d,
        }
    }
}

impl Mul<f64> for Dual {
    type Output = Dual;
    #[inline]
    fn mul(self, c: f64) -> Dual {
        Dual {
            v: self.v * c,
            d: self.d.map(|x| x * c),
        }
    }
}

impl Mul<Dual> for f64 {
    type Output = Dual;
    #[inline]
    fn mul(self, x: Dual) -> Dual {
        Dual {
            v: self * x.v,
            d: x.d.map(|d| self * d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elementary_derivatives() {
        let x = Dual::variable(0.3, 0);
        let y = Dual::variable(-1.7, 1);
        let f = (x * y).sin() + x.sqrt() * 2.0 - (1.0 - x).powf(1.6) + y.abs();
        let dfx = y.v * math::cos(x.v * y.v) + 1.0 / x.v.sqrt() + 1.6 * math::powf(1.0 - x.v, 0.6);
        let dfy = x.v * math::cos(x.v * y.v) - 1.0;
        assert!((f.partial(0) - dfx).abs() < 1e-14);
        assert!((f.partial(1) - dfy).abs() < 1e-14);
        let g = x.asin() + (-x).exp_m1() * x.cos();
        let dg = 1.0 / (1.0 - 0.09f64).sqrt()
            - math::exp(-0.3f64) * math::cos(0.3f64)
            - math::exp_m1(-0.3f64) * math::sin(0.3f64);
        assert!((g.partial(0) - dg).abs() < 1e-14);
        assert_eq!(g.partial(1), 0.0);
        // Kinks: the documented sides.
        assert_eq!(Dual::variable(0.0, 0).abs().partial(0), 0.0);
        assert_eq!(Dual::variable(0.0, 0).max_const(0.0).partial(0), 1.0);
        assert_eq!(Dual::variable(-1e-3, 0).max_const(0.0).partial(0), 0.0);
        assert_eq!(
            Dual::variable(1.0, 0).clamp_const(-1.0, 1.0).partial(0),
            1.0
        );
        assert_eq!(
            Dual::variable(1.5, 0).clamp_const(-1.0, 1.0).partial(0),
            0.0
        );
        assert_eq!(Dual::variable(0.0, 0).powf(0.5).partial(0), 0.0);
    }
}
