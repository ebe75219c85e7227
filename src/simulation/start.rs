//! The start of a run: the static equilibrium under the initial inputs, the quarter car
//! linearised there (its modes, reported as calculated parameters) and the check that the
//! explicit stages are stable at `h_max`.

use super::stepping::FAST_CONTACT_STEP;
use super::{Peaks, QuarterCarRun, Restart};
use crate::contact::Contact;
use crate::dynamics::{self, Coefficients, NS, Stage};
use crate::error::SimError;
use crate::metrics::{RunningRms, WkFilter};
use crate::modal::{self, Mode};
use crate::params::{ContactModel, Inputs};
use crate::scheme::{EtdCache, SuspensionModes};
use crate::terrain::{Terrain, TimeGrid};
use crate::vehicle::QuarterCarSpec;

/// Results of the static analysis at initialisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statics {
    /// Static sinkage (rigid road: static penetration W/kt), m.
    pub z0: f64,
    /// Linearised contact stiffness at the static equilibrium, N/m.
    pub k_soil: f64,
    /// Linearised contact damping, N*s/m.
    pub c_soil: f64,
    /// Eigenvalues of the linearised quarter car, 1/s, as (re, im).
    pub eigenvalues: [(f64, f64); 4],
    /// The two modes, sorted by frequency.
    pub modes: [Mode; 2],
}

/// The static analysis: modes of the quarter car linearised with contact stiffness `k_soil` N/m
/// and damping `c_soil` N*s/m at static sinkage `z0` m.
pub(super) fn linearise(
    spec: &QuarterCarSpec,
    z0: f64,
    k_soil: f64,
    c_soil: f64,
) -> Result<Statics, SimError> {
    let (c, m2) = (&spec.corner, spec.corner.contact.wheel.m2);
    let a = modal::quarter_car_matrix(c.m1, m2, c.suspension.k, c.suspension.c, k_soil, c_soil);
    let eigs = modal::eigenvalues(&a).ok_or_else(|| {
        SimError::Equilibrium("the linearised system has no finite eigenvalues".into())
    })?;
    let modes = modal::modes(&eigs);
    let all_finite = [z0, k_soil, c_soil].iter().all(|v| v.is_finite())
        && eigs.iter().all(|e| e.re.is_finite() && e.im.is_finite())
        && modes
            .iter()
            .all(|m| m.frequency.is_finite() && m.damping_ratio.is_finite());
    if !all_finite {
        return Err(SimError::Equilibrium(format!(
            "the linearised system (k = {}, c = {}, contact stiffness {k_soil} N/m, damping {c_soil} N*s/m) has no finite modes",
            c.suspension.k, c.suspension.c
        )));
    }
    Ok(Statics {
        z0,
        k_soil,
        c_soil,
        eigenvalues: eigs.map(|e| (e.re, e.im)),
        modes,
    })
}

/// Largest |lambda*h_max| for which the explicit stages stay well inside RK4's stability region
/// (its boundary is at 2.78 on the real and 2.83 on the imaginary axis).
pub const RK4_STABILITY_LIMIT: f64 = 2.5;

/// Refuses parameters whose fastest explicit mode would make RK4 unstable at `h_max`: the
/// linearised contact (the damper's own mode is integrated exactly and does not count), one
/// elastic soil node of the hysteretic soil, and the Wk filter. An error names h_max and the
/// largest step that works, so the user can choose: nothing is clamped.
fn check_stability(spec: &QuarterCarSpec, k_soil: f64, c_soil: f64) -> Result<(), SimError> {
    let (c, wheel) = (&spec.corner, spec.corner.contact.wheel);
    let a = modal::quarter_car_matrix(c.m1, wheel.m2, c.suspension.k, 0.0, k_soil, c_soil);
    let mut fastest = modal::eigenvalues(&a)
        .map(|e| e.iter().map(|l| l.norm_sqr().sqrt()).fold(0.0, f64::max))
        .unwrap_or(f64::INFINITY)
        .max(WkFilter::FASTEST_POLE);
    if let (ContactModel::SoilHysteretic, Some(nodes)) = (c.contact.model, c.contact.nodes) {
        let node = wheel.b * nodes.dx_soil * nodes.k_e;
        fastest = fastest.max((node / wheel.m2).sqrt());
    }
    if fastest.is_nan() || fastest * c.h_max > RK4_STABILITY_LIMIT {
        return Err(SimError::Param(crate::error::ParamError::new(
            "h_max",
            c.h_max,
            format!(
                "h_max <= {:.3e} s for these parameters (fastest mode {:.4e} 1/s, RK4 needs |lambda|*h_max <= {RK4_STABILITY_LIMIT}); reduce h_max or the contact stiffness",
                RK4_STABILITY_LIMIT / fastest,
                fastest
            ),
        )));
    }
    Ok(())
}

