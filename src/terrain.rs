//! The terrain seen by the wheel: one of the road generators of `road`, behind one interface that
//! answers "what is the undeformed ground height here and now, and how fast does it change".
//!
//! Distance-domain roads (`Ar1`, `Harmonic`) are functions of the distance X only, so they do not
//! depend on speed or on any step. Time-domain roads (`TimeFilter`, `External`) give one height at
//! the wheel for the current time: the profile ahead of the wheel is unknown, so the contact models
//! treat the ground under the wheel as level at that height (the rigid envelope degenerates to the
//! raw height, the hysteretic node grid is shifted vertically by it).

use crate::params::RoadMethod;
use crate::road::{Ar1Road, HarmonicRoad, Profile, RoadSpec, TimeFilterRoad, WheelEnvelope};

/// Number of harmonic bands of the `Harmonic` road.
pub const HARMONIC_BANDS: usize = 1000;

/// Half-width of the central difference used for profile slopes, as a fraction of the road grid.
const SLOPE_FRACTION: f64 = 1e-3;

/// Distance in road-grid spacings within which a point counts as on a node of a
/// piecewise-linear profile (`next_breakpoint`, `hold_segment`).
const NODE_TOLERANCE: f64 = 1e-9;

/// A distance-domain road profile.
#[derive(Clone, Debug)]
pub enum ProfileRoad {
    /// Ornstein-Uhlenbeck profile on a grid.
    Ar1(Ar1Road),
    /// Random-phase harmonic sum.
    Harmonic(HarmonicRoad),
}

impl ProfileRoad {
    /// The profile of `road` (`None` for the roads given in time): the same road for the
    /// same spec in every model.
    pub fn new(road: &RoadSpec) -> Option<ProfileRoad> {
        let seed = road.seed as i64 as u64;
        let (spectrum, dx_road) = (road.spectrum, road.dx_road);
        match road.method {
            RoadMethod::Ar1 => Some(ProfileRoad::Ar1(Ar1Road::new(spectrum, dx_road, seed))),
            RoadMethod::Harmonic => Some(ProfileRoad::Harmonic(HarmonicRoad::new(
                spectrum,
                seed,
                HARMONIC_BANDS,
                dx_road,
            ))),
            RoadMethod::TimeFilter | RoadMethod::External => None,
        }
    }

    /// Height m and slope dq/dx of the profile at distance `x` m (the AR(1) road's slope is
    /// that of the segment `x` lies on, its left limit at a node; the harmonic road's a
    /// central difference over `dx*SLOPE_FRACTION`).
    pub fn height_and_slope(&mut self, x: f64, dx: f64) -> (f64, f64) {
        let g = profile_sample(self, x, 1.0, dx, false);
        (g.height, g.rate)
    }
}

impl Profile for ProfileRoad {
    fn height(&mut self, x: f64) -> f64 {
        match self {
            ProfileRoad::Ar1(r) => r.height(x),
            ProfileRoad::Harmonic(r) => r.height(x),
        }
    }
}

/// The time-filter road (the paper's eq. 18) advanced on the integrator's fixed time grid and
/// interpolated linearly in time inside each grid interval, so that it depends on `h_max` but
/// not on how a master slices the communication steps.
#[derive(Clone, Debug)]
pub struct TimeFilterTrack {
    /// The filter state at the end of the prepared interval.
    pub road: TimeFilterRoad,
    /// Index of the prepared grid interval [t0 + k*h, t0 + (k+1)*h].
    pub interval: i64,
    /// Height at the start of the prepared interval, m.
    pub q_start: f64,
    /// Height at the end of the prepared interval, m.
    pub q_end: f64,
}

/// The changing state of a [`TimeFilterTrack`] (see [`Terrain::mark`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeFilterMark {
    /// Filter state, m.
    pub q: f64,
    /// Draws made.
    pub counter: u64,
    /// Prepared grid interval.
    pub interval: i64,
    /// Height at the start of the interval, m.
    pub q_start: f64,
    /// Height at its end, m.
    pub q_end: f64,
}

