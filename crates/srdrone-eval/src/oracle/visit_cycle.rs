//! `visit_cycle`: visit the corners of a closed path in cyclic order and
//! close the loop.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_t, fmt_xy};

/// Visit every corner within `tolerance_m` (horizontally, while airborne)
/// in cyclic order, starting at any corner, and come back to the starting
/// corner; the reverse order counts when `either_direction`.
///
/// The flight is reduced to its sequence of corner *entries* (each time the
/// drone comes within tolerance of a corner other than the last one
/// entered); the criterion holds when that sequence contains the cycle
/// `c_k, c_k+1, …, c_k` (n + 1 entries) as a subsequence for some start k.
#[derive(Debug, Clone)]
pub struct VisitCycle<'a> {
    /// Corners (x, y), m.
    pub points: &'a [[f64; 2]],
    /// Tolerance, m.
    pub tolerance_m: f64,
    /// Accept the reverse order too.
    pub either_direction: bool,
}

const KIND: &str = "visit_cycle";

impl Criterion for VisitCycle<'_> {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let n = self.points.len();
        if n == 0 {
            return CriterionResult::pass(KIND, "no corners to visit", None);
        }
        // Corner entries (corner index, time).
        let mut entries: Vec<(usize, u64)> = Vec::new();
        let mut closest = vec![(f64::INFINITY, 0u64); n];
        for s in ctx.view.airborne() {
            for (k, q) in self.points.iter().enumerate() {
                let d = ((s.p.x - q[0]).powi(2) + (s.p.y - q[1]).powi(2)).sqrt();
                if d < closest[k].0 {
                    closest[k] = (d, s.t_us);
                }
                if d <= self.tolerance_m && entries.last().map(|e| e.0) != Some(k) {
                    entries.push((k, s.t_us));
                }
            }
        }
        let dirs: &[i64] = if self.either_direction {
            &[1, -1]
        } else {
            &[1]
        };
        let mut best: (usize, usize, i64) = (0, 0, 1); // (matched, start, dir)
        for start in 0..n {
            for &dir in dirs {
                let want = |j: usize| -> usize {
                    ((start as i64 + dir * j as i64).rem_euclid(n as i64)) as usize
                };
                let mut j = 0usize;
                let mut done_at = None;
                for e in &entries {
                    if e.0 == want(j) {
                        j += 1;
                        if j == n + 1 {
                            done_at = Some(e.1);
                            break;
                        }
                    }
                }
                if let Some(t) = done_at {
                    let order: Vec<String> =
                        (0..=n).map(|j| fmt_xy(self.points[want(j)])).collect();
                    return CriterionResult::pass(
                        KIND,
                        format!("closed the loop {} at t={}", order.join(" -> "), fmt_t(t)),
                        Some(t),
                    );
                }
                if j > best.0 {
                    best = (j, start, dir);
                }
            }
        }
        // Explain the best partial cycle.
        let (matched, start, dir) = best;
        let want = |j: usize| ((start as i64 + dir * j as i64).rem_euclid(n as i64)) as usize;
        let reason = if entries.is_empty() {
            let (k, (d, t)) = closest
                .iter()
                .enumerate()
                .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
                .map(|(k, c)| (k, *c))
                .unwrap_or((0, (f64::INFINITY, 0)));
            format!(
                "never came within {} m of any corner: closest {:.2} m from {} at t={}",
                self.tolerance_m,
                d,
                fmt_xy(self.points[k]),
                fmt_t(t)
            )
        } else {
            let done: Vec<String> = (0..matched).map(|j| fmt_xy(self.points[want(j)])).collect();
            let missing = want(matched);
            let (d, t) = closest[missing];
            if matched == n {
                format!(
                    "visited {} but did not close the loop back to {}",
                    done.join(" -> "),
                    fmt_xy(self.points[missing])
                )
            } else if d > self.tolerance_m {
                format!(
                    "visited {} but never came within {} m of {}: closest {:.2} m at t={}",
                    done.join(" -> "),
                    self.tolerance_m,
                    fmt_xy(self.points[missing]),
                    d,
                    fmt_t(t)
                )
            } else {
                format!(
                    "visited {} but then not {} in cyclic order",
                    done.join(" -> "),
                    fmt_xy(self.points[missing])
                )
            }
        };
        CriterionResult::fail(KIND, reason, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::SuccessCriterion;

    const SQ: [[f64; 2]; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];

    fn run(route: &[[f64; 3]], either: bool) -> CriterionResult {
        let t = task(vec![SuccessCriterion::VisitCycle {
            points: SQ.to_vec(),
            tolerance_m: 0.3,
            either_direction: either,
        }]);
        let mut l = log(vec![]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        VisitCycle {
            points: &SQ,
            tolerance_m: 0.3,
            either_direction: either,
        }
        .check(&ctx)
    }

    const CCW: [[f64; 3]; 7] = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [2.0, 0.0, 1.0],
        [2.0, 2.0, 1.0],
        [0.0, 2.0, 1.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
    ];

    #[test]
    fn square_passes_both_ways() {
        let r = run(&CCW, false);
        assert!(r.passed, "{}", r.reason);
        let mut cw = CCW;
        cw[2] = [0.0, 2.0, 1.0];
        cw[4] = [2.0, 0.0, 1.0];
        assert!(run(&cw, true).passed);
        let r = run(&cw, false);
        assert!(!r.passed, "{}", r.reason);
    }

    #[test]
    fn open_loop_fails() {
        let r = run(&CCW[..5], true);
        assert!(!r.passed);
        assert!(
            r.reason
                .contains("did not close the loop back to (0.00, 0.00)"),
            "{}",
            r.reason
        );
    }

    #[test]
    fn too_small_square_fails_with_distance() {
        let r = run(
            &[
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [1.0, 0.0, 1.0],
                [1.0, 1.0, 1.0],
                [0.0, 1.0, 1.0],
                [0.0, 0.0, 1.0],
            ],
            true,
        );
        assert!(!r.passed);
        assert!(
            r.reason.contains("never came within 0.3 m of"),
            "{}",
            r.reason
        );
    }
}
