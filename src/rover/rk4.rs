//! The classical fourth-order Runge-Kutta step the rover's integrators share: the monolithic
//! rover, a corner's run and the chassis' run (explicit, fixed step; the sub-step counts and
//! stability bounds are each model's).

/// One classical RK4 step of `h` s from time `t` and state `x` for `dx/dt = f(t, x)`.
pub fn step<const N: usize>(
    t: f64,
    x: &[f64; N],
    h: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let along = |k: &[f64; N], c: f64| -> [f64; N] { std::array::from_fn(|j| x[j] + c * k[j]) };
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &along(&k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &along(&k2, 0.5 * h));
    let k4 = f(t + h, &along(&k3, h));
    std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
}

/// `x` advanced by `h` s from time `t` for `dx/dt = f(t, x)` in
/// [`super::chassis::substeps`]`(h, h_max)` equal RK4 steps, the `j`-th from `t + j*h/n`.
pub fn advance<const N: usize>(
    t: f64,
    x: &[f64; N],
    h: f64,
    h_max: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let n = super::chassis::substeps(h, h_max);
    let dt = h / n as f64;
    let mut x = *x;
    for j in 0..n {
        x = step(t + j as f64 * dt, &x, dt, &mut f);
    }
    x
}

#[cfg(test)]
mod tests {
    #[test]
    fn it_is_fourth_order() {
        // dx/dt = -x from 1 over 1 s: the global error falls 16-fold when the step halves.
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = [1.0];
            for k in 0..n {
                x = super::step(k as f64 * h, &x, h, |_, x| [-x[0]]);
            }
            (x[0] - crate::math::exp(-1.0f64)).abs()
        };
        let ratio = run(10) / run(20);
        assert!((ratio - 16.0).abs() < 1.0, "{ratio}");
    }

    #[test]
    fn advance_takes_the_sub_steps_step_would() {
        // 1 ms at h_max = 0.3 ms: four steps of 0.25 ms, the same bits as stepping by hand.
        let f = |t: f64, x: &[f64; 2]| [x[1], -x[0] + t];
        let mut by_hand = [1.0, 0.0];
        for j in 0..4 {
            by_hand = super::step(0.5 + j as f64 * 2.5e-4, &by_hand, 2.5e-4, f);
        }
        assert_eq!(super::advance(0.5, &[1.0, 0.0], 1e-3, 3e-4, f), by_hand);
    }
}
