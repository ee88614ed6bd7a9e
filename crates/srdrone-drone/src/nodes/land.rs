//! `Land`: land at the current position; SUCCESS only on touchdown.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError};
use srdrone_msg::{CommandState, CommandTicket, LandedState, VehicleCommand};

use super::common::{timeout_port, Act, DroneAction, Step};

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action("Land")
        .description(
            "Land at the current position (autopilot landing mode). RUNNING while descending; \
             SUCCESS only when the vehicle reports touchdown (landed state on ground).",
        )
        .port(timeout_port(30.0))
}

/// The node.
#[derive(Debug, Default)]
pub struct Land {
    ticket: Option<CommandTicket>,
}

impl DroneAction for Land {
    fn start(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let d = act.d;
        if d.vehicle.borrow().status().landed == LandedState::OnGround {
            self.ticket = None;
            return Ok(Step::Success);
        }
        self.ticket = Some(d.vehicle.borrow_mut().send_command(VehicleCommand::Land));
        d.clear_target();
        self.running(_ctx, act)
    }

    fn running(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let d = act.d;
        if let Some(t) = self.ticket {
            match poll(d, t) {
                CommandState::Accepted | CommandState::Pending => {}
                other => {
                    return Ok(Step::Fail(
                        "command_rejected",
                        format!("land refused: {other:?}"),
                    ))
                }
            }
        }
        Ok(
            if d.vehicle.borrow().status().landed == LandedState::OnGround {
                Step::Success
            } else {
                Step::Running
            },
        )
    }

    fn stop(&mut self, _d: &crate::drone::DroneCtx) {
        // Keep landing: a halted Land must not leave the drone hovering
        // with a stale setpoint; the next node takes over if it wants.
    }
}

fn poll(d: &crate::drone::DroneCtx, t: CommandTicket) -> srdrone_msg::CommandState {
    d.vehicle.borrow_mut().poll_command(t)
}
