//! `SendVelocity`: command a body-frame velocity.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError, PortDecl};
use srdrone_msg::Vec3;

use super::common::{require_airborne, timeout_port, Act, DroneAction, Step};
use crate::types::Position3D;

/// The node ID (also its port name, as in the reference).
pub const ID: &str = "SendVelocity";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Command a velocity in the body frame (forward, left, up). RUNNING until the measured \
             body-frame velocity is within 0.1 m/s of the command on every axis, then SUCCESS; the \
             velocity command stays active until the next motion node (use a motion node or Land \
             after it). The envelope refuses a command whose 2 s straight extrapolation leaves the \
             safe region.",
        )
        .port(
            PortDecl::input::<Position3D>(ID)
                .description("Velocity vx;vy;vz in the body frame (x forward, y left, z up)")
                .unit("m/s")
                .format("vx;vy;vz"),
        )
        .port(timeout_port(10.0))
}

/// The node.
#[derive(Debug, Default)]
pub struct SendVelocity {
    cmd: Vec3,
}

impl DroneAction for SendVelocity {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let v: Position3D = act.input(ctx, ID)?;
        if let Some(s) = require_airborne(act.d, ID) {
            return Ok(s);
        }
        self.cmd = v.vec();
        Ok(match act.d.command_velocity_body(self.cmd) {
            Ok(()) => Step::Running,
            Err((c, r)) => Step::Fail(c, r),
        })
    }

    fn running(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        // Compare in one frame (bug B8): measured world velocity → body.
        let vb = act.d.velocity().world_to_body(act.d.yaw());
        let lim = act.d.limits.max_speed_m_s;
        let n = self.cmd.norm();
        let cmd = if n > lim {
            self.cmd * (lim / n)
        } else {
            self.cmd
        };
        let e = vb - cmd;
        Ok(if e.x.abs() < 0.1 && e.y.abs() < 0.1 && e.z.abs() < 0.1 {
            Step::Success
        } else {
            Step::Running
        })
    }
}
