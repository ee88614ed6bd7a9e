//! `HLand`: precision landing on a mark seen by the downward camera.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError};
use srdrone_msg::{CameraId, CommandTicket, LandedState, Observation, Vec3, VehicleCommand};

use super::common::{require_airborne, timeout_port, Act, DroneAction, MotionGoal, Step};
use super::detect::{class_port, MIN_SCORE};
use crate::envelope::TargetKind;

/// The node ID.
pub const ID: &str = "HLand";
/// How long to look for the mark before giving up, µs.
const SEARCH_US: u64 = 2_000_000;

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Precision landing on a mark below the drone: find it with the downward camera, centre \
             over it (within 8 cm), then land on it. SUCCESS on touchdown; FAILURE when no mark is in \
             view of the downward camera (fly above it first, e.g. at 1.5–2 m).",
        )
        .port(class_port(Some("landing_mark")))
        .port(timeout_port(40.0))
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Search,
    Align,
    Descend(CommandTicket),
}

/// The node.
#[derive(Debug)]
pub struct HLand {
    class: String,
    phase: Phase,
    t0: u64,
    last_frame: u64,
    sum: Vec3,
    n: u32,
    goal: MotionGoal,
}

impl Default for HLand {
    fn default() -> Self {
        HLand {
            class: String::new(),
            phase: Phase::Search,
            t0: 0,
            last_frame: 0,
            sum: Vec3::ZERO,
            n: 0,
            goal: MotionGoal::new(Vec3::ZERO, 0.0),
        }
    }
}

impl HLand {
    fn look(&mut self, act: &Act<'_>) -> bool {
        if let Some((t, dets, blurred)) =
            act.d
                .detections(CameraId::Down, &self.class, MIN_SCORE, self.last_frame)
        {
            self.last_frame = t;
            if !blurred {
                if let Some(best) = dets.iter().max_by(|a, b| a.score.total_cmp(&b.score)) {
                    let mean = if self.n > 0 {
                        self.sum.scale(1.0 / self.n as f64)
                    } else {
                        best.position
                    };
                    if self.n == 0 || best.position.dist_xy(mean) < 0.5 {
                        self.sum = self.sum + best.position;
                        self.n += 1;
                        return true;
                    }
                }
            }
        }
        false
    }

    fn mark(&self) -> Vec3 {
        self.sum.scale(1.0 / self.n.max(1) as f64)
    }
}

impl DroneAction for HLand {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        self.class = act.input(ctx, "classtype")?;
        if let Some(s) = require_airborne(act.d, ID) {
            return Ok(s);
        }
        self.phase = Phase::Search;
        self.t0 = act.d.time_us();
        self.last_frame = self.t0.saturating_sub(1);
        self.sum = Vec3::ZERO;
        self.n = 0;
        self.running(ctx, act)
    }

    fn running(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let d = act.d;
        let seen = self.look(act);
        match self.phase {
            Phase::Search => {
                if seen && self.n >= 3 {
                    self.phase = Phase::Align;
                    let m = self.mark();
                    let (_, yaw) = d.reference_pose();
                    self.goal = MotionGoal::new(Vec3::new(m.x, m.y, d.position().z), yaw);
                    self.goal.tol_xy = 0.08;
                    self.goal.tol_z = 0.2;
                    self.goal.settle_speed = 0.15;
                    return Ok(self.goal.command(d, TargetKind::Flight));
                }
                if d.time_us() >= self.t0 + SEARCH_US {
                    return Ok(Step::Fail(
                        "no_detection",
                        format!("no {} in view of the down camera within 2 s", self.class),
                    ));
                }
            }
            Phase::Align => {
                if seen {
                    let m = self.mark();
                    if m.dist_xy(self.goal.target) > 0.03 {
                        self.goal.target = Vec3::new(m.x, m.y, self.goal.target.z);
                        if let Step::Fail(c, r) = self.goal.command(d, TargetKind::Flight) {
                            return Ok(Step::Fail(c, r));
                        }
                    }
                }
                if self.goal.reached(d) {
                    let m = self.mark();
                    act.observations.push(Observation {
                        camera: CameraId::Down,
                        class_name: self.class.clone(),
                        position: m,
                        score: 1.0,
                    });
                    act.note("mark", format!("{:.3};{:.3};{:.3}", m.x, m.y, m.z));
                    let t = d.vehicle.borrow_mut().send_command(VehicleCommand::Land);
                    d.clear_target();
                    self.phase = Phase::Descend(t);
                }
            }
            Phase::Descend(t) => {
                if let srdrone_msg::CommandState::Rejected { reason } = poll(d, t) {
                    return Ok(Step::Fail(
                        "command_rejected",
                        format!("land refused: {reason}"),
                    ));
                }
                if d.vehicle.borrow().status().landed == LandedState::OnGround {
                    return Ok(Step::Success);
                }
            }
        }
        Ok(Step::Running)
    }
}

fn poll(d: &crate::drone::DroneCtx, t: CommandTicket) -> srdrone_msg::CommandState {
    d.vehicle.borrow_mut().poll_command(t)
}
