//! Exact derivatives of the quarter car's right-hand side and outputs,
//! for `fmi2GetDirectionalDerivative` (Model Exchange: derivatives and outputs with respect to
//! states and inputs; Co-Simulation: outputs with respect to inputs) and
//! `fmi2GetRealOutputDerivatives` (time derivatives of outputs at a point).
//!
//! Everything is analytic, or forward-mode automatic differentiation through the Wong-Reece
//! quadrature (`crate::terramechanics::dual`); nothing is a finite difference. The derivatives
//! are those of the model as implemented by [`dynamics::stage`] / [`dynamics::derivatives`]
//! and the outputs of `QuarterCarRun::dynamic_outputs`; the choices at kinks (contact switch,
//! clamps) are documented in `crate::contact::partials` and on [`jacobian`].
//!
//! Units: an entry `d f_i / d k_j` has the unit of `f_i` divided by that of `k_j`, with states
//! in the units of [`dynamics`] (m, m/s, the Wk states in m/s^2, the integrals as documented
//! there), inputs v m/s, q_ext m, F_ext N, s dimensionless, time s.
//!
//! How the FMI layer calls it: at the current (t, state, inputs), with the `Environment` the
//! right-hand side uses (the external road's height equal to the input q_ext, as the simulation
//! keeps it), call [`jacobian`] once per `fmi2GetDirectionalDerivative` call, map the value
//! references of the unknowns to [`Unknown`] (a derivative's state index, or an [`Output`]) and
//! of the knowns to [`Known`] (a state index or an input index `U_*`), then
//! [`Jacobian::directional`]. For `fmi2GetRealOutputDerivatives` call [`time_derivatives`] with
//! the input derivatives set by `fmi2SetRealInputDerivatives` (or `None`).
//! [`NotProvided`] (hysteretic soil) must become `fmi2Error` with its reason in the log.

use crate::contact::partials::Partials;
pub use crate::contact::partials::{HYSTERETIC_NOT_PROVIDED, NotProvided};
use crate::dynamics::{
    self, Environment, I_A2, I_AIR, I_AW2, I_AW4, I_D2, I_FZ, I_FZ2, I_Z2, NS, State, V1, V2, WK,
    X, Y1, Y2,
};
use crate::metrics::WkFilter;
use crate::model_description::quarter_car::{RealInput, RealOutput};

/// Number of continuous real inputs.
pub const NU: usize = 4;
/// Input index of the forward speed v, m/s.
pub const U_V: usize = 0;
/// Input index of the external road height q_ext, m.
pub const U_Q_EXT: usize = 1;
/// Input index of the external force F_ext, N.
pub const U_F_EXT: usize = 2;
/// Input index of the slip s, dimensionless.
pub const U_S: usize = 3;
/// The input index of each Real input of the table (every Real input has one).
pub const fn input_index(input: RealInput) -> usize {
    match input {
        RealInput::v => U_V,
        RealInput::q_ext => U_Q_EXT,
        RealInput::F_ext => U_F_EXT,
        RealInput::s => U_S,
    }
}

/// The Real input of each input index (0..[`NU`]).
pub const INPUTS: [RealInput; NU] = [
    RealInput::v,
    RealInput::q_ext,
    RealInput::F_ext,
    RealInput::s,
];

mod output;
pub use output::{NY, Output};

/// An unknown of a directional derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unknown {
    /// The time derivative of the state with this index (`dynamics::Y1` ..).
    Derivative(usize),
    /// An output.
    Output(Output),
}

/// A known of a directional derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Known {
    /// The state with this index (`dynamics::Y1` ..).
    State(usize),
    /// The input with this index ([`U_V`], [`U_Q_EXT`], [`U_F_EXT`], [`U_S`]).
    Input(usize),
}

/// Misuse of [`Jacobian::directional`]: an index out of range or arrays of different lengths.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DirectionalError(pub String);

