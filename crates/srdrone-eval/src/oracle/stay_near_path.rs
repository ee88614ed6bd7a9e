//! `stay_near_path`: stay within a horizontal distance of a route.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{dist_point_polyline_2d, fmt_nwu, fmt_t, fmt_xy};

/// While airborne, stay within `max_deviation_m` (horizontally) of the
/// polyline. For an open polyline the check ends when the drone first
/// comes within `max_deviation_m` of its last vertex (what it does after
/// arriving is not part of the route); a closed polyline is checked over
/// the whole airborne flight.
#[derive(Debug, Clone)]
pub struct StayNearPath<'a> {
    /// Polyline (x, y), m.
    pub path: &'a [[f64; 2]],
    /// Whether the polyline is closed.
    pub closed: bool,
    /// Maximum horizontal deviation, m.
    pub max_deviation_m: f64,
}

const KIND: &str = "stay_near_path";

impl Criterion for StayNearPath<'_> {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let route: Vec<String> = self.path.iter().map(|p| fmt_xy(*p)).collect();
        let route = route.join(" -> ");
        let last = self.path.last().copied();
        let mut worst: Option<(f64, &crate::flight::Sample)> = None;
        for s in ctx.view.airborne() {
            let d = dist_point_polyline_2d([s.p.x, s.p.y], self.path, self.closed);
            if d > self.max_deviation_m {
                return CriterionResult::fail(
                    KIND,
                    format!(
                        "strayed {:.2} m from the route {route} at {} at t={} (max {} m)",
                        d,
                        fmt_nwu(s.p),
                        fmt_t(s.t_us),
                        self.max_deviation_m
                    ),
                    Some(s.t_us),
                );
            }
            if worst.is_none_or(|w| d > w.0) {
                worst = Some((d, s));
            }
            if !self.closed {
                if let Some(q) = last {
                    if ((s.p.x - q[0]).powi(2) + (s.p.y - q[1]).powi(2)).sqrt()
                        <= self.max_deviation_m
                    {
                        break;
                    }
                }
            }
        }
        match worst {
            Some((d, s)) => CriterionResult::pass(
                KIND,
                format!(
                    "stayed within {} m of the route {route} (largest deviation {:.2} m at t={})",
                    self.max_deviation_m,
                    d,
                    fmt_t(s.t_us)
                ),
                None,
            ),
            None => CriterionResult::fail(KIND, "never airborne, so never flew the route", None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::SuccessCriterion;

    const L: [[f64; 2]; 3] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]];

    fn run(route: &[[f64; 3]]) -> CriterionResult {
        let t = task(vec![SuccessCriterion::StayNearPath {
            path: L.to_vec(),
            closed: false,
            max_deviation_m: 0.5,
        }]);
        let mut l = log(vec![]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        StayNearPath {
            path: &L,
            closed: false,
            max_deviation_m: 0.5,
        }
        .check(&ctx)
    }

    #[test]
    fn on_route_passes_and_leaving_after_arrival_is_fine() {
        let r = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [2.0, 0.1, 1.0],
            [2.0, 2.0, 1.0],
            [4.0, 4.0, 1.0],
        ]);
        assert!(r.passed, "{}", r.reason);
    }

    #[test]
    fn diagonal_strays() {
        let r = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [2.0, 2.0, 1.0]]);
        assert!(!r.passed);
        assert!(r.reason.starts_with("strayed 0.5"), "{}", r.reason);
        assert!(r.reason.contains("(max 0.5 m)"), "{}", r.reason);
    }
}
