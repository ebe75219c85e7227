//! Tests of `jacobian`: every entry against a central finite difference of the right-hand side
//! and the outputs (the test may difference; the code never does), the sparsity against the
//! declared dependencies of the model description, and the time derivatives against central
//! differences in time along short trajectories.

use super::*;
use crate::contact::Contact;
use crate::dynamics::{Coefficients, DERIVATIVE_NAMES, Environment};
use crate::model_description::quarter_car::{RealInput, RealOutput};
use crate::params::{ContactModel, Inputs, Params, RoadMethod};
use crate::terrain::{Terrain, TimeGrid};
use crate::terramechanics::LoadLaw;
use std::collections::BTreeSet;

/// One model configuration.
#[derive(Clone, Copy, Debug)]
struct Config {
    contact: ContactModel,
    law: LoadLaw,
    c_s: f64,
    road: RoadMethod,
}

/// The configurations of the brief: rigid, the four point-soil laws, the soil with damping, on
/// each of the three ME roads.
fn configs() -> Vec<Config> {
    let mut out = Vec::new();
    for road in [RoadMethod::Ar1, RoadMethod::Harmonic, RoadMethod::External] {
        out.push(Config {
            contact: ContactModel::Rigid,
            law: LoadLaw::Paper,
            c_s: 0.0,
            road,
        });
        for law in LoadLaw::ALL {
            out.push(Config {
                contact: ContactModel::Soil,
                law,
                c_s: 0.0,
                road,
            });
        }
        for law in [LoadLaw::Paper, LoadLaw::WongReeceQuadrature] {
            out.push(Config {
                contact: ContactModel::Soil,
                law,
                c_s: 800.0,
                road,
            });
        }
    }
    out
}

/// Everything an `Environment` borrows.
struct Model {
    params: Params,
    coef: Coefficients,
    contact: Contact,
    terrain: Terrain,
    grid: TimeGrid,
    wk: WkFilter,
}

impl Model {
    fn new(cfg: Config) -> Model {
        let params = Params {
            contact_model: cfg.contact,
            load_law: cfg.law,
            c_s: cfg.c_s,
            road_method: cfg.road,
            ..Params::default()
        };
        let coef = Coefficients::new(
            params.m1,
            params.m2,
            params.k,
            params.c,
            params.corner().static_load(),
            params.r,
        );
        Model {
            contact: Contact::new(&params.contact()).expect("contact"),
            terrain: Terrain::new(
                &params.road(),
                params.r,
                0.0,
                cfg.contact == ContactModel::Rigid,
            ),
            grid: TimeGrid { t0: 0.0, h: 1e-3 },
            wk: WkFilter::new(),
            coef,
            params,
        }
    }

    /// The Jacobian at (t, x, inputs).
    fn jacobian(&mut self, t: f64, x: &State, inputs: &Inputs, peak: f64) -> Jacobian {
        self.terrain.set_external(inputs.q_ext);
        let mut env = Environment {
            coef: &self.coef,
            inputs,
            contact: &self.contact,
            terrain: &mut self.terrain,
            grid: &self.grid,
            wk: &self.wk,
        };
        jacobian(t, x, &mut env, peak).expect("covered model")
    }

    fn time_derivatives(
        &mut self,
        t: f64,
        x: &State,
        inputs: &Inputs,
        du: &[f64; NU],
    ) -> OutputDerivatives {
        self.terrain.set_external(inputs.q_ext);
        let mut env = Environment {
            coef: &self.coef,
            inputs,
            contact: &self.contact,
            terrain: &mut self.terrain,
            grid: &self.grid,
            wk: &self.wk,
        };
        time_derivatives(t, x, &mut env, Some(du)).expect("covered model")
    }