impl std::fmt::Display for DirectionalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DirectionalError {}

/// Number of columns of an internal row: the states, the inputs, time.
const NK: usize = NS + NU + 1;
/// Column of time in a row.
const KT: usize = NS + NU;
/// A row of partials: `[d/d states.., d/d inputs.., d/dt]`.
type Row = [f64; NK];

/// The right-hand side and the outputs at one point with their exact partial derivatives
/// (dense; row = unknown, column = known).
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobian {
    /// dx/dt, the values of the right-hand side (as [`dynamics::derivatives`], bit for bit).
    pub derivatives: State,
    /// The values of the outputs, by [`Output::index`] (as `QuarterCarRun::dynamic_outputs`).
    pub outputs: [f64; NY],
    /// `d(dx_i/dt)/dx_j`, row i, column j (state indices).
    pub df_dx: [[f64; NS]; NS],
    /// `d(dx_i/dt)/du_k`, input index k.
    pub df_du: [[f64; NU]; NS],
    /// Explicit `d(dx_i/dt)/dt` at fixed state and inputs (time-domain roads only; 0 else).
    pub df_dt: State,
    /// `d y_o/dx_j`, row [`Output::index`].
    pub dy_dx: [[f64; NS]; NY],
    /// `d y_o/du_k`.
    pub dy_du: [[f64; NU]; NY],
    /// Explicit `d y_o/dt` at fixed state and inputs (the metric means divide by the elapsed
    /// time; the time-filter road moves in time).
    pub dy_dt: [f64; NY],
}

impl Jacobian {
    /// One entry: `d unknown / d known`. Panics on an index out of range (see
    /// [`Jacobian::directional`] for the checked form).
    #[inline]
    pub fn entry(&self, unknown: Unknown, known: Known) -> f64 {
        match (unknown, known) {
            (Unknown::Derivative(i), Known::State(j)) => self.df_dx[i][j],
            (Unknown::Derivative(i), Known::Input(k)) => self.df_du[i][k],
            (Unknown::Output(o), Known::State(j)) => self.dy_dx[o.index()][j],
            (Unknown::Output(o), Known::Input(k)) => self.dy_du[o.index()][k],
        }
    }

    /// The directional derivative `out = J[unknowns, knowns] * seed` (what
    /// `fmi2GetDirectionalDerivative` returns for `dvKnown = seed`): `out[i] = sum_j d
    /// unknowns[i] / d knowns[j] * seed[j]`. Errors (writing nothing) on an index out of range or
    /// `seed.len() != knowns.len()`, `out.len() != unknowns.len()`.
    pub fn directional(
        &self,
        unknowns: &[Unknown],
        knowns: &[Known],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), DirectionalError> {
        if seed.len() != knowns.len() || out.len() != unknowns.len() {
            return Err(DirectionalError(format!(
                "{} knowns with {} seed values, {} unknowns with {} result slots",
                knowns.len(),
                seed.len(),
                unknowns.len(),
                out.len()
            )));
        }
        for k in knowns {
            match *k {
                Known::State(j) if j >= NS => {
                    return Err(DirectionalError(format!("state index {j} >= {NS}")));
                }
                Known::Input(j) if j >= NU => {
                    return Err(DirectionalError(format!("input index {j} >= {NU}")));
                }
                _ => {}
            }
        }
        if let Some(Unknown::Derivative(i)) = unknowns
            .iter()
            .find(|u| matches!(u, Unknown::Derivative(i) if *i >= NS))
        {
            return Err(DirectionalError(format!("derivative index {i} >= {NS}")));
        }
        for (o, u) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(k, s)| self.entry(*u, *k) * s)
                .sum();
        }
        Ok(())
    }

    /// The full products `df/dx * seed_x + df/du * seed_u` (dx/dt units) and `dy/dx * seed_x +
    /// dy/du * seed_u` (output units), for state and input seeds in their units.
    pub fn apply(&self, seed_x: &State, seed_u: &[f64; NU]) -> (State, [f64; NY]) {
        let row = |a: &[f64; NS], b: &[f64; NU]| -> f64 {
            a.iter().zip(seed_x).map(|(p, s)| p * s).sum::<f64>()
                + b.iter().zip(seed_u).map(|(p, s)| p * s).sum::<f64>()
        };
        let f = std::array::from_fn(|i| row(&self.df_dx[i], &self.df_du[i]));
        let y = std::array::from_fn(|o| row(&self.dy_dx[o], &self.dy_du[o]));
        (f, y)
    }

    /// Time derivatives of the outputs along the trajectory through this point, output unit per
    /// s: `dy/dt = dy/dx * dx/dt + dy/du * du/dt + explicit dy/dt`, for the input derivatives
    /// `input_rates` (m/s^2, m/s, N/s, 1/s).
    pub fn output_rates(&self, input_rates: &[f64; NU]) -> [f64; NY] {
        let (_, y) = self.apply(&self.derivatives, input_rates);
        std::array::from_fn(|o| y[o] + self.dy_dt[o])
    }

    /// Second time derivatives of the states along the trajectory, `d/dt (dx/dt)` (state unit
    /// per s^2), for the input derivatives `input_rates`.
    pub fn state_accelerations(&self, input_rates: &[f64; NU]) -> State {
        let (f, _) = self.apply(&self.derivatives, input_rates);
        std::array::from_fn(|i| f[i] + self.df_dt[i])
    }
}

