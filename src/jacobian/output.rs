//! The Jacobian's rows of outputs ([`Output`]) and their map to and from the table's Real
//! outputs (`RealOutput`), exhaustive both ways: an output added to the table needs a decision
//! on its row here before the crate compiles.

use crate::model_description::quarter_car::RealOutput;

/// The real outputs with derivatives (every output that depends on a state or an input; the
/// others, `a_w_running_rms`, `mtvv`, `d_peak`, `z_peak`, change only at accepted steps and
/// have no partials).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Output {
    /// Sprung-mass position y1, m.
    Y1,
    /// Wheel-centre position y2, m.
    Y2,
    /// Sprung-mass velocity v1, m/s.
    V1,
    /// Wheel velocity v2, m/s.
    V2,
    /// Position along the road X, m.
    X,
    /// Sprung-mass acceleration a1, m/s^2.
    A1,
    /// Wheel acceleration a2, m/s^2.
    A2,
    /// Suspension deflection d, m.
    D,
    /// Road height under the wheel q, m.
    Q,
    /// Sinkage z, m.
    Z,
    /// Vertical contact force Fz, N.
    Fz,
    /// Compaction resistance Rc, N.
    Rc,
    /// Drawbar pull DP, N.
    Dp,
    /// Driving torque T, N*m.
    T,
    /// Wk-weighted acceleration a_w, m/s^2.
    AW,
    /// Weighted RMS a_w_rms, m/s^2.
    AwRms,
    /// Vibration dose value vdv, m/s^1.75.
    Vdv,
    /// Crest factor, dimensionless.
    CrestFactor,
    /// Unweighted RMS of a1, m/s^2.
    ARms,
    /// Dynamic load coefficient, dimensionless.
    Dlc,
    /// RMS suspension deflection, m.
    DRms,
    /// Airborne fraction, dimensionless.
    AirborneFraction,
    /// RMS positive sinkage, m.
    ZRms,
}

/// Number of [`Output`]s.
pub const NY: usize = 23;

impl Output {
    /// Every output, in index order.
    pub const ALL: [Output; NY] = [
        Output::Y1,
        Output::Y2,
        Output::V1,
        Output::V2,
        Output::X,
        Output::A1,
        Output::A2,
        Output::D,
        Output::Q,
        Output::Z,
        Output::Fz,
        Output::Rc,
        Output::Dp,
        Output::T,
        Output::AW,
        Output::AwRms,
        Output::Vdv,
        Output::CrestFactor,
        Output::ARms,
        Output::Dlc,
        Output::DRms,
        Output::AirborneFraction,
        Output::ZRms,
    ];

    /// Row index in the output arrays of [`super::Jacobian`].
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }

    /// The table's output this is.
    pub const fn output(self) -> RealOutput {
        match self {
            Output::Y1 => RealOutput::y1,
            Output::Y2 => RealOutput::y2,
            Output::V1 => RealOutput::v1,
            Output::V2 => RealOutput::v2,
            Output::X => RealOutput::X,
            Output::A1 => RealOutput::a1,
            Output::A2 => RealOutput::a2,
            Output::D => RealOutput::d,
            Output::Q => RealOutput::q,
            Output::Z => RealOutput::z,
            Output::Fz => RealOutput::Fz,
            Output::Rc => RealOutput::Rc,
            Output::Dp => RealOutput::DP,
            Output::T => RealOutput::T,
            Output::AW => RealOutput::a_w,
            Output::AwRms => RealOutput::a_w_rms,
            Output::Vdv => RealOutput::vdv,
            Output::CrestFactor => RealOutput::crest_factor,
            Output::ARms => RealOutput::a_rms,
            Output::Dlc => RealOutput::dlc,
            Output::DRms => RealOutput::d_rms,
            Output::AirborneFraction => RealOutput::airborne_fraction,
            Output::ZRms => RealOutput::z_rms,
        }
    }

    /// The row of the table's output `o`; `None` for the outputs that change only at accepted
    /// steps (peaks, running RMS) and have no partials. Every output of the table is named
    /// here, so that one added to the table without a decision on its row does not compile.
    pub const fn of(o: RealOutput) -> Option<Output> {
        Some(match o {
            RealOutput::y1 => Output::Y1,
            RealOutput::y2 => Output::Y2,
            RealOutput::v1 => Output::V1,
            RealOutput::v2 => Output::V2,
            RealOutput::X => Output::X,
            RealOutput::a1 => Output::A1,
            RealOutput::a2 => Output::A2,
            RealOutput::d => Output::D,
            RealOutput::q => Output::Q,
            RealOutput::z => Output::Z,
            RealOutput::Fz => Output::Fz,
            RealOutput::Rc => Output::Rc,
            RealOutput::DP => Output::Dp,
            RealOutput::T => Output::T,
            RealOutput::a_w => Output::AW,
            RealOutput::a_w_rms => Output::AwRms,
            RealOutput::vdv => Output::Vdv,
            RealOutput::crest_factor => Output::CrestFactor,
            RealOutput::a_rms => Output::ARms,
            RealOutput::dlc => Output::Dlc,
            RealOutput::d_rms => Output::DRms,
            RealOutput::airborne_fraction => Output::AirborneFraction,
            RealOutput::z_rms => Output::ZRms,
            RealOutput::a_w_running_rms
            | RealOutput::mtvv
            | RealOutput::d_peak
            | RealOutput::z_peak => return None,
        })
    }

    /// The FMI variable name.
    pub const fn name(self) -> &'static str {
        self.output().name()
    }

    /// The output called `name` (its FMI name), if it has derivatives.
    pub fn from_name(name: &str) -> Option<Output> {
        Output::ALL.into_iter().find(|o| o.name() == name)
    }
}
