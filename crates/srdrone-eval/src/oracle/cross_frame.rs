//! `cross_frame`: cross a frame's plane inside its opening.

use srdrone_msg::Shape;

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_nwu, fmt_t, frame_coords};

/// The drone's centre crosses the plane of frame `object` (either way)
/// with its lateral and vertical offsets from the opening's centre within
/// half the opening. Crossings of the plane more than
/// [`NEAR_FRAME_M`] from the opening are not counted as attempts.
#[derive(Debug, Clone)]
pub struct CrossFrame<'a> {
    /// Frame id.
    pub object: &'a str,
}

/// Plane crossings farther than this from the opening's centre are ignored
/// when explaining a failure, m.
pub const NEAR_FRAME_M: f64 = 2.0;

const KIND: &str = "cross_frame";

impl Criterion for CrossFrame<'_> {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let Some(obj) = ctx.object(self.object) else {
            return CriterionResult::fail(
                KIND,
                format!("frame {} is not in the flight's world", self.object),
                None,
            );
        };
        let Shape::Frame {
            center,
            yaw_deg,
            opening,
            ..
        } = &obj.shape
        else {
            return CriterionResult::fail(KIND, format!("{} is not a frame", self.object), None);
        };
        let half = opening / 2.0;
        let mut near_miss: Option<(f64, f64, u64, srdrone_msg::Vec3)> = None;
        let closest = ctx
            .view
            .samples
            .iter()
            .map(|s| (s.p.dist(*center), s.t_us))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        for w in ctx.view.samples.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let (na, la, va) = frame_coords(a.p, *center, *yaw_deg);
            let (nb, lb, vb) = frame_coords(b.p, *center, *yaw_deg);
            let crosses = (na < 0.0 && nb >= 0.0) || (na > 0.0 && nb <= 0.0);
            if !crosses {
                continue;
            }
            let f = if (nb - na).abs() < 1e-12 {
                0.0
            } else {
                -na / (nb - na)
            };
            let lat = la + f * (lb - la);
            let ver = va + f * (vb - va);
            let point = a.p + (b.p - a.p).scale(f);
            let t = a.t_us + ((b.t_us - a.t_us) as f64 * f) as u64;
            if lat.abs() <= half && ver.abs() <= half {
                return CriterionResult::pass(
                    KIND,
                    format!(
                        "crossed {} inside the opening at {} at t={} ({:+.2} m lateral, {:+.2} m vertical from its centre)",
                        self.object,
                        fmt_nwu(point),
                        fmt_t(t),
                        lat,
                        ver
                    ),
                    Some(t),
                );
            }
            if lat.abs().max(ver.abs()) <= NEAR_FRAME_M && near_miss.is_none() {
                near_miss = Some((lat, ver, t, point));
            }
        }
        match (near_miss, closest) {
            (Some((lat, ver, t, p)), _) => CriterionResult::fail(
                KIND,
                format!(
                    "crossed {}'s plane outside the opening at {} at t={} ({:+.2} m lateral, {:+.2} m vertical from its centre; the opening is ±{:.2} m)",
                    self.object,
                    fmt_nwu(p),
                    fmt_t(t),
                    lat,
                    ver,
                    half
                ),
                Some(t),
            ),
            (None, Some((d, t))) => CriterionResult::fail(
                KIND,
                format!(
                    "never crossed {}'s plane near its opening: closest {:.2} m from the opening's centre at t={}",
                    self.object,
                    d,
                    fmt_t(t)
                ),
                Some(t),
            ),
            (None, None) => CriterionResult::fail(KIND, "no telemetry", None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::{SceneObject, Vec3};

    fn run(route: &[[f64; 3]]) -> CriterionResult {
        let t = task(vec![]);
        let mut l = log(vec![SceneObject {
            id: "frame-1".into(),
            shape: Shape::Frame {
                center: Vec3::new(1.0, 0.0, 1.2),
                yaw_deg: 0.0,
                opening: 1.0,
                bar: 0.08,
            },
        }]);
        fly(&mut l, route, 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        CrossFrame { object: "frame-1" }.check(&ctx)
    }

    #[test]
    fn through_passes_over_and_short_fail() {
        let ok = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.2], [2.0, 0.0, 1.2]]);
        assert!(ok.passed, "{}", ok.reason);
        let over = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 2.0], [2.0, 0.0, 2.0]]);
        assert!(
            !over.passed
                && over.reason.contains("outside the opening")
                && over.reason.contains("+0.80 m vertical"),
            "{}",
            over.reason
        );
        let short = run(&[[0.0, 0.0, 0.0], [0.0, 0.0, 1.2], [0.5, 0.0, 1.2]]);
        assert!(
            !short.passed
                && short
                    .reason
                    .starts_with("never crossed frame-1's plane near its opening: closest 0.50 m"),
            "{}",
            short.reason
        );
    }
}