/// Time derivatives of the outputs `fmi2GetRealOutputDerivatives` offers: for each, order 1
/// then order 2 (positions: the velocity then the acceleration; velocities: the acceleration
/// then the jerk), and the first derivative of the contact force.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OutputDerivatives {
    /// dy1/dt m/s, d^2y1/dt^2 m/s^2.
    pub y1: [f64; 2],
    /// dy2/dt m/s, d^2y2/dt^2 m/s^2.
    pub y2: [f64; 2],
    /// dv1/dt m/s^2, d^2v1/dt^2 m/s^3.
    pub v1: [f64; 2],
    /// dv2/dt m/s^2, d^2v2/dt^2 m/s^3.
    pub v2: [f64; 2],
    /// dX/dt m/s, d^2X/dt^2 m/s^2.
    pub x: [f64; 2],
    /// dFz/dt, N/s (from the side of the contact switch the model evaluates).
    pub fz: f64,
}

impl OutputDerivatives {
    /// The outputs whose first derivative is provided, for messages.
    pub const PROVIDED: &'static str = "y1, y2, v1, v2, X and Fz";

    /// The first time derivative of the table's output `o`, if it is provided. Every output of
    /// the table is named here, so that one added to the table needs a decision on it.
    pub const fn first_derivative(&self, o: RealOutput) -> Option<f64> {
        match o {
            RealOutput::y1 => Some(self.y1[0]),
            RealOutput::y2 => Some(self.y2[0]),
            RealOutput::v1 => Some(self.v1[0]),
            RealOutput::v2 => Some(self.v2[0]),
            RealOutput::X => Some(self.x[0]),
            RealOutput::Fz => Some(self.fz),
            RealOutput::a1
            | RealOutput::a2
            | RealOutput::d
            | RealOutput::q
            | RealOutput::z
            | RealOutput::Rc
            | RealOutput::DP
            | RealOutput::T
            | RealOutput::a_w
            | RealOutput::a_w_rms
            | RealOutput::a_w_running_rms
            | RealOutput::mtvv
            | RealOutput::vdv
            | RealOutput::crest_factor
            | RealOutput::a_rms
            | RealOutput::dlc
            | RealOutput::d_rms
            | RealOutput::d_peak
            | RealOutput::airborne_fraction
            | RealOutput::z_rms
            | RealOutput::z_peak => None,
        }
    }
}