    /// The reference: dx/dt from `dynamics::derivatives` and the outputs as
    /// `QuarterCarRun::dynamic_outputs` forms them, plus a magnitude per row of the largest term
    /// that enters it (for the rounding floor of a difference).
    fn evaluate(
        &mut self,
        t: f64,
        x: &State,
        inputs: &Inputs,
        peak: f64,
    ) -> (State, [f64; NY], [f64; NS + NY]) {
        self.terrain.set_external(inputs.q_ext);
        let mut env = Environment {
            coef: &self.coef,
            inputs,
            contact: &self.contact,
            terrain: &mut self.terrain,
            grid: &self.grid,
            wk: &self.wk,
        };
        let mut dx = [0.0; NS];
        let now = dynamics::derivatives(t, x, &mut env, &mut dx);
        let elapsed = t - self.grid.t0;
        let mean = |i: usize| {
            if elapsed > 0.0 {
                (x[i] / elapsed).max(0.0)
            } else {
                0.0
            }
        };
        let a_w_rms = mean(I_AW2).sqrt();
        let fz_mean = mean(I_FZ);
        let fz_var = (mean(I_FZ2) - fz_mean * fz_mean).max(0.0);
        let (dp, tq) = match (&self.contact, self.params.load_law) {
            (Contact::Soil { wheel, .. }, LoadLaw::WongReeceQuadrature)
                if now.contact.sinkage > 0.0 =>
            {
                let f = wheel.wong_reece_forces(now.contact.sinkage, inputs.s);
                (f.drawbar_pull, f.torque)
            }
            _ => (0.0, 0.0),
        };
        let c = &now.contact;
        let y = [
            x[Y1],
            x[Y2],
            x[V1],
            x[V2],
            x[X],
            now.a1,
            now.a2,
            now.d,
            c.ground,
            c.sinkage,
            c.fz,
            c.resistance,
            dp,
            tq,
            now.a_w,
            a_w_rms,
            x[I_AW4].max(0.0).sqrt().sqrt(),
            if a_w_rms > 0.0 { peak / a_w_rms } else { 0.0 },
            mean(I_A2).sqrt(),
            fz_var.sqrt() / self.coef.weight,
            mean(I_D2).sqrt(),
            mean(I_AIR).min(1.0),
            mean(I_Z2).sqrt(),
        ];
        // Magnitudes of the terms: forces over masses for the accelerations, the largest filter
        // gain (2*pi*100 Hz) for the Wk states, the values themselves otherwise.
        let k = &self.coef;
        let spring = k.k * now.d.abs() + k.c * (x[V1] - x[V2]).abs();
        let m1 = (inputs.f_ext.abs() + spring) * k.inv_m1;
        let (elastic, damping) = match &self.contact {
            Contact::Rigid { kt, ct } => (kt * c.sinkage.abs() + ct * c.rate.abs(), *ct),
            Contact::Soil { c_s, .. } => (c.fz + c_s * c.rate.abs(), *c_s),
            Contact::Hysteretic { .. } => unreachable!(),
        };
        // Where the model's ground rate is a central difference over 2e (harmonic road, rigid
        // envelope), each height it differences carries the rounding of its position (eps*|X|
        // times the slope) and of its value: the rate carries v*(|q'|*|X| + |q|)/e of them.
        let differenced = matches!(self.params.road_method, RoadMethod::Harmonic)
            || matches!(
                (&self.contact, self.params.road_method),
                (Contact::Rigid { .. }, RoadMethod::Ar1)
            );
        let elastic = if differenced {
            let e = self.params.dx_road * crate::contact::partials::SLOPE_FRACTION;
            // A bound of the slope: 1 plus the rate over the speed.
            let slope = 1.0 + c.rate.abs() / inputs.v;
            elastic + damping * inputs.v * (slope * x[X].abs() + c.ground.abs()) / e
        } else {
            elastic
        };
        let m2 = (spring + k.weight + elastic) * k.inv_m2;
        let wk_scale = 700.0 * (m1 + x[WK..I_AW2].iter().map(|v| v.abs()).sum::<f64>());
        let mut scale = [0.0; NS + NY];
        for i in 0..NS {
            scale[i] = dx[i].abs()
                + match i {
                    V1 | I_A2 => m1 * (1.0 + m1),
                    V2 => m2,
                    I_FZ | I_FZ2 => elastic * (1.0 + 2.0 * elastic),
                    I_AW2 | I_AW4 => wk_scale.powi(4) + wk_scale,
                    _ if (WK..I_AW2).contains(&i) => wk_scale,
                    _ => 0.0,
                };
        }
        for o in 0..NY {
            scale[NS + o] = y[o].abs()
                + match Output::ALL[o] {
                    Output::A1 => m1,
                    Output::A2 => m2,
                    Output::Fz | Output::Dp | Output::T | Output::Rc => elastic,
                    Output::AW => wk_scale,
                    _ => 0.0,
                };
        }
        (dx, y, scale)
    }
}

