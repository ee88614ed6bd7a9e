//! `land_on`: end the flight landed on an object.

use srdrone_msg::LandedState;

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_nwu, fmt_t, fmt_xy};

/// The flight ends landed (last sample on the ground, after having been
/// airborne) with the drone within `tolerance_m` (horizontally) of the
/// centre of `object`.
#[derive(Debug, Clone)]
pub struct LandOn<'a> {
    /// Landing-mark id.
    pub object: &'a str,
    /// Tolerance, m.
    pub tolerance_m: f64,
}

const KIND: &str = "land_on";

impl Criterion for LandOn<'_> {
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
        let c = obj.shape.center();
        let Some(last) = ctx.view.last() else {
            return CriterionResult::fail(KIND, "no telemetry", None);
        };
        if !ctx.view.samples.iter().any(|s| s.airborne) {
            return CriterionResult::fail(KIND, "never took off", None);
        }
        let landed = last.landed == LandedState::OnGround
            || (last.landed == LandedState::Unknown && !last.airborne);
        if !landed {
            return CriterionResult::fail(
                KIND,
                format!(
                    "the flight ended airborne at {} at t={}, not landed on {}",
                    fmt_nwu(last.p),
                    fmt_t(last.t_us),
                    self.object
                ),
                Some(last.t_us),
            );
        }
        let d = last.p.dist_xy(c);
        if d <= self.tolerance_m {
            CriterionResult::pass(
                KIND,
                format!(
                    "landed {:.2} m from {}'s centre {} at t={}",
                    d,
                    self.object,
                    fmt_xy([c.x, c.y]),
                    fmt_t(last.t_us)
                ),
                Some(last.t_us),
            )
        } else {
            CriterionResult::fail(
                KIND,
                format!(
                    "landed at {} at t={}, {:.2} m from {}'s centre {} (tolerance {} m)",
                    fmt_nwu(last.p),
                    fmt_t(last.t_us),
                    d,
                    self.object,
                    fmt_xy([c.x, c.y]),
                    self.tolerance_m
                ),
                Some(last.t_us),
            )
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
            id: "mark-1".into(),
            shape: Shape::LandingMark {
                center: Vec3::new(4.0, 1.5, 0.0),
                size: 0.6,
            },
        }]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        LandOn {
            object: "mark-1",
            tolerance_m: 0.3,
        }
        .check(&ctx)
    }

    #[test]
    fn land_on_pass_miss_and_airborne() {
        let ok = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [4.1, 1.5, 1.0],
            [4.1, 1.5, 0.0],
        ]);
        assert!(ok.passed, "{}", ok.reason);
        let miss = run(&[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [3.0, 1.5, 1.0],
            [3.0, 1.5, 0.0],
        ]);
        assert!(
            !miss.passed
                && miss
                    .reason
                    .contains("1.00 m from mark-1's centre (4.00, 1.50)"),
            "{}",
            miss.reason
        );
        let air = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [4.0, 1.5, 1.0]]);
        assert!(
            !air.passed && air.reason.starts_with("the flight ended airborne"),
            "{}",
            air.reason
        );
    }
}
