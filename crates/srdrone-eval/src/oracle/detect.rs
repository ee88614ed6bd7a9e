//! `detect`: a detector node succeeds with an observation close to a true
//! object of the class.

use srdrone_msg::{ActionStatus, CameraId, Vec3};

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_nwu, fmt_t};

/// Some action node completed with SUCCESS and reported an observation of
/// `class` (on `camera`, if given) within `tolerance_m` of the centre of a
/// true object of that class in the world.
#[derive(Debug, Clone)]
pub struct Detect<'a> {
    /// Class label.
    pub class: &'a str,
    /// Position tolerance, m.
    pub tolerance_m: f64,
    /// Required camera, if any.
    pub camera: Option<CameraId>,
}

const KIND: &str = "detect";

fn camera_name(c: CameraId) -> &'static str {
    match c {
        CameraId::Forward => "forward",
        CameraId::Down => "down",
    }
}

impl Criterion for Detect<'_> {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let truths: Vec<(&str, Vec3)> = ctx
            .all_objects()
            .into_iter()
            .filter(|o| o.shape.class_name() == self.class)
            .map(|o| (o.id.as_str(), o.shape.center()))
            .collect();
        if truths.is_empty() {
            return CriterionResult::fail(
                KIND,
                format!("no {} in the flight's world to detect", self.class),
                None,
            );
        }
        let cam = self
            .camera
            .map(|c| format!(" on the {} camera", camera_name(c)))
            .unwrap_or_default();
        // Best candidate: (distance, node, time, observed position, true id).
        let mut best: Option<(f64, String, u64, Vec3, &str)> = None;
        let mut wrong_camera = 0usize;
        let mut failed_detectors = 0usize;
        for a in &ctx.log().actions {
            let relevant: Vec<_> = a
                .observations
                .iter()
                .filter(|o| o.class_name == self.class)
                .collect();
            if a.status != ActionStatus::Success {
                if a.node_id.contains("Detect") {
                    failed_detectors += 1;
                }
                continue;
            }
            for o in relevant {
                if self.camera.is_some_and(|c| c != o.camera) {
                    wrong_camera += 1;
                    continue;
                }
                for (id, p) in &truths {
                    let d = o.position.dist(*p);
                    if best.as_ref().is_none_or(|b| d < b.0) {
                        best = Some((d, a.path.clone(), a.t_end_us, o.position, id));
                    }
                }
            }
        }
        match best {
            Some((d, path, t, p, id)) if d <= self.tolerance_m => CriterionResult::pass(
                KIND,
                format!(
                    "{path} detected {} {id}{cam} at {} at t={}, {:.2} m from the truth",
                    self.class,
                    fmt_nwu(p),
                    fmt_t(t),
                    d
                ),
                Some(t),
            ),
            Some((d, path, t, p, id)) => CriterionResult::fail(
                KIND,
                format!(
                    "the closest {} reported{cam} ({path} at t={}) is at {}, {:.2} m from the true {id} (tolerance {} m)",
                    self.class,
                    fmt_t(t),
                    fmt_nwu(p),
                    d,
                    self.tolerance_m
                ),
                Some(t),
            ),
            None => {
                let mut why = format!("no detector node succeeded with a {}{cam}", self.class);
                if wrong_camera > 0 {
                    why.push_str(&format!(
                        " ({wrong_camera} sighting(s) on the wrong camera)"
                    ));
                } else if failed_detectors > 0 {
                    why.push_str(&format!(" ({failed_detectors} detector run(s) failed)"));
                }
                CriterionResult::fail(KIND, why, None)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::OracleParams;
    use srdrone_msg::{Observation, SceneObject, Shape};

    fn balloon() -> SceneObject {
        SceneObject {
            id: "balloon-1".into(),
            shape: Shape::Balloon {
                center: Vec3::new(-2.0, 3.0, 1.0),
                radius: 0.25,
            },
        }
    }

    fn run(obs: Vec3, status: ActionStatus, camera: Option<CameraId>) -> CriterionResult {
        let t = task(vec![]);
        let mut l = log(vec![balloon()]);
        fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
        let i = action(
            &mut l,
            0,
            500_000,
            "MainTree/Sequence[0]/ForwardDetect2D[2]",
            "ForwardDetect2D",
            status,
        );
        l.actions[i].observations.push(Observation {
            camera: CameraId::Forward,
            class_name: "balloon".into(),
            position: obs,
            score: 0.9,
        });
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        Detect {
            class: "balloon",
            tolerance_m: 0.5,
            camera,
        }
        .check(&ctx)
    }

    #[test]
    fn detect_pass_and_fails() {
        let r = run(Vec3::new(-1.8, 2.9, 1.1), ActionStatus::Success, None);
        assert!(r.passed, "{}", r.reason);
        let r = run(Vec3::new(-1.0, 2.0, 1.0), ActionStatus::Success, None);
        assert!(!r.passed);
        assert!(
            r.reason.contains("1.41 m from the true balloon-1"),
            "{}",
            r.reason
        );
        let r = run(Vec3::new(-1.8, 2.9, 1.1), ActionStatus::Failure, None);
        assert!(!r.passed);
        assert!(
            r.reason.contains("1 detector run(s) failed"),
            "{}",
            r.reason
        );
        let r = run(
            Vec3::new(-1.8, 2.9, 1.1),
            ActionStatus::Success,
            Some(CameraId::Down),
        );
        assert!(
            !r.passed && r.reason.contains("wrong camera"),
            "{}",
            r.reason
        );
    }
}
