//! Modal analysis of the quarter car linearised about static equilibrium: state matrix,
//! eigenvalues, natural frequencies and damping ratios.

use nalgebra::{Complex, Matrix4, Schur};
use std::f64::consts::PI;

/// Relative size of the imaginary part below which an eigenvalue counts as real, -
const REAL_TOLERANCE: f64 = 1e-9;

/// Iteration limit of the Schur decomposition.
const MAX_SCHUR_ITERATIONS: usize = 10_000;

/// One mode: a complex-conjugate eigenvalue pair, or a pair of real eigenvalues treated as an
/// overdamped mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// Undamped natural frequency, Hz
    pub frequency: f64,
    /// Damping ratio (1 critical, > 1 overdamped), -
    pub damping_ratio: f64,
}

/// Linearised quarter car with state `(y1, y1', y2, y2')` (m, m/s): sprung mass `m1` and wheel
/// mass `m2` (kg, > 0), suspension stiffness `k` (N/m) and damping `c` (N*s/m), terrain contact
/// stiffness `kt` (N/m) and damping `ct` (N*s/m). Returns the state matrix, 1/s and 1/s^2 entries.
pub fn quarter_car_matrix(m1: f64, m2: f64, k: f64, c: f64, kt: f64, ct: f64) -> Matrix4<f64> {
    Matrix4::new(
        0.0,
        1.0,
        0.0,
        0.0,
        -k / m1,
        -c / m1,
        k / m1,
        c / m1,
        0.0,
        0.0,
        0.0,
        1.0,
        k / m2,
        c / m2,
        -(k + kt) / m2,
        -(c + ct) / m2,
    )
}

/// Sort eigenvalues by magnitude, ties (conjugate pairs) by imaginary part, negative first.
fn sort_by_magnitude(v: &mut [Complex<f64>]) {
    v.sort_by(|a, b| {
        a.norm_sqr()
            .sqrt()
            .total_cmp(&b.norm_sqr().sqrt())
            .then(a.im.total_cmp(&b.im))
    });
}

/// Eigenvalues of the 4x4 state matrix `a`, 1/s (complex), sorted by magnitude (conjugates
/// negative imaginary part first). `None` if `a` has non-finite entries or the Schur
/// iteration does not converge.
pub fn eigenvalues(a: &Matrix4<f64>) -> Option<[Complex<f64>; 4]> {
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    if a.iter().all(|v| *v == 0.0) {
        // nalgebra's Schur rescales by the largest entry, which would divide by zero.
        return Some([Complex::new(0.0, 0.0); 4]);
    }
    let schur = Schur::try_new(*a, f64::EPSILON, MAX_SCHUR_ITERATIONS)?;
    let ev = schur.complex_eigenvalues();
    let mut out = [ev[0], ev[1], ev[2], ev[3]];
    if !out.iter().all(|l| l.re.is_finite() && l.im.is_finite()) {
        return None;
    }
    sort_by_magnitude(&mut out);
    Some(out)
}

/// Overdamped (or critically damped) mode of two real eigenvalues `l1`, `l2` (1/s):
/// `omega_n = sqrt(l1*l2)`, `zeta = -(l1 + l2)/(2 omega_n)`. NaN if they have opposite signs
/// (a saddle, no natural frequency).
fn real_pair_mode(l1: f64, l2: f64) -> Mode {
    let omega = (l1 * l2).sqrt();
    Mode {
        frequency: omega / (2.0 * PI),
        damping_ratio: -(l1 + l2) / (2.0 * omega),
    }
}

/// Mode of a complex eigenvalue `l` (1/s): `f = |l|/2pi`, `zeta = -Re(l)/|l|`.
fn complex_mode(l: Complex<f64>) -> Mode {
    let omega = l.norm_sqr().sqrt();
    Mode {
        frequency: omega / (2.0 * PI),
        damping_ratio: -l.re / omega,
    }
}

