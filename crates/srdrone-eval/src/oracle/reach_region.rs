//! `reach_region`: get into a region given by optional bounds.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_nwu, fmt_t};

/// Some sample with x and y within the given bounds.
#[derive(Debug, Clone)]
pub struct ReachRegion {
    /// x ≥ this, m.
    pub x_min: Option<f64>,
    /// x ≤ this, m.
    pub x_max: Option<f64>,
    /// y ≥ this, m.
    pub y_min: Option<f64>,
    /// y ≤ this, m.
    pub y_max: Option<f64>,
}

const KIND: &str = "reach_region";

impl ReachRegion {
    fn describe(&self) -> String {
        let mut parts = Vec::new();
        if let Some(v) = self.x_min {
            parts.push(format!("x >= {v}"));
        }
        if let Some(v) = self.x_max {
            parts.push(format!("x <= {v}"));
        }
        if let Some(v) = self.y_min {
            parts.push(format!("y >= {v}"));
        }
        if let Some(v) = self.y_max {
            parts.push(format!("y <= {v}"));
        }
        if parts.is_empty() {
            "anywhere".into()
        } else {
            parts.join(", ")
        }
    }

    /// How far `(x, y)` is outside the region (0 inside).
    fn gap(&self, x: f64, y: f64) -> f64 {
        let gx = self.x_min.map_or(0.0, |v| (v - x).max(0.0))
            + self.x_max.map_or(0.0, |v| (x - v).max(0.0));
        let gy = self.y_min.map_or(0.0, |v| (v - y).max(0.0))
            + self.y_max.map_or(0.0, |v| (y - v).max(0.0));
        (gx * gx + gy * gy).sqrt()
    }
}

impl Criterion for ReachRegion {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let mut best: Option<(f64, &crate::flight::Sample)> = None;
        for s in &ctx.view.samples {
            let g = self.gap(s.p.x, s.p.y);
            if g == 0.0 {
                return CriterionResult::pass(
                    KIND,
                    format!(
                        "reached {} at {} at t={}",
                        self.describe(),
                        fmt_nwu(s.p),
                        fmt_t(s.t_us)
                    ),
                    Some(s.t_us),
                );
            }
            if best.is_none_or(|b| g < b.0) {
                best = Some((g, s));
            }
        }
        match best {
            Some((g, s)) => CriterionResult::fail(
                KIND,
                format!(
                    "never reached {}: closest {:.2} m short at {} at t={}",
                    self.describe(),
                    g,
                    fmt_nwu(s.p),
                    fmt_t(s.t_us)
                ),
                Some(s.t_us),
            ),
            None => CriterionResult::fail(KIND, "no telemetry", None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;

    #[test]
    fn region_pass_and_fail() {
        let t = task(vec![]);
        let mut l = log(vec![]);
        fly(
            &mut l,
            &[
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, 1.0, 1.0],
                [2.0, 1.0, 1.0],
            ],
            1.0,
        );
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        let mut c = ReachRegion {
            x_min: Some(1.9),
            x_max: None,
            y_min: None,
            y_max: None,
        };
        assert!(c.check(&ctx).passed);
        c.x_min = Some(2.3);
        let r = c.check(&ctx);
        assert!(!r.passed);
        assert!(
            r.reason
                .starts_with("never reached x >= 2.3: closest 0.30 m short"),
            "{}",
            r.reason
        );
    }
}