impl QuarterCarRun {
    /// A simulation of `spec` with the default inputs, starting at t = 0 s.
    pub fn new(spec: &QuarterCarSpec) -> Result<QuarterCarRun, SimError> {
        QuarterCarRun::start(spec, Inputs::default(), 0.0)
    }

    /// A simulation of `spec` with `inputs`, starting at static equilibrium at time `t0` s.
    /// Checks the quarter car's rules ([`QuarterCarSpec::validate`]) and the inputs.
    pub fn start(
        spec: &QuarterCarSpec,
        inputs: Inputs,
        t0: f64,
    ) -> Result<QuarterCarRun, SimError> {
        spec.validate()?;
        inputs.validate()?;
        if !t0.is_finite() {
            return Err(SimError::Step(format!("start time {t0} is not finite")));
        }
        let corner = &spec.corner;
        let (wheel, suspension) = (corner.contact.wheel, corner.suspension);
        let r = wheel.r;
        let coef = Coefficients::new(
            corner.m1,
            wheel.m2,
            suspension.k,
            suspension.c,
            spec.weight(),
            r,
        );
        let grid = TimeGrid {
            t0,
            h: corner.h_max,
        };
        let mut terrain = Terrain::new(
            &corner.road,
            r,
            inputs.q_ext,
            corner.contact.model == ContactModel::Rigid,
        );
        terrain.prepare(t0, inputs.v, &grid);
        let mut contact = Contact::new(&corner.contact)?;
        let running = RunningRms::new(spec.rms_window, corner.h_max)
            .map_err(|m| SimError::Step(format!("rms_window: {m}")))?;

        // Static equilibrium with the external force: k*d = F_ext, wheel load W - F_ext.
        let d_static = inputs.f_ext / suspension.k;
        let load = coef.weight - inputs.f_ext;
        if load <= 0.0 {
            return Err(SimError::Equilibrium(format!(
                "F_ext = {} N lifts the vehicle (weight {} N): no static contact",
                inputs.f_ext, coef.weight
            )));
        }
        let x0 = corner.x0;
        let (y2, z0, k_soil, c_soil) = match &mut contact {
            Contact::Rigid { kt, ct } => {
                let g = terrain.rigid_surface(x0, inputs.v, t0, &grid);
                let z0 = load / *kt;
                (g.height + r - z0, z0, *kt, *ct)
            }
            Contact::Soil { wheel, c_s } => {
                let g = terrain.ground(x0, inputs.v, t0, &grid);
                let z0 = wheel
                    .static_sinkage(load, inputs.s)
                    .map_err(SimError::Equilibrium)?;
                let (_, stiffness) = wheel.vertical_load_and_stiffness(z0, inputs.s);
                (g.height + r - z0, z0, stiffness, *c_s)
            }
            Contact::Hysteretic { soil, c_s } => {
                let offset = terrain.offset(t0, &grid);
                let (y2, z0) = soil
                    .settle(x0, r, load, offset, &mut |xi| terrain.surface(xi))
                    .map_err(SimError::Equilibrium)?;
                // Linearised stiffness: a small further (virgin) sinkage of the settled state.
                let dz = (z0 * 1e-4).max(1e-9);
                let f0 = soil.forces(x0, y2, r, offset).vertical_load;
                let f1 = soil.forces(x0, y2 - dz, r, offset).vertical_load;
                (y2, z0, (f1 - f0) / dz, *c_s)
            }
        };
        let statics = linearise(spec, z0, k_soil, c_soil)?;
        check_stability(spec, k_soil, c_soil)?;
        let mut x = [0.0; NS];
        x[dynamics::Y2] = y2;
        x[dynamics::Y1] = y2 + d_static;
        x[dynamics::X] = x0;
        let mut sim = QuarterCarRun {
            spec: *spec,
            coef,
            inputs,
            contact,
            terrain,
            grid,
            wk: WkFilter::new(),
            xs: [x; 2],
            cur: 0,
            t: t0,
            running,
            running_now: 0.0,
            peaks: Peaks::default(),
            now: Stage::default(),
            now_time: f64::NAN,
            now_full: false,
            etd: EtdCache::new(
                dynamics::damper_rate(&coef),
                [1.0, FAST_CONTACT_STEP].map(|f| f * corner.h_max),
            ),
            anchor: (t0, x0),
            grid_position: (grid, f64::NAN, 0),
            steps: 0,
            modes: SuspensionModes::new(&coef, dynamics::damper_rate(&coef)),
            flight: None,
            initial_inputs: inputs,
            statics,
            restart: Restart::start(t0),
            continuous: None,
        };
        sim.refresh_schemes();
        sim.refresh_and_record();
        Ok(sim)
    }
}