/// A small deterministic generator, uniform in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn signed(&mut self, a: f64, b: f64) -> f64 {
        let m = self.range(a, b);
        if self.next() < 0.5 { -m } else { m }
    }
}

/// A random point (t, x, inputs) in contact or in flight, with X away from the road grid nodes
/// (the slope of a piecewise-linear road jumps there), every clamp of the metrics inactive and
/// the slip away from 0 (the kink of |s|).
fn random_point(m: &mut Model, rng: &mut Lcg, contact: bool) -> (f64, State, Inputs) {
    loop {
        let dx_road = m.params.dx_road;
        let cell = rng.range(100.0, 2000.0).floor();
        let xx = (cell + rng.range(0.1, 0.9)) * dx_road;
        let inputs = Inputs {
            v: rng.range(0.5, 5.0),
            q_ext: rng.signed(0.0, 0.05),
            f_ext: rng.signed(0.0, 100.0),
            s: rng.signed(0.05, 0.8),
        };
        let t = rng.range(0.5, 5.0);
        m.terrain.set_external(inputs.q_ext);
        let q = m
            .contact
            .ground_height(xx, inputs.v, t, &mut m.terrain, &m.grid)
            .expect("point contact");
        let rigid = matches!(m.contact, Contact::Rigid { .. });
        let pen = match (contact, rigid) {
            (true, true) => rng.range(2e-5, 3e-4),
            (true, false) => rng.range(2e-3, 0.04),
            (false, _) => -rng.range(1e-3, 0.05),
        };
        let mut x = [0.0; NS];
        x[Y2] = q + m.coef.r - pen;
        x[Y1] = x[Y2] + rng.signed(0.0, 0.05);
        x[V1] = rng.signed(0.0, 0.5);
        x[V2] = rng.signed(0.0, if rigid { 0.02 } else { 0.3 });
        x[X] = xx;
        for w in &mut x[WK..I_AW2] {
            *w = rng.signed(0.0, 1.0);
        }
        for i in [I_AW2, I_AW4, I_A2, I_D2, I_Z2] {
            x[i] = rng.range(0.01, 1.0) * t;
        }
        x[I_AIR] = rng.range(0.1, 0.9) * t;
        let (fz_mean, fz_sd) = (rng.range(50.0, 400.0), rng.range(10.0, 100.0));
        x[I_FZ] = fz_mean * t;
        x[I_FZ2] = (fz_mean * fz_mean + fz_sd * fz_sd) * t;
        // In contact, the damped force well inside its positive side.
        let (_, y, _) = m.evaluate(t, &x, &inputs, 1.0);
        let fz = y[Output::Fz.index()];
        if !contact || fz > 1.0 {
            return (t, x, inputs);
        }
    }
}

/// Difference steps, by known: m for positions, m/s for velocities, the Wk states, relative for
/// the integrals; inputs v, q_ext, F_ext, s.
fn step(j: usize, x: &State) -> f64 {
    match j {
        Y1 | Y2 => 1e-7,
        V1 | V2 => 1e-6,
        X => 1e-4,
        _ if j < I_AW2 => 1e-6,
        _ if j < NS => 1e-6 * x[j].abs(),
        _ => [1e-6, 1e-7, 1e-3, 1e-6][j - NS],
    }
}

#[derive(Default)]
struct Agreement {
    entries: usize,
    worst_relative: f64,
    /// Union of the nonzero entries: (row name, known name).
    nonzero: BTreeSet<(String, String)>,
}

fn state_fmi_name(i: usize) -> String {
    DERIVATIVE_NAMES[i]
        .trim_start_matches("der(")
        .trim_end_matches(')')
        .to_string()
}

fn known_name(j: usize) -> String {
    if j < NS {
        state_fmi_name(j)
    } else {
        INPUTS[j - NS].name().to_string()
    }
}

fn row_name(i: usize) -> String {
    if i < NS {
        DERIVATIVE_NAMES[i].to_string()
    } else {
        Output::ALL[i - NS].name().to_string()
    }
}