/// The ground height source.
// One per simulation and never moved in the hot path: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum Terrain {
    /// A distance-domain profile, with the rigid wheel's envelope where the contact needs it.
    Profile {
        /// The raw profile q(X).
        road: ProfileRoad,
        /// Envelope of the rigid wheel (rigid contact only).
        envelope: Option<WheelEnvelope>,
        /// Grid spacing of the profile, m (sets the slope difference).
        dx: f64,
        /// Evaluate the AR(1) road's slope as its right limit at nodes (see
        /// [`Terrain::set_ahead`]).
        ahead: bool,
        /// The AR(1) segment held for the stages of one internal step (see
        /// [`Terrain::hold_segment`]).
        segment: Option<LinearSegment>,
    },
    /// The time-filter road.
    TimeFilter(TimeFilterTrack),
    /// Height from the `q_ext` input: held over the communication step, or a ramp through it
    /// where the master gave its time derivatives.
    External(ExternalRoad),
}

/// The external road height over a communication step: `q + rate*(t - t0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalRoad {
    /// Height at `t0`, m (the input `q_ext`).
    pub q: f64,
    /// Rate of change over the step, m/s (0: held).
    pub rate: f64,
    /// Start of the ramp, s.
    pub t0: f64,
}

impl ExternalRoad {
    /// A held height `q` m.
    pub fn held(q: f64) -> ExternalRoad {
        ExternalRoad {
            q,
            rate: 0.0,
            t0: 0.0,
        }
    }

    /// The height and its rate at time `t` s.
    #[inline(always)]
    pub fn at(&self, t: f64) -> GroundSample {
        if self.rate == 0.0 {
            return GroundSample {
                height: self.q,
                rate: 0.0,
            };
        }
        GroundSample {
            height: self.q + self.rate * (t - self.t0),
            rate: self.rate,
        }
    }
}

/// One linear piece of a piecewise-linear profile: `q(x) = height + slope*(x - x0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSegment {
    /// Where the piece is anchored, m.
    pub x0: f64,
    /// Height at `x0`, m.
    pub height: f64,
    /// Slope dq/dx, -.
    pub slope: f64,
}

/// Ground height under the wheel and its rate of change.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundSample {
    /// Height, m.
    pub height: f64,
    /// Time derivative of the height seen by the moving wheel, m/s.
    pub rate: f64,
}

impl Terrain {
    /// Builds the terrain of `road` under a wheel of radius `r` m (the rigid wheel's
    /// envelope, with `with_envelope`); `q_ext` is the initial external height, m.
    pub fn new(road: &RoadSpec, r: f64, q_ext: f64, with_envelope: bool) -> Terrain {
        let profile = |profile: ProfileRoad| Terrain::Profile {
            road: profile,
            envelope: with_envelope.then(|| WheelEnvelope::new(r, road.dx_road)),
            dx: road.dx_road,
            ahead: false,
            segment: None,
        };
        match ProfileRoad::new(road) {
            Some(p) => profile(p),
            None if road.method == RoadMethod::TimeFilter => {
                let filter = TimeFilterRoad::new(road.spectrum, road.seed as i64 as u64);
                let q = filter.height();
                Terrain::TimeFilter(TimeFilterTrack {
                    road: filter,
                    interval: -1,
                    q_start: q,
                    q_end: q,
                })
            }
            None => Terrain::External(ExternalRoad::held(q_ext)),
        }
    }

    /// True for the roads given in distance (the profile ahead of the wheel is known).
    pub fn is_profile(&self) -> bool {
        matches!(self, Terrain::Profile { .. })
    }

    /// Raw undeformed height at distance `x` m (profile roads), for the soil node grid; 0 for the
    /// time-domain roads, whose height enters as a vertical offset (see `offset`).
    pub fn surface(&mut self, x: f64) -> f64 {
        match self {
            Terrain::Profile { road, .. } => road.height(x),
            _ => 0.0,
        }
    }

    /// Vertical offset of the whole surface at time `t` (time-domain roads), m; 0 for profiles.
    pub fn offset(&self, t: f64, grid: &TimeGrid) -> f64 {
        match self {
            Terrain::Profile { .. } => 0.0,
            Terrain::TimeFilter(tf) => tf.at(t, grid).height,
            Terrain::External(e) => e.at(t).height,
        }
    }

