//! `pass_over`: pass over an object's footprint within a height band.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{dist_to_object, fmt_nwu, fmt_t, over_footprint};
use srdrone_msg::Vec3;

/// Some airborne sample over the footprint of `object` with z in
/// `[z_min, z_max]`.
#[derive(Debug, Clone)]
pub struct PassOver<'a> {
    /// Object id.
    pub object: &'a str,
    /// Lower z bound, m.
    pub z_min: f64,
    /// Upper z bound, m.
    pub z_max: f64,
}

const KIND: &str = "pass_over";

impl Criterion for PassOver<'_> {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let Some(obj) = ctx.object(self.object) else {
            return CriterionResult::fail(
                KIND,
                format!("object {} is not in the flight's world", self.object),
                None,
            );
        };
        let cz = obj.shape.center().z;
        let mut over_z: Vec<(f64, u64)> = Vec::new();
        let mut closest: Option<(f64, u64)> = None;
        for s in ctx.view.airborne() {
            if over_footprint(s.p, &obj.shape) {
                if s.p.z >= self.z_min && s.p.z <= self.z_max {
                    return CriterionResult::pass(
                        KIND,
                        format!(
                            "passed over {} at {} at t={}",
                            self.object,
                            fmt_nwu(s.p),
                            fmt_t(s.t_us)
                        ),
                        Some(s.t_us),
                    );
                }
                over_z.push((s.p.z, s.t_us));
            } else {
                let flat = Vec3::new(s.p.x, s.p.y, cz);
                let d = dist_to_object(flat, &obj.shape);
                if closest.is_none_or(|c| d < c.0) {
                    closest = Some((d, s.t_us));
                }
            }
        }
        if let Some(&(z, t)) = over_z.first() {
            let (lo, hi) = over_z
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (z, _)| {
                    (a.min(*z), b.max(*z))
                });
            return CriterionResult::fail(
                KIND,
                format!(
                    "passed over {} only at z {:.2}-{:.2} m (first at z={:.2} at t={}), not in [{}, {}]",
                    self.object,
                    lo,
                    hi,
                    z,
                    fmt_t(t),
                    self.z_min,
                    self.z_max
                ),
                Some(t),
            );
        }
        match closest {
            Some((d, t)) => CriterionResult::fail(
                KIND,
                format!(
                    "never passed over {}'s footprint: closest {:.2} m beside it (horizontally) at t={}",
                    self.object,
                    d,
                    fmt_t(t)
                ),
                Some(t),
            ),
            None => CriterionResult::fail(KIND, "never airborne", None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::{SceneObject, Shape};

    fn run(route: &[[f64; 3]]) -> CriterionResult {
        let t = task(vec![]);
        let mut l = log(vec![SceneObject {
            id: "cylinder-1".into(),
            shape: Shape::Cylinder {
                center: Vec3::new(1.0, 1.0, 0.0),
                radius: 0.25,
                height: 0.6,
            },
        }]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        PassOver {
            object: "cylinder-1",
            z_min: 0.8,
            z_max: 1.3,
        }
        .check(&ctx)
    }

    #[test]
    fn over_at_1m_passes_too_high_and_beside_fail() {
        assert!(run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [2.0, 2.0, 1.0]]).passed);
        let high = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 2.0], [2.0, 2.0, 2.0]]);
        assert!(
            !high.passed && high.reason.contains("only at z 2.00-2.00 m"),
            "{}",
            high.reason
        );
        let beside = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [2.0, 0.0, 1.0]]);
        assert!(
            !beside.passed
                && beside
                    .reason
                    .starts_with("never passed over cylinder-1's footprint: closest 0.75 m"),
            "{}",
            beside.reason
        );
    }
}