/// The partials at time `t` s, state `x` and the environment `env` of the right-hand side (the
/// same arguments [`dynamics::derivatives`] takes), and the running peak `peak_a_w` m/s^2 of
/// |a_w| that the crest factor divides by the weighted RMS.
///
/// Choices at kinks: at the contact switch the side the model evaluates (`Fz = 0`: zero
/// partials; see `crate::contact::partials`); `max(z, 0)^2` has zero partials at `z <= 0`; the
/// metric means `max(I/elapsed, 0)` and the airborne fraction's `min(.., 1)` take the clamped
/// side's zero partials on their bounds, and `sqrt` and the fourth root (infinite slope at 0)
/// give 0 there; all metric partials are 0 at `elapsed = t - grid.t0 <= 0`. The AR(1) road's
/// slope at a node is the one the model uses (the held segment or the `ahead` rule).
///
/// [`NotProvided`] for the hysteretic soil (path-dependent node memory).
pub fn jacobian(
    t: f64,
    x: &State,
    env: &mut Environment<'_>,
    peak_a_w: f64,
) -> Result<Jacobian, NotProvided> {
    let mut dx = [0.0; NS];
    let instant = dynamics::derivatives(t, x, env, &mut dx);
    let w = dynamics::wheel_state(t, x, env.inputs);
    let cp = env
        .contact
        .partials(env.coef.r, &w, env.terrain, env.grid)?;
    let coef = env.coef;

    let contact_row = |p: &Partials| -> Row {
        let mut r = [0.0; NK];
        r[Y2] = p.y2;
        r[V2] = p.v2;
        r[X] = p.x;
        r[NS + U_V] = p.v;
        r[NS + U_Q_EXT] = p.q_ext;
        r[NS + U_S] = p.s;
        r[KT] = p.t;
        r
    };
    let fz = contact_row(&cp.fz);
    let mut a1 = [0.0; NK];
    a1[Y1] = -coef.k * coef.inv_m1;
    a1[Y2] = coef.k * coef.inv_m1;
    a1[V1] = -coef.c * coef.inv_m1;
    a1[V2] = coef.c * coef.inv_m1;
    a1[NS + U_F_EXT] = coef.inv_m1;
    let mut a2: Row = fz.map(|p| p * coef.inv_m2);
    a2[Y1] += coef.k * coef.inv_m2;
    a2[Y2] -= coef.k * coef.inv_m2;
    a2[V1] += coef.c * coef.inv_m2;
    a2[V2] -= coef.c * coef.inv_m2;
    let mut d = [0.0; NK];
    d[Y1] = 1.0;
    d[Y2] = -1.0;

    // The Wk filter is linear without offset in (its states, a1): its partials are the filter
    // applied to the partials of its arguments, column by column.
    let mut wk_rows = [[0.0; NK]; WkFilter::ORDER];
    let mut aw = [0.0; NK];
    for j in 0..NK {
        let seed: [f64; WkFilter::ORDER] = std::array::from_fn(|i| f64::from(j == WK + i));
        let mut col = [0.0; WkFilter::ORDER];
        aw[j] = env.wk.derivatives_and_output(&seed, a1[j], &mut col);
        for (row, c) in wk_rows.iter_mut().zip(col) {
            row[j] = c;
        }
    }

    let z = contact_row(&cp.sinkage);
    let lin = |a: f64, r: &Row| -> Row { r.map(|p| a * p) };
    let aw_v = instant.a_w;
    let aw2 = aw_v * aw_v;
    let zp = if instant.contact.sinkage > 0.0 {
        instant.contact.sinkage
    } else {
        0.0
    };
    let integrand_rows: [Row; dynamics::N_INT] = [
        lin(2.0 * aw_v, &aw),
        lin(2.0 * aw2 * 2.0 * aw_v, &aw),
        lin(2.0 * instant.a1, &a1),
        fz,
        lin(2.0 * instant.contact.fz, &fz),
        lin(2.0 * instant.d, &d),
        lin(2.0 * zp, &z),
        [0.0; NK],
    ];

    let mut f_rows = [[0.0; NK]; NS];
    f_rows[Y1][V1] = 1.0;
    f_rows[V1] = a1;
    f_rows[Y2][V2] = 1.0;
    f_rows[V2] = a2;
    f_rows[X][NS + U_V] = 1.0;
    f_rows[WK..I_AW2].copy_from_slice(&wk_rows);
    f_rows[I_AW2..].copy_from_slice(&integrand_rows);

    // Outputs.
    let unit = |j: usize| -> Row {
        let mut r = [0.0; NK];
        r[j] = 1.0;
        r
    };
    let mut y_rows = [[0.0; NK]; NY];
    let mut y = [0.0; NY];
    let c = &instant.contact;
    for (o, val, row) in [
        (Output::Y1, x[Y1], unit(Y1)),
        (Output::Y2, x[Y2], unit(Y2)),
        (Output::V1, x[V1], unit(V1)),
        (Output::V2, x[V2], unit(V2)),
        (Output::X, x[X], unit(X)),
        (Output::A1, instant.a1, a1),
        (Output::A2, instant.a2, a2),
        (Output::D, instant.d, d),
        (Output::Q, c.ground, contact_row(&cp.ground)),
        (Output::Z, c.sinkage, z),
        (Output::Fz, c.fz, fz),
        (Output::Rc, c.resistance, contact_row(&cp.resistance)),
        (
            Output::Dp,
            cp.drawbar_pull,
            contact_row(&cp.drawbar_pull_partials),
        ),
        (Output::T, cp.torque, contact_row(&cp.torque_partials)),
        (Output::AW, instant.a_w, aw),
    ] {
        y[o.index()] = val;
        y_rows[o.index()] = row;
    }
    metric_rows(
        t - env.grid.t0,
        x,
        coef.weight,
        peak_a_w,
        &mut y,
        &mut y_rows,
    );

    let mut jac = Jacobian {
        derivatives: dx,
        outputs: y,
        df_dx: [[0.0; NS]; NS],
        df_du: [[0.0; NU]; NS],
        df_dt: [0.0; NS],
        dy_dx: [[0.0; NS]; NY],
        dy_du: [[0.0; NU]; NY],
        dy_dt: [0.0; NY],
    };
    for (i, r) in f_rows.iter().enumerate() {
        jac.df_dx[i].copy_from_slice(&r[..NS]);
        jac.df_du[i].copy_from_slice(&r[NS..KT]);
        jac.df_dt[i] = r[KT];
    }
    for (o, r) in y_rows.iter().enumerate() {
        jac.dy_dx[o].copy_from_slice(&r[..NS]);
        jac.dy_du[o].copy_from_slice(&r[NS..KT]);
        jac.dy_dt[o] = r[KT];
    }
    Ok(jac)
}

