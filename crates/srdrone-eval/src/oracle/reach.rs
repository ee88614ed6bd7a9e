//! `reach`: come within a horizontal tolerance of a point.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_t, fmt_xy};

/// Some sample within `tolerance_m` (horizontally) of the point, with z in
/// the optional band.
#[derive(Debug, Clone)]
pub struct Reach {
    /// Point (x, y), m.
    pub point: [f64; 2],
    /// Tolerance, m.
    pub tolerance_m: f64,
    /// Optional z band, m.
    pub z: Option<[f64; 2]>,
}

const KIND: &str = "reach";

impl Criterion for Reach {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let q = self.point;
        let mut closest: Option<(f64, u64, f64)> = None;
        for s in &ctx.view.samples {
            let d = ((s.p.x - q[0]).powi(2) + (s.p.y - q[1]).powi(2)).sqrt();
            let z_ok = self.z.is_none_or(|b| s.p.z >= b[0] && s.p.z <= b[1]);
            if d <= self.tolerance_m && z_ok {
                return CriterionResult::pass(
                    KIND,
                    format!(
                        "reached {} within {} m ({:.2} m at t={})",
                        fmt_xy(q),
                        self.tolerance_m,
                        d,
                        fmt_t(s.t_us)
                    ),
                    Some(s.t_us),
                );
            }
            if closest.is_none_or(|c| d < c.0) {
                closest = Some((d, s.t_us, s.p.z));
            }
        }
        let band = self
            .z
            .map(|b| format!(" at z in [{}, {}]", b[0], b[1]))
            .unwrap_or_default();
        match closest {
            Some((d, t, z)) if d <= self.tolerance_m => CriterionResult::fail(
                KIND,
                format!(
                    "came within {:.2} m of {} at t={} but at z={:.2}, not{band}",
                    d,
                    fmt_xy(q),
                    fmt_t(t),
                    z
                ),
                Some(t),
            ),
            Some((d, t, _)) => CriterionResult::fail(
                KIND,
                format!(
                    "never came within {} m of {}{band}: closest {:.2} m at t={}",
                    self.tolerance_m,
                    fmt_xy(q),
                    d,
                    fmt_t(t)
                ),
                Some(t),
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
    fn reach_pass_fail_and_band() {
        let t = task(vec![]);
        let mut l = log(vec![]);
        fly(
            &mut l,
            &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [3.0, 1.0, 1.0]],
            1.0,
        );
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        let mut c = Reach {
            point: [3.2, 1.0],
            tolerance_m: 0.3,
            z: None,
        };
        assert!(c.check(&ctx).passed);
        c.point = [4.0, 1.0];
        let r = c.check(&ctx);
        assert!(!r.passed);
        assert!(
            r.reason
                .starts_with("never came within 0.3 m of (4.00, 1.00): closest 1.00 m at t="),
            "{}",
            r.reason
        );
        c.point = [3.0, 1.0];
        c.z = Some([1.5, 2.0]);
        let r = c.check(&ctx);
        assert!(
            !r.passed && r.reason.contains("not at z in [1.5, 2]"),
            "{}",
            r.reason
        );
    }
}