    /// The undeformed ground under the wheel centre at distance `x`, time `t`, speed `v`.
    #[inline(always)]
    pub fn ground(&mut self, x: f64, v: f64, t: f64, grid: &TimeGrid) -> GroundSample {
        match self {
            Terrain::Profile {
                segment: Some(seg), ..
            } => GroundSample {
                height: seg.height + seg.slope * (x - seg.x0),
                rate: seg.slope * v,
            },
            Terrain::Profile {
                road, dx, ahead, ..
            } => profile_sample(road, x, v, *dx, *ahead),
            Terrain::TimeFilter(tf) => tf.at(t, grid),
            Terrain::External(e) => e.at(t),
        }
    }

    /// The surface a rigid wheel follows: the envelope of the profile (MODEL.md 3.1), or the raw
    /// height for the time-domain roads.
    pub fn rigid_surface(&mut self, x: f64, v: f64, t: f64, grid: &TimeGrid) -> GroundSample {
        match self {
            Terrain::Profile {
                road,
                envelope: Some(env),
                dx,
                ..
            } => {
                let e = (*dx * SLOPE_FRACTION).max(1e-9);
                let hp = env.height(road, x + e);
                let hm = env.height(road, x - e);
                GroundSample {
                    height: env.height(road, x),
                    rate: (hp - hm) / (2.0 * e) * v,
                }
            }
            _ => self.ground(x, v, t, grid),
        }
    }

    /// Prepares the time-filter interval containing `t` at speed `v` (no-op for other roads).
    /// Intervals must be entered in order; the integrator calls this at each step start.
    pub fn prepare(&mut self, t: f64, v: f64, grid: &TimeGrid) {
        if let Terrain::TimeFilter(tf) = self {
            let k = grid.interval_of(t);
            while tf.interval < k {
                tf.q_start = tf.q_end;
                tf.road.advance(grid.h, v);
                tf.q_end = tf.road.height();
                tf.interval += 1;
            }
        }
    }

    /// The next distance beyond `x` m (moving forward) at which the ground's slope may jump: the
    /// next node of a piecewise-linear profile (AR(1) road, rigid envelope). None for smooth or
    /// time-domain roads. Steps end there so that RK4 keeps its order on a C0 road.
    pub fn next_breakpoint(&self, x: f64) -> Option<f64> {
        match self {
            Terrain::Profile {
                road: ProfileRoad::Ar1(_),
                dx,
                ..
            }
            | Terrain::Profile {
                envelope: Some(_),
                dx,
                ..
            } => {
                let s = x / dx;
                let mut next = floor(s) + 1.0;
                if (next - s) < NODE_TOLERANCE {
                    next += 1.0;
                }
                Some(next * dx)
            }
            _ => None,
        }
    }

    /// With `ahead`, the ground under the wheel on a piecewise-linear (AR(1)) road at a node
    /// (to rounding) is that of the segment starting there, the one the wheel moves onto: the
    /// integrator sets it for the first stage of a step, which starts where the previous one
    /// ended at the node, and clears it for the other stages. No effect on other roads.
    pub fn set_ahead(&mut self, ahead: bool) {
        if let Terrain::Profile { ahead: a, .. } = self {
            *a = ahead;
        }
    }

    /// For the stages of an internal step from `x0` to `x_end` m that crosses no node of the
    /// AR(1) road (it may end on one): [`Terrain::ground`] then evaluates the segment the step
    /// starts on as the line `height + slope*(x - x0)` (m, -; the caller's sample of the ground
    /// at `x0` on the segment ahead, e.g. from the step's first stage) instead of looking it
    /// up, which is the same function to rounding, and at an end on a node gives the left limit
    /// of the slope, the one the step integrates. Returns whether it holds one (AR(1) roads
    /// without the rigid envelope, finite values); [`Terrain::release_segment`] ends it.
    /// `next` is the caller's [`Terrain::next_breakpoint`] of `x0` (computed once per step).
    pub fn hold_segment(
        &mut self,
        x0: f64,
        next: Option<f64>,
        height: f64,
        slope: f64,
        x_end: f64,
    ) -> bool {
        debug_assert_eq!(next, self.next_breakpoint(x0));
        if let Terrain::Profile {
            road: ProfileRoad::Ar1(_),
            envelope: None,
            dx,
            segment,
            ..
        } = self
            && let Some(next) = next
            && x_end <= next + NODE_TOLERANCE * *dx
            && height.is_finite()
            && slope.is_finite()
        {
            *segment = Some(LinearSegment { x0, height, slope });
            return true;
        }
        false
    }