/// A metric mean `max(I/elapsed, 0)` (unit of I per s) with its partials d/dI and d/dt.
fn mean(i: f64, elapsed: f64) -> (f64, f64, f64) {
    if elapsed > 0.0 {
        let m = i / elapsed;
        if m > 0.0 {
            return (m, 1.0 / elapsed, -m / elapsed);
        }
        return (m.max(0.0), 0.0, 0.0);
    }
    (0.0, 0.0, 0.0)
}

/// `sqrt` of a mean with its partials (0 at 0).
fn sqrt_of((m, di, dt): (f64, f64, f64)) -> (f64, f64, f64) {
    let r = m.sqrt();
    if r > 0.0 {
        (r, 0.5 / r * di, 0.5 / r * dt)
    } else {
        (r, 0.0, 0.0)
    }
}

/// The metric outputs (as `QuarterCarRun::dynamic_outputs`) and their partials with respect to
/// their integral states and time.
fn metric_rows(
    elapsed: f64,
    x: &State,
    weight: f64,
    peak_a_w: f64,
    y: &mut [f64; NY],
    rows: &mut [Row; NY],
) {
    let mut set = |o: Output, (v, di, dt): (f64, f64, f64), state: usize| {
        y[o.index()] = v;
        let r = &mut rows[o.index()];
        r[state] = di;
        r[KT] = dt;
    };
    let rms = sqrt_of(mean(x[I_AW2], elapsed));
    set(Output::AwRms, rms, I_AW2);
    let i4 = x[I_AW4].max(0.0);
    let vdv = i4.sqrt().sqrt();
    set(
        Output::Vdv,
        (vdv, if i4 > 0.0 { 0.25 * vdv / i4 } else { 0.0 }, 0.0),
        I_AW4,
    );
    let crest = if rms.0 > 0.0 {
        let q = peak_a_w / rms.0;
        let k = -q / rms.0;
        (q, k * rms.1, k * rms.2)
    } else {
        (0.0, 0.0, 0.0)
    };
    set(Output::CrestFactor, crest, I_AW2);
    set(Output::ARms, sqrt_of(mean(x[I_A2], elapsed)), I_A2);
    set(Output::DRms, sqrt_of(mean(x[I_D2], elapsed)), I_D2);
    set(Output::ZRms, sqrt_of(mean(x[I_Z2], elapsed)), I_Z2);
    let air = mean(x[I_AIR], elapsed);
    set(
        Output::AirborneFraction,
        if air.0 < 1.0 { air } else { (1.0, 0.0, 0.0) },
        I_AIR,
    );
    // dlc = sqrt(max(mean(Fz^2) - mean(Fz)^2, 0)) / weight
    let m1 = mean(x[I_FZ], elapsed);
    let m2 = mean(x[I_FZ2], elapsed);
    let var = m2.0 - m1.0 * m1.0;
    let o = Output::Dlc.index();
    if var > 0.0 {
        let s = var.sqrt();
        let k = 0.5 / s / weight;
        y[o] = s / weight;
        rows[o][I_FZ] = k * (-2.0 * m1.0 * m1.1);
        rows[o][I_FZ2] = k * m2.1;
        rows[o][KT] = k * (m2.2 - 2.0 * m1.0 * m1.2);
    } else {
        y[o] = var.max(0.0).sqrt() / weight;
    }
}

