//! `visit_in_order`: pass within a horizontal tolerance of each point, in
//! order.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_t, fmt_xy};

/// Pass within `tolerance_m` (horizontally, while airborne) of each point in
/// order: point k counts only after point k−1 was reached.
#[derive(Debug, Clone)]
pub struct VisitInOrder<'a> {
    /// Points (x, y), m.
    pub points: &'a [[f64; 2]],
    /// Tolerance, m.
    pub tolerance_m: f64,
}

const KIND: &str = "visit_in_order";

fn dist(p: srdrone_msg::Vec3, q: [f64; 2]) -> f64 {
    ((p.x - q[0]).powi(2) + (p.y - q[1]).powi(2)).sqrt()
}

impl Criterion for VisitInOrder<'_> {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let samples: Vec<_> = ctx.view.airborne().collect();
        let mut i = 0usize;
        let mut reached = Vec::new();
        for (k, q) in self.points.iter().enumerate() {
            let start = i;
            match samples[start..]
                .iter()
                .position(|s| dist(s.p, *q) <= self.tolerance_m)
            {
                Some(off) => {
                    i = start + off;
                    reached.push(format!("{} at t={}", fmt_xy(*q), fmt_t(samples[i].t_us)));
                }
                None => {
                    let closest = samples[start..]
                        .iter()
                        .map(|s| (dist(s.p, *q), s.t_us))
                        .min_by(|a, b| a.0.total_cmp(&b.0));
                    let after = if k == 0 {
                        String::new()
                    } else {
                        format!(" after reaching {}", fmt_xy(self.points[k - 1]))
                    };
                    let reason = match closest {
                        Some((d, t)) => format!(
                            "never came within {} m of {}{after}: closest {:.2} m at t={}",
                            self.tolerance_m,
                            fmt_xy(*q),
                            d,
                            fmt_t(t)
                        ),
                        None => format!(
                            "never came within {} m of {}{after}: no airborne samples",
                            self.tolerance_m,
                            fmt_xy(*q)
                        ),
                    };
                    return CriterionResult::fail(KIND, reason, closest.map(|c| c.1));
                }
            }
        }
        let at = samples.get(i).map(|s| s.t_us);
        CriterionResult::pass(
            KIND,
            format!("visited in order: {}", reached.join(", ")),
            at,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::SuccessCriterion;

    fn run(route: &[[f64; 3]]) -> CriterionResult {
        let pts = vec![[2.0, 0.0], [2.0, 2.0]];
        let t = task(vec![SuccessCriterion::VisitInOrder {
            points: pts.clone(),
            tolerance_m: 0.3,
        }]);
        let mut l = log(vec![]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        VisitInOrder {
            points: &pts,
            tolerance_m: 0.3,
        }
        .check(&ctx)
    }

    #[test]
    fn l_route_passes() {
        let r = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [2.0, 0.0, 1.0],
            [2.0, 2.0, 1.0],
        ]);
        assert!(r.passed, "{}", r.reason);
    }

    #[test]
    fn diagonal_fails_with_closest_distance() {
        let r = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [2.0, 2.0, 1.0]]);
        assert!(!r.passed);
        assert!(
            r.reason
                .starts_with("never came within 0.3 m of (2.00, 0.00): closest 1.41 m at t="),
            "{}",
            r.reason
        );
    }

    #[test]
    fn wrong_order_fails() {
        // Left first, then forward: (2,2) is reached only before (2,0).
        let r = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 2.0, 1.0],
            [2.0, 2.0, 1.0],
            [2.0, 0.0, 1.0],
        ]);
        assert!(!r.passed);
        assert!(
            r.reason
                .contains("of (2.00, 2.00) after reaching (2.00, 0.00)"),
            "{}",
            r.reason
        );
    }
}
