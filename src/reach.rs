//! How far a run can have travelled: the speed input is bounded by [`V_LIMIT`] m/s and never
//! negative, so a restored state whose distance travelled lies outside
//! `0 ..= V_LIMIT * elapsed` was not reached by the model (and would make it generate road
//! without bound). One rule for every FMU that restores a state.

use crate::params::V_LIMIT;

/// `bound` widened by the slack of the rounding of the sums that reach it: 1e-9 relative and
/// 1e-9 absolute (in the bound's unit).
pub fn with_slack(bound: f64) -> f64 {
    bound + 1e-9 * (1.0 + bound.abs())
}

/// Checks that `travelled` m after `elapsed` s is a distance a run can have covered,
/// `0 <= travelled <= V_LIMIT * elapsed` to the rounding slack. The error names `what` (how
/// the caller's state calls the distance, e.g. "X - X0").
pub fn check_travelled(what: &str, travelled: f64, elapsed: f64) -> Result<(), String> {
    let reach = V_LIMIT * elapsed.max(0.0);
    if travelled.is_finite() && travelled >= -with_slack(0.0) && travelled <= with_slack(reach) {
        Ok(())
    } else {
        Err(format!(
            "{what} = {travelled} m after {elapsed} s (allowed: 0 to {V_LIMIT} m/s * {elapsed} s)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_distance_is_reachable_from_zero_to_the_speed_limit_with_rounding_slack_only() {
        for (travelled, elapsed, ok) in [
            (0.0, 0.0, true),
            (-1e-10, 0.0, true),
            (-1e-6, 1.0, false),
            (V_LIMIT * 2.0, 2.0, true),
            (V_LIMIT * 2.0 * (1.0 + 1e-10), 2.0, true),
            (V_LIMIT * 2.0 * (1.0 + 1e-6), 2.0, false),
            (1.0, 0.0, false),
            (f64::NAN, 1.0, false),
            (f64::INFINITY, 1.0, false),
        ] {
            assert_eq!(
                check_travelled("X", travelled, elapsed).is_ok(),
                ok,
                "{travelled} m after {elapsed} s"
            );
        }
        let e = check_travelled("X - X0", 1e6, 1.0).unwrap_err();
        assert_eq!(
            e,
            "X - X0 = 1000000 m after 1 s (allowed: 0 to 30 m/s * 1 s)"
        );
    }
}
