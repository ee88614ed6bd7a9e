//! The shared behaviour of the six `Move*` nodes: a body-frame offset
//! (rotated by the current heading) from the reference pose.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError, PortDecl};
use srdrone_msg::Vec3;

use super::common::{require_airborne, timeout_port, Act, DroneAction, MotionGoal, Step};
use crate::envelope::TargetKind;
use crate::types::Distance;

/// A relative move along a body axis (FLU unit vector).
#[derive(Debug)]
pub struct RelativeMove {
    id: &'static str,
    axis: Vec3,
    goal: MotionGoal,
}

impl RelativeMove {
    /// A move of node `id` along body `axis`.
    pub fn new(id: &'static str, axis: Vec3) -> Self {
        RelativeMove {
            id,
            axis,
            goal: MotionGoal::new(Vec3::ZERO, 0.0),
        }
    }
}

/// The port name of node `id`: `<id>_distance`.
pub fn port_name(id: &str) -> String {
    format!("{id}_distance")
}

/// The declaration of a relative move.
pub fn decl(id: &str, what: &str) -> NodeDecl {
    NodeDecl::action(id)
        .description(&format!(
            "Move {what} by a distance relative to the drone's current pose and heading, keeping \
             altitude and heading otherwise. RUNNING while moving; SUCCESS when holding within 0.1 m \
             of the target; FAILURE on timeout or when the safety envelope refuses the path."
        ))
        .port(
            PortDecl::input::<Distance>(&port_name(id))
                .description(&format!("Distance to move {what}"))
                .unit("m")
                .format("number"),
        )
        .port(timeout_port(30.0))
}

impl DroneAction for RelativeMove {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let dist: Distance = act.input(ctx, &port_name(self.id))?;
        if let Some(s) = require_airborne(act.d, self.id) {
            return Ok(s);
        }
        let (p, yaw) = act.d.reference_pose();
        let target = p + (self.axis * dist.x).body_to_world(yaw);
        act.note(
            "target",
            srdrone_bt::PortValue::to_port_string(&crate::types::Position3D::from(target)),
        );
        self.goal = MotionGoal::new(target, yaw);
        Ok(self.goal.command(act.d, TargetKind::Flight))
    }

    fn running(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        Ok(if self.goal.reached(act.d) {
            Step::Success
        } else {
            Step::Running
        })
    }
}
