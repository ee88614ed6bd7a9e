//! `avoid_no_fly_zones`: never enter a no-fly zone grown by a margin.

use srdrone_msg::Shape;

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_nwu, fmt_t, signed_dist_nfz};

/// Never inside any no-fly zone of the world grown by `margin_m` (the
/// drone radius), checked on every sample.
#[derive(Debug, Clone)]
pub struct AvoidNoFlyZones {
    /// Growth of the zones, m.
    pub margin_m: f64,
}

const KIND: &str = "avoid_no_fly_zones";

impl Criterion for AvoidNoFlyZones {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let zones: Vec<_> = ctx
            .all_objects()
            .into_iter()
            .filter_map(|o| match &o.shape {
                Shape::NoFlyZone {
                    polygon,
                    z_min,
                    z_max,
                } => Some((o.id.as_str(), polygon, *z_min, *z_max)),
                _ => None,
            })
            .collect();
        if zones.is_empty() {
            return CriterionResult::pass(KIND, "no no-fly zones in the world", None);
        }
        let mut closest: Option<(f64, &str, u64)> = None;
        for s in &ctx.view.samples {
            for (id, poly, lo, hi) in &zones {
                let d = signed_dist_nfz(s.p, poly, *lo, *hi);
                if d < self.margin_m {
                    return CriterionResult::fail(
                        KIND,
                        format!(
                            "entered no-fly zone {id} (grown by {} m) at {} at t={}, {:.2} m deep",
                            self.margin_m,
                            fmt_nwu(s.p),
                            fmt_t(s.t_us),
                            self.margin_m - d
                        ),
                        Some(s.t_us),
                    );
                }
                if closest.is_none_or(|c| d < c.0) {
                    closest = Some((d, id, s.t_us));
                }
            }
        }
        let (d, id, t) = closest.unwrap_or((f64::INFINITY, "-", 0));
        CriterionResult::pass(
            KIND,
            format!(
                "stayed out of every no-fly zone (closest {:.2} m from {id} at t={})",
                d,
                fmt_t(t)
            ),
            None,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::SceneObject;

    fn nfz() -> SceneObject {
        SceneObject {
            id: "nfz-1".into(),
            shape: Shape::NoFlyZone {
                polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
                z_min: None,
                z_max: None,
            },
        }
    }

    fn run(route: &[[f64; 3]]) -> CriterionResult {
        let t = task(vec![]);
        let mut l = log(vec![nfz()]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        AvoidNoFlyZones { margin_m: 0.3 }.check(&ctx)
    }

    #[test]
    fn straight_through_fails() {
        let r = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [4.0, 1.0, 1.0]]);
        assert!(!r.passed);
        assert!(
            r.reason
                .starts_with("entered no-fly zone nfz-1 (grown by 0.3 m) at NWU("),
            "{}",
            r.reason
        );
    }

    #[test]
    fn detour_passes_and_grazing_fails() {
        let ok = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, -0.5, 1.0],
            [2.5, -0.5, 1.0],
            [4.0, 1.0, 1.0],
        ]);
        assert!(ok.passed, "{}", ok.reason);
        let graze = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, -0.2, 1.0],
            [2.5, -0.2, 1.0],
        ]);
        assert!(!graze.passed);
    }
}
