//! `TakeOff`: arm, switch to offboard and climb to `takeoff_target`.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError, PortDecl};
use srdrone_msg::{CommandState, CommandTicket, FlightMode, LandedState, VehicleCommand};

use super::common::{timeout_port, Act, DroneAction, MotionGoal, Step};
use crate::envelope::TargetKind;
use crate::types::Position3D;

/// Port: absolute target.
pub const TAKEOFF_TARGET: &str = "takeoff_target";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action("TakeOff")
        .description(
            "Arm, switch to offboard control and climb to an absolute point (usually straight up \
             from the start, e.g. \"0;0;1.5\"). RUNNING while climbing; SUCCESS when the drone holds \
             within 0.1 m of the target. If already flying, flies to the target.",
        )
        .port(
            PortDecl::input::<Position3D>(TAKEOFF_TARGET)
                .description("Absolute target point after takeoff, NWU frame (x forward at start, y left, z up)")
                .unit("m")
                .format("x;y;z"),
        )
        .port(timeout_port(20.0))
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Arming(CommandTicket),
    Offboard(CommandTicket),
    Climb,
}

/// The node.
#[derive(Debug)]
pub struct TakeOff {
    phase: Phase,
    goal: MotionGoal,
}

impl Default for TakeOff {
    fn default() -> Self {
        TakeOff {
            phase: Phase::Climb,
            goal: MotionGoal::new(srdrone_msg::Vec3::ZERO, 0.0),
        }
    }
}

impl TakeOff {
    fn next(&mut self, act: &mut Act<'_>) -> Step {
        let d = act.d;
        loop {
            match self.phase {
                Phase::Arming(t) => match poll(d, t) {
                    CommandState::Accepted => {
                        // A setpoint must stream before offboard is accepted.
                        if let Step::Fail(c, r) = self.goal.command(d, TargetKind::Vertical) {
                            return Step::Fail(c, r);
                        }
                        let t = d
                            .vehicle
                            .borrow_mut()
                            .send_command(VehicleCommand::SetMode {
                                mode: FlightMode::Offboard,
                            });
                        self.phase = Phase::Offboard(t);
                    }
                    CommandState::Pending => return Step::Running,
                    other => {
                        return Step::Fail("command_rejected", format!("arming refused: {other:?}"))
                    }
                },
                Phase::Offboard(t) => match poll(d, t) {
                    CommandState::Accepted => self.phase = Phase::Climb,
                    CommandState::Pending => return Step::Running,
                    other => {
                        return Step::Fail(
                            "command_rejected",
                            format!("switch to offboard refused: {other:?}"),
                        )
                    }
                },
                Phase::Climb => {
                    return if self.goal.reached(d) {
                        Step::Success
                    } else {
                        Step::Running
                    }
                }
            }
        }
    }
}

impl DroneAction for TakeOff {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let target: Position3D = act.input(ctx, TAKEOFF_TARGET)?;
        let d = act.d;
        self.goal = MotionGoal::new(target.vec(), d.yaw());
        self.goal.tol_xy = 0.15;
        let st = d.vehicle.borrow().status();
        if st.armed && st.landed != LandedState::OnGround && st.mode == FlightMode::Offboard {
            if let Step::Fail(c, r) = self.goal.command(d, TargetKind::Vertical) {
                return Ok(Step::Fail(c, r));
            }
            self.phase = Phase::Climb;
        } else {
            // Check the envelope before arming.
            let from = d.position();
            if let Err(v) =
                d.envelope
                    .borrow_mut()
                    .admit(d.time_us(), from, target.vec(), TargetKind::Vertical)
            {
                return Ok(Step::Fail("envelope", v.reason));
            }
            let t = d.vehicle.borrow_mut().send_command(VehicleCommand::Arm);
            self.phase = Phase::Arming(t);
        }
        Ok(self.next(act))
    }

    fn running(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        Ok(self.next(act))
    }
}

fn poll(d: &crate::drone::DroneCtx, t: CommandTicket) -> srdrone_msg::CommandState {
    d.vehicle.borrow_mut().poll_command(t)
}