/// Every entry against a fourth-order central difference: `|J - FD| <= 1e-6*|FD| + floor`,
/// where the floor is the rounding of the difference itself, `64*eps*S/h`: S bounds the
/// magnitude of the terms of the differenced quantity (its cancellation), h the step (the
/// stencil's own rounding is 1.5*eps*S/h: 40x headroom).
fn check_point(
    m: &mut Model,
    t: f64,
    x: &State,
    inputs: &Inputs,
    agree: &mut Agreement,
    what: &str,
) {
    let peak = 3.0;
    let jac = m.jacobian(t, x, inputs, peak);
    let (f0, y0, scale) = m.evaluate(t, x, inputs, peak);
    assert_eq!(
        jac.derivatives.map(f64::to_bits),
        f0.map(f64::to_bits),
        "{what}: values"
    );
    assert_eq!(
        jac.outputs.map(f64::to_bits),
        y0.map(f64::to_bits),
        "{what}: outputs"
    );
    for j in 0..NS + NU {
        let h = step(j, x);
        let shifted = |m: &mut Model, sign: f64| {
            let (mut xs, mut us) = (*x, *inputs);
            if j < NS {
                xs[j] += sign * h;
            } else {
                match j - NS {
                    U_V => us.v += sign * h,
                    U_Q_EXT => us.q_ext += sign * h,
                    U_F_EXT => us.f_ext += sign * h,
                    _ => us.s += sign * h,
                }
            }
            let (f, y, _) = m.evaluate(t, &xs, &us, peak);
            (f, y)
        };
        // Fourth-order central difference (truncation negligible at these steps).
        let (fp, yp) = shifted(m, 1.0);
        let (fm, ym) = shifted(m, -1.0);
        let (fp2, yp2) = shifted(m, 2.0);
        let (fm2, ym2) = shifted(m, -2.0);
        for i in 0..NS + NY {
            let (v, exact) = if i < NS {
                let e = if j < NS {
                    jac.df_dx[i][j]
                } else {
                    jac.df_du[i][j - NS]
                };
                ([fp[i], fm[i], fp2[i], fm2[i]], e)
            } else {
                let o = i - NS;
                let e = if j < NS {
                    jac.dy_dx[o][j]
                } else {
                    jac.dy_du[o][j - NS]
                };
                ([yp[o], ym[o], yp2[o], ym2[o]], e)
            };
            let fd = (8.0 * (v[0] - v[1]) - (v[2] - v[3])) / (12.0 * h);
            let (plus, minus) = (v[0].abs().max(v[2].abs()), v[1].abs().max(v[3].abs()));
            let floor = 64.0 * f64::EPSILON * (scale[i] + plus.abs().max(minus.abs())) / h;
            let err = (exact - fd).abs();
            assert!(
                err <= 1e-6 * fd.abs() + floor,
                "{what}: d {} / d {} = {exact:e}, difference {fd:e} (floor {floor:e})",
                row_name(i),
                known_name(j)
            );
            if exact != 0.0 {
                agree.nonzero.insert((row_name(i), known_name(j)));
            }
            if fd.abs() > 1e3 * floor {
                agree.worst_relative = agree.worst_relative.max(err / fd.abs());
            }
            agree.entries += 1;
        }
    }
}

