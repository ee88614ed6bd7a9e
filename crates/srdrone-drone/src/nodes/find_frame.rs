//! `FindFrame`: a yaw sweep until the forward camera sees a frame.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError, PortDecl};
use srdrone_msg::{wrap_pi, CameraId, Observation, Vec3};

use super::common::{require_airborne, timeout_port, Act, DroneAction, MotionGoal, Step};
use super::detect::{class_port, MIN_SCORE};
use crate::envelope::TargetKind;
use crate::types::Position3D;

/// The node ID.
pub const ID: &str = "FindFrame";
/// Dwell at each heading, µs.
const DWELL_US: u64 = 500_000;

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Search for an object (default: a square frame) by turning on the spot: look, turn left \
             by `step_deg`, stop, look again, up to a full turn. The yaw is commanded explicitly and \
             each look waits for a steady image. SUCCESS facing the object (its position in \
             `FramePosition` when bound); FAILURE after 360° without a sighting.",
        )
        .port(class_port(Some("frame")))
        .port(
            PortDecl::input::<f64>("step_deg")
                .description("Heading step between two looks")
                .unit("deg")
                .range(5.0, 180.0)
                .default_value("40"),
        )
        .port(
            PortDecl::output::<Position3D>("FramePosition")
                .description("Estimated position of the object found, NWU")
                .unit("m")
                .format("x;y;z"),
        )
        .port(timeout_port(60.0))
}

/// The node.
#[derive(Debug)]
pub struct FindFrame {
    class: String,
    step: f64,
    yaw0: f64,
    pos: Vec3,
    k: u32,
    goal: MotionGoal,
    dwell_since: Option<u64>,
    last_frame: u64,
}

impl Default for FindFrame {
    fn default() -> Self {
        FindFrame {
            class: String::new(),
            step: 0.0,
            yaw0: 0.0,
            pos: Vec3::ZERO,
            k: 0,
            goal: MotionGoal::new(Vec3::ZERO, 0.0),
            dwell_since: None,
            last_frame: 0,
        }
    }
}

impl FindFrame {
    fn heading(&mut self, act: &Act<'_>) -> Step {
        let yaw = wrap_pi(self.yaw0 + self.k as f64 * self.step);
        self.goal = MotionGoal::new(self.pos, yaw);
        self.goal.tol_xy = 0.2;
        self.goal.tol_z = 0.2;
        self.goal.tol_yaw = 3f64.to_radians();
        self.dwell_since = None;
        self.goal.command(act.d, TargetKind::Flight)
    }
}

impl DroneAction for FindFrame {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        self.class = act.input(ctx, "classtype")?;
        let step: f64 = act.input(ctx, "step_deg")?;
        if !(step.is_finite() && step > 0.0) {
            return Ok(Step::Fail(
                "bad_input",
                format!("step_deg must be > 0, got {step}"),
            ));
        }
        if let Some(s) = require_airborne(act.d, ID) {
            return Ok(s);
        }
        self.step = step.to_radians();
        let (p, y) = act.d.reference_pose();
        self.pos = p;
        self.yaw0 = y;
        self.k = 0;
        self.last_frame = act.d.time_us().saturating_sub(1);
        Ok(self.heading(act))
    }

    fn running(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let d = act.d;
        let now = d.time_us();
        match self.dwell_since {
            None => {
                if self.goal.reached(d) && d.yaw_rate().abs() < 10f64.to_radians() {
                    self.dwell_since = Some(now);
                }
            }
            Some(t0) => {
                if let Some((t, dets, blurred)) =
                    d.detections(CameraId::Forward, &self.class, MIN_SCORE, self.last_frame)
                {
                    self.last_frame = t;
                    if !blurred {
                        if let Some(best) = dets.iter().max_by(|a, b| a.score.total_cmp(&b.score)) {
                            act.observations.push(Observation {
                                camera: CameraId::Forward,
                                class_name: self.class.clone(),
                                position: best.position,
                                score: best.score,
                            });
                            if ctx.has_input("FramePosition") {
                                ctx.set_output("FramePosition", Position3D::from(best.position))?;
                            }
                            act.note(
                                "found_at_yaw_deg",
                                format!("{:.1}", self.goal.yaw.to_degrees()),
                            );
                            return Ok(Step::Success);
                        }
                    }
                }
                if now >= t0 + DWELL_US {
                    self.k += 1;
                    if self.k as f64 * self.step >= std::f64::consts::TAU - 1e-6 {
                        return Ok(Step::Fail(
                            "no_detection",
                            format!("no {} seen during a full 360° sweep", self.class),
                        ));
                    }
                    return Ok(self.heading(act));
                }
            }
        }
        Ok(Step::Running)
    }
}