/// Modes from four eigenvalues (1/s): each complex-conjugate pair is a mode
/// (`f = |lambda|/2pi`, `zeta = -Re/|lambda|`); eigenvalues with `|Im| <= 1e-9 |lambda|` count as
/// real, and the real ones are paired, the two largest `|lambda|` together and the two smallest
/// together, as overdamped modes (`omega_n = sqrt(l1 l2)`, `zeta = -(l1 + l2)/(2 omega_n)`).
/// Returned sorted by frequency.
pub fn modes(eigs: &[Complex<f64>; 4]) -> [Mode; 2] {
    let is_real = |l: &Complex<f64>| l.im.abs() <= REAL_TOLERANCE * l.norm_sqr().sqrt();
    let upper = eigs.iter().filter(|l| !is_real(l) && l.im > 0.0).count();
    let lower = eigs.iter().filter(|l| !is_real(l) && l.im < 0.0).count();
    // A real matrix has conjugate pairs; if the input is not paired, treat everything as real.
    let use_complex = upper == lower;

    let mut out = [Mode {
        frequency: f64::NAN,
        damping_ratio: f64::NAN,
    }; 2];
    let mut n = 0;
    let mut reals = [0.0f64; 4];
    let mut n_real = 0;
    for l in eigs {
        if use_complex && !is_real(l) {
            if l.im > 0.0 {
                out[n] = complex_mode(*l);
                n += 1;
            }
        } else {
            reals[n_real] = l.re;
            n_real += 1;
        }
    }
    let reals = &mut reals[..n_real];
    reals.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    for pair in reals.chunks_exact(2) {
        out[n] = real_pair_mode(pair[0], pair[1]);
        n += 1;
    }
    out.sort_by(|a, b| a.frequency.total_cmp(&b.frequency));
    out
}

/// 1-DOF sprung mass on a wheel locked to a rigid road: mass `m1` (kg), suspension stiffness `k`
/// (N/m) and damping `c` (N*s/m). Returns the mode (`sqrt(k/m1)/2pi` Hz, `c/(2 sqrt(k m1))`)
/// and the two poles of `m1 s^2 + c s + k`, 1/s, sorted by magnitude.
pub fn one_dof(m1: f64, k: f64, c: f64) -> (Mode, [Complex<f64>; 2]) {
    let mode = Mode {
        frequency: (k / m1).sqrt() / (2.0 * PI),
        damping_ratio: c / (2.0 * (k * m1).sqrt()),
    };
    let disc = c * c - 4.0 * m1 * k;
    let mut poles = if disc >= 0.0 {
        // Cancellation-free real roots: q = -(c + sign(c) sqrt(disc))/2, s = q/m1 and k/q.
        let q = -0.5 * (c + c.signum() * disc.sqrt());
        let s1 = q / m1;
        let s2 = if q != 0.0 { k / q } else { 0.0 };
        [Complex::new(s1, 0.0), Complex::new(s2, 0.0)]
    } else {
        let re = -c / (2.0 * m1);
        let im = (-disc).sqrt() / (2.0 * m1);
        [Complex::new(re, -im), Complex::new(re, im)]
    };
    sort_by_magnitude(&mut poles);
    (mode, poles)
}

#[cfg(test)]
mod tests {
    use super::*;

    const M1: f64 = 150.0;
    const M2: f64 = 15.0;
    const K: f64 = 6260.0;
    const C: f64 = 5753.0;

    fn close(x: f64, expected: f64, rel: f64) -> bool {
        (x / expected - 1.0).abs() <= rel
    }

    #[test]
    fn one_dof_matches_model_numbers() {
        let (mode, poles) = one_dof(M1, K, C);
        assert!(close(mode.frequency, 1.028, 5e-4), "{mode:?}");
        assert!(close(mode.damping_ratio, 2.97, 2e-3), "{mode:?}");
        assert!(poles.iter().all(|p| p.im == 0.0));
        assert!(close(poles[0].re, -1.12, 5e-3), "{poles:?}");
        assert!(close(poles[1].re, -37.2, 2e-3), "{poles:?}");
        // The poles are the roots of m1 s^2 + c s + k.
        for p in poles {
            let r = M1 * p * p + C * p + K;
            assert!(r.norm_sqr().sqrt() < 1e-9 * K, "residual {r}");
        }
        // Underdamped case: complex conjugate pair with the same mode.
        let (mode, poles) = one_dof(M1, K, 500.0);
        assert_eq!(poles[0], poles[1].conj());
        let m = modes(&[
            poles[0],
            poles[1],
            Complex::new(-5.0, 0.0),
            Complex::new(-7.0, 0.0),
        ]);
        let from_poles = m.iter().find(|x| x.damping_ratio < 1.0).unwrap();
        assert!(close(from_poles.frequency, mode.frequency, 1e-12));
        assert!(close(from_poles.damping_ratio, mode.damping_ratio, 1e-12));
    }