#[test]
fn jacobian_matches_central_differences_and_declared_dependencies() {
    let mut agree = Agreement::default();
    let mut rng = Lcg(0x5EED_1234_ABCD_0001);
    for cfg in configs() {
        let mut m = Model::new(cfg);
        for contact in [true, false] {
            for k in 0..20 {
                let (t, x, inputs) = random_point(&mut m, &mut rng, contact);
                let what = format!("{cfg:?} contact {contact} point {k}");
                check_point(&mut m, t, &x, &inputs, &mut agree, &what);
            }
        }
    }
    eprintln!(
        "jacobian: {} entries, worst relative disagreement {:e} (entries 1e3 above the floor)",
        agree.entries, agree.worst_relative
    );
    // Sparsity: every nonzero entry declared, every declared entry nonzero somewhere.
    let declared = |name: &str| -> BTreeSet<String> {
        let v = crate::model_description::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        v.dependencies
            .unwrap_or_else(|| panic!("{name} declares no dependencies"))
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    let mut missing = Vec::new();
    for i in 0..NS + NY {
        let row = row_name(i);
        let dec = declared(&row);
        let used: BTreeSet<String> = agree
            .nonzero
            .iter()
            .filter(|(r, _)| *r == row)
            .map(|(_, k)| k.clone())
            .collect();
        for k in used.difference(&dec) {
            missing.push(format!("{row} depends on {k} but does not declare it"));
        }
        for k in dec.difference(&used) {
            missing.push(format!("{row} declares {k} but never depends on it"));
        }
    }
    assert!(missing.is_empty(), "{missing:#?}");
}

/// The model's state moved from `t` by `tau` s (negative: backwards) with inputs linear in time,
/// `u(t + s) = u + du*s`, by classical RK4 in 40 substeps.
fn trajectory(
    m: &mut Model,
    t: f64,
    x: &State,
    inputs: &Inputs,
    du: &[f64; NU],
    tau: f64,
) -> (State, Inputs) {
    let at = |s: f64| Inputs {
        v: inputs.v + du[U_V] * s,
        q_ext: inputs.q_ext + du[U_Q_EXT] * s,
        f_ext: inputs.f_ext + du[U_F_EXT] * s,
        s: inputs.s + du[U_S] * s,
    };
    let n = 40;
    let h = tau / n as f64;
    let mut xs = *x;
    let rhs = |m: &mut Model, s: f64, x: &State| m.evaluate(t + s, x, &at(s), 0.0).0;
    for k in 0..n {
        let s = k as f64 * h;
        let k1 = rhs(m, s, &xs);
        let x2 = std::array::from_fn(|i| xs[i] + 0.5 * h * k1[i]);
        let k2 = rhs(m, s + 0.5 * h, &x2);
        let x3 = std::array::from_fn(|i| xs[i] + 0.5 * h * k2[i]);
        let k3 = rhs(m, s + 0.5 * h, &x3);
        let x4 = std::array::from_fn(|i| xs[i] + h * k3[i]);
        let k4 = rhs(m, s + h, &x4);
        for i in 0..NS {
            xs[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    (xs, at(tau))
}

#[test]
fn time_derivatives_match_differences_along_trajectories() {
    let mut rng = Lcg(0x007A_B1E5_0002);
    let mut worst: f64 = 0.0;
    for cfg in configs() {
        let mut m = Model::new(cfg);
        for k in 0..6 {
            let contact = k % 3 != 2;
            let (t, x, inputs) = random_point(&mut m, &mut rng, contact);
            let du = [
                rng.signed(0.0, 0.5),
                rng.signed(0.0, 0.2),
                rng.signed(0.0, 500.0),
                rng.signed(0.0, 0.3),
            ];
            let d = m.time_derivatives(t, &x, &inputs, &du);
            // Observed quantities (y1, y2, v1, v2, X, Fz, a1, a2, v) at t + s.
            let observe = |m: &mut Model, s: f64| -> [f64; 9] {
                let (xs, us) = trajectory(m, t, &x, &inputs, &du, s);
                let (_, y, _) = m.evaluate(t + s, &xs, &us, 0.0);
                [
                    xs[Y1],
                    xs[Y2],
                    xs[V1],
                    xs[V2],
                    xs[X],
                    y[Output::Fz.index()],
                    y[Output::A1.index()],
                    y[Output::A2.index()],
                    us.v,
                ]
            };
            // Richardson-extrapolated central differences (error O(tau^4)).
            let central = |m: &mut Model, tau: f64| -> [f64; 9] {
                let (p, q) = (observe(m, tau), observe(m, -tau));
                std::array::from_fn(|i| (p[i] - q[i]) / (2.0 * tau))
            };
            let tau = 2e-5;
            let (c1, c2) = (central(&mut m, tau), central(&mut m, 0.5 * tau));
            let fd: [f64; 9] = std::array::from_fn(|i| (4.0 * c2[i] - c1[i]) / 3.0);
            let got = [
                (d.y1[0], fd[0], "y1'"),
                (d.y2[0], fd[1], "y2'"),
                (d.v1[0], fd[2], "v1'"),
                (d.v2[0], fd[3], "v2'"),
                (d.x[0], fd[4], "X'"),
                (d.fz, fd[5], "Fz'"),
                (d.y1[1], fd[2], "y1''"),
                (d.y2[1], fd[3], "y2''"),
                (d.v1[1], fd[6], "v1''"),
                (d.v2[1], fd[7], "v2''"),
                (d.x[1], fd[8], "X''"),
            ];
            for (exact, diff, name) in got {
                let err = (exact - diff).abs();
                // Floor: 1e-9 of the value's own scale (rounding of the trajectory differences).
                let floor = 1e-9 * (1.0 + diff.abs());
                assert!(
                    err <= 1e-6 * diff.abs() + floor,
                    "{cfg:?} point {k}: {name} = {exact:e}, difference {diff:e}"
                );
                if diff.abs() > 1e-6 {
                    worst = worst.max(err / diff.abs());
                }
            }
        }
    }
    eprintln!("time derivatives: worst relative disagreement {worst:e}");
}

#[test]
fn directional_derivative_helper() {
    let mut m = Model::new(configs()[1]);
    let mut rng = Lcg(99);
    let (t, x, inputs) = random_point(&mut m, &mut rng, true);
    let jac = m.jacobian(t, &x, &inputs, 1.0);
    let unknowns = [
        Unknown::Derivative(V2),
        Unknown::Output(Output::Fz),
        Unknown::Output(Output::A1),
    ];
    let knowns = [Known::State(Y2), Known::Input(U_F_EXT), Known::State(X)];
    let seed = [2.0, -1.0, 0.5];
    let mut out = [0.0; 3];
    jac.directional(&unknowns, &knowns, &seed, &mut out)
        .unwrap();
    for (u, o) in unknowns.iter().zip(out) {
        let e: f64 = knowns
            .iter()
            .zip(seed)
            .map(|(k, s)| jac.entry(*u, *k) * s)
            .sum();
        assert_eq!(o, e);
    }
    let mut seed_x = [0.0; NS];
    seed_x[Y2] = 2.0;
    seed_x[X] = 0.5;
    let (f, y) = jac.apply(&seed_x, &[0.0, 0.0, -1.0, 0.0]);
    assert!((f[V2] - out[0]).abs() <= 1e-12 * out[0].abs());
    assert!((y[Output::Fz.index()] - out[1]).abs() <= 1e-12 * out[1].abs());
    assert!(
        jac.directional(&unknowns, &knowns, &seed[..2], &mut out)
            .is_err()
    );
    assert!(
        jac.directional(
            &unknowns,
            &[Known::State(NS), Known::Input(0), Known::Input(1)],
            &seed,
            &mut out
        )
        .is_err()
    );
    assert!(
        jac.directional(&[Unknown::Derivative(NS)], &knowns, &seed, &mut out[..1])
            .is_err()
    );
    for o in Output::ALL {
        assert_eq!(Output::from_name(o.name()), Some(o));
        assert_eq!(Output::of(o.output()), Some(o));
    }
    // Every Real output of the table has a row but those that change only at accepted steps.
    let without: Vec<&str> = RealOutput::ALL
        .into_iter()
        .filter(|o| Output::of(*o).is_none())
        .map(RealOutput::name)
        .collect();
    assert_eq!(without, ["a_w_running_rms", "mtvv", "d_peak", "z_peak"]);
    for (k, input) in INPUTS.into_iter().enumerate() {
        assert_eq!(input_index(input), k);
    }
    assert_eq!(INPUTS.len(), RealInput::ALL.len());
    // The hysteretic soil: an explicit "not provided".
    let params = Params {
        contact_model: ContactModel::SoilHysteretic,
        ..Params::default()
    };
    let contact = Contact::new(&params.contact()).expect("contact");
    let mut terrain = Terrain::new(&params.road(), params.r, 0.0, false);
    let mut env = Environment {
        coef: &m.coef,
        inputs: &inputs,
        contact: &contact,
        terrain: &mut terrain,
        grid: &m.grid,
        wk: &m.wk,
    };
    assert_eq!(
        jacobian(t, &x, &mut env, 0.0).unwrap_err(),
        HYSTERETIC_NOT_PROVIDED
    );
    assert!(time_derivatives(t, &x, &mut env, None).is_err());
}