/// The time derivatives of y1, y2, v1, v2, X (orders 1 and 2) and Fz (order 1) at time `t` s,
/// state `x` and `env` (as [`jacobian`]), along the trajectory with the input derivatives
/// `input_rates` (dv/dt m/s^2, dq_ext/dt m/s, dF_ext/dt N/s, ds/dt 1/s; `None`: inputs held).
/// Exact: the chain rule through the Jacobian, `dy/dt = dy/dx * f + dy/du * du/dt`. Order 2 of
/// the positions is the acceleration itself (`y1'' = a1`, `X'' = dv/dt`).
pub fn time_derivatives(
    t: f64,
    x: &State,
    env: &mut Environment<'_>,
    input_rates: Option<&[f64; NU]>,
) -> Result<OutputDerivatives, NotProvided> {
    let jac = jacobian(t, x, env, 0.0)?;
    let du = input_rates.copied().unwrap_or([0.0; NU]);
    let rates = jac.output_rates(&du);
    let acc = jac.state_accelerations(&du);
    let f = &jac.derivatives;
    Ok(OutputDerivatives {
        y1: [rates[Output::Y1.index()], f[V1]],
        y2: [rates[Output::Y2.index()], f[V2]],
        v1: [rates[Output::V1.index()], acc[V1]],
        v2: [rates[Output::V2.index()], acc[V2]],
        x: [rates[Output::X.index()], acc[X]],
        fz: rates[Output::Fz.index()],
    })
}

#[cfg(test)]
#[path = "jacobian_tests.rs"]
mod tests;