    #[test]
    fn soil_contact_matches_model_numbers() {
        // Paper law, linearised soil stiffness (n + 1/2) W0 / z0 from MODEL.md section 7.
        let kt = 29_890.0;
        let a = quarter_car_matrix(M1, M2, K, C, kt, 0.0);
        let e = eigenvalues(&a).unwrap();
        // Invariants independent of the eigen-solver: trace and determinant.
        let sum: Complex<f64> = e.iter().sum();
        let prod: Complex<f64> = e.iter().product();
        assert!((sum.re - a.trace()).abs() < 1e-9 * a.trace().abs() && sum.im.abs() < 1e-9);
        assert!(close(prod.re, K * kt / (M1 * M2), 1e-9) && prod.im.abs() < 1e-6);

        // Smallest: real -1.12; then the complex pair; largest: real -416.
        assert_eq!(e[0].im, 0.0);
        assert!(close(e[0].re, -1.12, 5e-3), "{e:?}");
        assert_eq!(e[3].im, 0.0);
        assert!(close(e[3].re, -416.0, 1e-2), "{e:?}");
        assert!(e[1].im < 0.0 && e[2] == e[1].conj(), "{e:?}");
        let bounce = complex_mode(e[2]);
        assert!(close(bounce.frequency, 2.12, 3e-3), "{bounce:?}");
        // 0.16 is given to two digits: +- 0.005.
        assert!((bounce.damping_ratio - 0.16).abs() <= 0.005, "{bounce:?}");

        let m = modes(&e);
        eprintln!("soil eigenvalues {e:?}\nmodes {m:?}");
        assert!(m[0].frequency < m[1].frequency);
        assert_eq!(m[0], bounce);
        assert_eq!(m[1], real_pair_mode(e[0].re, e[3].re));
    }

    #[test]
    fn rigid_contact_modes() {
        let kt = 2e6;
        let ct = 0.6 * (kt * M2).sqrt();
        let e = eigenvalues(&quarter_car_matrix(M1, M2, K, C, kt, ct)).unwrap();
        let m = modes(&e);
        eprintln!("rigid contact eigenvalues {e:?}\nmodes {m:?}");
        // The stiff tyre leaves the sprung mass nearly on the 1-DOF poles -1.12 and -37.2 1/s.
        let (_, p1) = one_dof(M1, K, C);
        assert!(close(e[0].re, p1[0].re, 2e-2), "{e:?}");
        let sum: f64 = e.iter().map(|l| l.re).sum();
        let trace = -C / M1 - (C + ct) / M2;
        assert!((sum - trace).abs() < 1e-9 * trace.abs());
        assert!(m.iter().all(|x| x.damping_ratio > 0.0 && x.frequency > 0.0));
    }

    #[test]
    fn nearly_equal_real_eigenvalues_form_a_critically_damped_mode() {
        let l = -10.0;
        let eigs = [
            Complex::new(l, -1e-12),
            Complex::new(l, 1e-12),
            Complex::new(-100.0, 0.0),
            Complex::new(-400.0, 0.0),
        ];
        let m = modes(&eigs);
        assert!(close(m[0].frequency, 10.0 / (2.0 * PI), 1e-12), "{m:?}");
        assert!(close(m[0].damping_ratio, 1.0, 1e-12), "{m:?}");
        assert!(close(m[1].frequency, 200.0 / (2.0 * PI), 1e-12), "{m:?}");
        assert!(close(m[1].damping_ratio, 500.0 / 400.0, 1e-12), "{m:?}");

        // Critically damped 1-DOF system through the full eigen-solver path.
        let (m1, k): (f64, f64) = (100.0, 400.0);
        let c = 2.0 * (k * m1).sqrt();
        let a = Matrix4::new(
            0.0,
            1.0,
            0.0,
            0.0,
            -k / m1,
            -c / m1,
            0.0,
            0.0,
            0.0,
            0.0,
            -3.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -50.0,
        );
        let e = eigenvalues(&a).unwrap();
        let m = modes(&e);
        let crit = m
            .iter()
            .find(|x| close(x.frequency, 2.0 / (2.0 * PI), 1e-6));
        assert!(crit.is_some(), "{e:?} {m:?}");
        assert!((crit.unwrap().damping_ratio - 1.0).abs() < 1e-6, "{m:?}");
    }

    #[test]
    fn four_real_eigenvalues_pair_by_magnitude() {
        let eigs = [-1.0, -400.0, -2.0, -100.0].map(|r| Complex::new(r, 0.0));
        let m = modes(&eigs);
        assert_eq!(m[0], real_pair_mode(-1.0, -2.0));
        assert_eq!(m[1], real_pair_mode(-100.0, -400.0));
        assert!(close(m[0].frequency, 2f64.sqrt() / (2.0 * PI), 1e-12));
    }

    #[test]
    fn bad_matrices_give_none_or_zeros() {
        let mut a = quarter_car_matrix(M1, M2, K, C, 1e4, 0.0);
        a[(1, 1)] = f64::NAN;
        assert!(eigenvalues(&a).is_none());
        assert_eq!(
            eigenvalues(&Matrix4::zeros()),
            Some([Complex::new(0.0, 0.0); 4])
        );
    }
}
