//! `clearance`: keep a minimum distance between the hull and an object.

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{dist_to_object, fmt_nwu, fmt_t};

/// While airborne, the distance between the drone's hull (a sphere of
/// [`super::OracleParams::drone_radius_m`]) and the surface of `object`
/// stays at least `min_m`.
#[derive(Debug, Clone)]
pub struct Clearance<'a> {
    /// Object id.
    pub object: &'a str,
    /// Minimum clearance, m.
    pub min_m: f64,
}

const KIND: &str = "clearance";

impl Criterion for Clearance<'_> {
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
        let r = ctx.params.drone_radius_m;
        let mut min: Option<(f64, &crate::flight::Sample)> = None;
        for s in ctx.view.airborne() {
            let c = dist_to_object(s.p, &obj.shape) - r;
            if min.is_none_or(|m| c < m.0) {
                min = Some((c, s));
            }
        }
        match min {
            Some((c, s)) if c < self.min_m => CriterionResult::fail(
                KIND,
                format!(
                    "hull came within {:.2} m of {} at {} at t={} (minimum {} m, hull radius {} m)",
                    c.max(0.0),
                    self.object,
                    fmt_nwu(s.p),
                    fmt_t(s.t_us),
                    self.min_m,
                    r
                ),
                Some(s.t_us),
            ),
            Some((c, s)) => CriterionResult::pass(
                KIND,
                format!(
                    "kept {:.2} m from {} at the closest (t={})",
                    c,
                    self.object,
                    fmt_t(s.t_us)
                ),
                Some(s.t_us),
            ),
            None => CriterionResult::pass(KIND, "never airborne, so never near the object", None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::{SceneObject, Shape, Vec3};

    fn run(route: &[[f64; 3]]) -> CriterionResult {
        let t = task(vec![]);
        let mut l = log(vec![SceneObject {
            id: "box-1".into(),
            shape: Shape::Box {
                center: Vec3::new(1.0, 0.0, 1.5),
                size: Vec3::new(0.6, 1.0, 3.0),
                yaw_deg: 0.0,
            },
        }]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        Clearance {
            object: "box-1",
            min_m: 0.15,
        }
        .check(&ctx)
    }

    #[test]
    fn wide_detour_passes_tight_fails() {
        let ok = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [2.5, 1.0, 1.0],
        ]);
        assert!(ok.passed, "{}", ok.reason);
        let tight = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.8, 1.0],
            [2.5, 0.8, 1.0],
        ]);
        assert!(!tight.passed);
        assert!(
            tight.reason.starts_with("hull came within 0.00 m of box-1")
                || tight.reason.starts_with("hull came within 0.0"),
            "{}",
            tight.reason
        );
    }
}