    /// Ends [`Terrain::hold_segment`].
    pub fn release_segment(&mut self) {
        if let Terrain::Profile { segment, .. } = self {
            *segment = None;
        }
    }

    /// The part of the terrain that stepping changes and that is not a cache of a pure
    /// function: the time-filter road's state (None for the other roads).
    #[inline(always)]
    pub fn mark(&self) -> Option<TimeFilterMark> {
        match self {
            Terrain::TimeFilter(tf) => Some(TimeFilterMark {
                q: tf.road.height(),
                counter: tf.road.counter(),
                interval: tf.interval,
                q_start: tf.q_start,
                q_end: tf.q_end,
            }),
            _ => None,
        }
    }

    /// Returns to a [`Terrain::mark`] of this terrain (and ends any held segment).
    pub fn rollback(&mut self, mark: Option<TimeFilterMark>) {
        match (self, mark) {
            (Terrain::TimeFilter(tf), Some(m)) => {
                tf.road.restore(m.q, m.counter);
                tf.interval = m.interval;
                tf.q_start = m.q_start;
                tf.q_end = m.q_end;
            }
            (t, _) => {
                t.release_segment();
                t.set_ahead(false);
            }
        }
    }

    /// Sets the external height (road method `External`), m, held.
    pub fn set_external(&mut self, q: f64) {
        if let Terrain::External(e) = self {
            *e = ExternalRoad::held(q);
        }
    }

    /// Makes the external height (road method `External`) a ramp from its current height at
    /// `t0` s with `rate` m/s (0: held again).
    pub fn set_external_rate(&mut self, rate: f64, t0: f64) {
        if let Terrain::External(e) = self {
            e.rate = rate;
            e.t0 = t0;
        }
    }
}

/// Everything of a [`Terrain`] that evaluating and stepping change, except the road caches
/// (the profile's node blocks and last segment, the envelope's blocks: memoisation of pure
/// functions, which give the same bits whether or not they are undone): what a run restores to
/// undo a refused step in place (see [`Terrain::undo_point`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TerrainUndo {
    /// A profile road: its [`Terrain::set_ahead`] flag and its held segment
    /// ([`Terrain::hold_segment`]).
    Profile {
        /// The `ahead` flag.
        ahead: bool,
        /// The held segment.
        segment: Option<LinearSegment>,
    },
    /// The time-filter road's state.
    TimeFilter(TimeFilterMark),
    /// The external road's height and ramp.
    External(ExternalRoad),
}

impl Terrain {
    /// The discrete state now, to return to with [`Terrain::undo`].
    #[inline]
    pub fn undo_point(&self) -> TerrainUndo {
        match self {
            Terrain::Profile { ahead, segment, .. } => TerrainUndo::Profile {
                ahead: *ahead,
                segment: *segment,
            },
            Terrain::TimeFilter(tf) => TerrainUndo::TimeFilter(TimeFilterMark {
                q: tf.road.height(),
                counter: tf.road.counter(),
                interval: tf.interval,
                q_start: tf.q_start,
                q_end: tf.q_end,
            }),
            Terrain::External(e) => TerrainUndo::External(*e),
        }
    }

    /// Returns to a [`Terrain::undo_point`] of this terrain, bit for bit (a point of another
    /// kind of road is ignored: it cannot be this terrain's).
    #[inline]
    pub fn undo(&mut self, point: TerrainUndo) {
        match (self, point) {
            (
                Terrain::Profile { ahead, segment, .. },
                TerrainUndo::Profile {
                    ahead: a,
                    segment: s,
                },
            ) => {
                *ahead = a;
                *segment = s;
            }
            (Terrain::TimeFilter(tf), TerrainUndo::TimeFilter(m)) => {
                tf.road.restore(m.q, m.counter);
                tf.interval = m.interval;
                tf.q_start = m.q_start;
                tf.q_end = m.q_end;
            }
            (Terrain::External(e), TerrainUndo::External(saved)) => *e = saved,
            // A point of another terrain: nothing of it belongs here.
            _ => {}
        }
    }
}

