//! `FlyToCoordinates`: fly to an absolute point, holding the yaw.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError, PortDecl};

use super::common::{require_airborne, timeout_port, Act, DroneAction, MotionGoal, Step};
use crate::envelope::TargetKind;
use crate::types::Position3D;

/// Port: absolute target.
pub const COORDINATES: &str = "coordinates";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action("FlyToCoordinates")
        .description(
            "Fly in a straight line to an absolute point, keeping the current heading. RUNNING while \
             flying; SUCCESS when holding within 0.1 m of the point; FAILURE on timeout or when the \
             safety envelope refuses the path (no-fly zone, geofence, altitude limits).",
        )
        .port(
            PortDecl::input::<Position3D>(COORDINATES)
                .description("Absolute target point, NWU frame (x forward at start, y left, z up); may be a blackboard entry such as {frame_position}")
                .unit("m")
                .format("x;y;z"),
        )
        .port(timeout_port(30.0))
}

/// The node.
#[derive(Debug)]
pub struct FlyToCoordinates {
    goal: MotionGoal,
}

impl Default for FlyToCoordinates {
    fn default() -> Self {
        FlyToCoordinates {
            goal: MotionGoal::new(srdrone_msg::Vec3::ZERO, 0.0),
        }
    }
}

impl DroneAction for FlyToCoordinates {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let target: Position3D = act.input(ctx, COORDINATES)?;
        if let Some(s) = require_airborne(act.d, "FlyToCoordinates") {
            return Ok(s);
        }
        let (_, yaw) = act.d.reference_pose();
        self.goal = MotionGoal::new(target.vec(), yaw);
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