#[inline]
fn profile_sample(road: &mut ProfileRoad, x: f64, v: f64, dx: f64, ahead: bool) -> GroundSample {
    let (h, slope) = match road {
        ProfileRoad::Ar1(r) if ahead => r.height_and_slope_ahead(x),
        ProfileRoad::Ar1(r) => r.height_and_slope(x),
        ProfileRoad::Harmonic(r) => {
            let e = (dx * SLOPE_FRACTION).max(1e-9);
            let h = r.height(x);
            (h, (r.height(x + e) - r.height(x - e)) / (2.0 * e))
        }
    };
    GroundSample {
        height: h,
        rate: slope * v,
    }
}

impl TimeFilterTrack {
    /// Linear interpolation inside the prepared interval.
    fn at(&self, t: f64, grid: &TimeGrid) -> GroundSample {
        if self.interval < 0 {
            return GroundSample {
                height: self.q_end,
                rate: 0.0,
            };
        }
        let t0 = grid.time(self.interval);
        let frac = ((t - t0) / grid.h).clamp(0.0, 1.0);
        GroundSample {
            height: self.q_start + frac * (self.q_end - self.q_start),
            rate: (self.q_end - self.q_start) / grid.h,
        }
    }
}

/// The integrator's fixed time grid t_k = t0 + k*h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeGrid {
    /// Start time, s.
    pub t0: f64,
    /// Grid step (the maximum internal step), s.
    pub h: f64,
}

impl TimeGrid {
    /// Relative tolerance (of h) within which a time counts as lying on a grid point.
    pub const SNAP: f64 = 1e-6;

    /// Time of grid point k, s.
    pub fn time(&self, k: i64) -> f64 {
        self.t0 + k as f64 * self.h
    }

    /// Index of the grid interval [t_k, t_k+1) containing t (a time within SNAP of a grid point
    /// belongs to the interval starting there).
    pub fn interval_of(&self, t: f64) -> i64 {
        let u = (t - self.t0) / self.h;
        let below = floor(u);
        // The nearest integer (ties away from zero, as `f64::round`), without a libm call.
        let k = if u - below > 0.5 || (u - below == 0.5 && u > 0.0) {
            below + 1.0
        } else {
            below
        };
        if (u - k).abs() < Self::SNAP {
            k as i64
        } else {
            below as i64
        }
    }
}

/// `x.floor()` without a libm call (the x86_64 baseline has no SSE4.1 rounding instruction, so
/// `f64::floor` is a function call): exact for every `f64`, NaN and infinities included.
#[inline(always)]
pub fn floor(x: f64) -> f64 {
    // Beyond 2^52 every f64 is an integer (and NaN fails the test).
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        // copysign keeps floor(-0.0) = -0.0 (the only case where t and x differ in sign here).
        if t > x { t - 1.0 } else { t.copysign(x) }
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_matches_the_library_bit_for_bit() {
        let values = [
            0.0,
            -0.0,
            0.3,
            -0.3,
            1.0,
            -1.0,
            2.999_999_999_999_999_6,
            -2.5,
            123_456.789,
            -1e-300,
            4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            -9.1e18,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
        ];
        for x in values {
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "floor({x:e})");
        }
        assert!(floor(f64::NAN).is_nan());
    }

    #[test]
    fn grid_intervals_snap_to_nearby_points() {
        let g = TimeGrid { t0: 0.25, h: 1e-3 };
        assert_eq!(g.interval_of(0.25), 0);
        assert_eq!(g.interval_of(0.2505), 0);
        assert_eq!(g.interval_of(0.251), 1);
        // Within SNAP*h below or above a grid point: that point's interval.
        assert_eq!(g.interval_of(0.252 - 1e-13), 2);
        assert_eq!(g.interval_of(0.252 + 1e-13), 2);
        assert_eq!(g.interval_of(0.2529999), 2);
        assert_eq!(g.interval_of(0.2495), -1);
        for k in [0i64, 1, 7, 1000, 123_456] {
            assert_eq!(g.interval_of(g.time(k)), k);
        }
    }
}
