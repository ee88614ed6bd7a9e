//! `TakeOff`: arm, switch to offboard and climb to `takeoff_target`.
//!
//! PX4 answers `TEMPORARILY_REJECTED` to OFFBOARD until setpoints have
//! streamed for a while (and to arming while pre-arm checks settle), so a
//! command the autopilot temporarily rejects is sent again, at most
//! [`TEMP_REJECT_ATTEMPTS`] times in all, [`TEMP_REJECT_DELAY_US`] apart;
//! after that, or on any other refusal, the node fails with the autopilot's
//! reason.

use srdrone_bt::{LeafCtx, NodeDecl, NodeError, PortDecl};
use srdrone_msg::{CommandState, CommandTicket, FlightMode, LandedState, VehicleCommand};

use super::common::{timeout_port, Act, DroneAction, MotionGoal, Step};
use crate::envelope::TargetKind;
use crate::types::Position3D;

/// Port: absolute target.
pub const TAKEOFF_TARGET: &str = "takeoff_target";

/// Sends of one command (arm, offboard) in all while the autopilot answers
/// `TEMPORARILY_REJECTED`.
pub const TEMP_REJECT_ATTEMPTS: u32 = 6;
/// Vehicle time between those sends, µs.
pub const TEMP_REJECT_DELAY_US: u64 = 500_000;
/// Times the node arms again when the vehicle disarms on the ground before
/// it has climbed (an autopilot's auto-disarm, PX4's `COM_DISARM_PRFLT`,
/// firing between the arming and the climb).
pub const REARM_ATTEMPTS: u32 = 2;

/// True for a refusal worth retrying (MAVLink `MAV_RESULT_TEMPORARILY_REJECTED`).
pub fn is_temporary_rejection(reason: &str) -> bool {
    reason.starts_with("TEMPORARILY_REJECTED")
}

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

/// The two commands of a takeoff.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cmd {
    Arm,
    Offboard,
}

impl Cmd {
    fn command(self) -> VehicleCommand {
        match self {
            Cmd::Arm => VehicleCommand::Arm,
            Cmd::Offboard => VehicleCommand::SetMode {
                mode: FlightMode::Offboard,
            },
        }
    }
    fn what(self) -> &'static str {
        match self {
            Cmd::Arm => "arming",
            Cmd::Offboard => "switch to offboard",
        }
    }
    fn note_key(self) -> &'static str {
        match self {
            Cmd::Arm => "arm_attempts",
            Cmd::Offboard => "offboard_attempts",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Waiting for the answer to `Cmd`.
    Sent(Cmd, CommandTicket),
    /// Temporarily rejected: send `Cmd` again at this vehicle time.
    Again(Cmd, u64),
    Climb,
}

/// The node.
#[derive(Debug)]
pub struct TakeOff {
    phase: Phase,
    goal: MotionGoal,
    /// Sends of the current command.
    attempts: u32,
    /// Vehicle time of its first send, µs.
    first_sent_us: u64,
    /// Arming again after a disarm on the ground.
    rearms: u32,
    /// The vehicle has reported itself armed since the last arming (a
    /// MAVLink vehicle's armed flag comes with the next heartbeat, after
    /// the command's acknowledgement).
    seen_armed: bool,
    /// Height where the takeoff began, m.
    start_z: f64,
}

impl Default for TakeOff {
    fn default() -> Self {
        TakeOff {
            phase: Phase::Climb,
            goal: MotionGoal::new(srdrone_msg::Vec3::ZERO, 0.0),
            attempts: 0,
            first_sent_us: 0,
            rearms: 0,
            seen_armed: false,
            start_z: 0.0,
        }
    }
}

/// `what` and how the vehicle answered, for a failure reason.
fn describe(what: &str, state: &CommandState) -> String {
    match state {
        CommandState::Rejected { reason } => format!("{what} refused by the vehicle: {reason}"),
        CommandState::TimedOut => {
            format!("{what} got no acknowledgement from the vehicle (timed out after its retries)")
        }
        CommandState::Unknown => format!("{what}: the vehicle does not know the command"),
        other => format!("{what}: unexpected answer {other:?}"),
    }
}

impl TakeOff {
    /// Sends `cmd` for the first time.
    fn send_first(&mut self, act: &mut Act<'_>, cmd: Cmd) {
        self.attempts = 0;
        self.first_sent_us = act.d.time_us();
        self.send(act, cmd);
    }

    fn send(&mut self, act: &mut Act<'_>, cmd: Cmd) {
        self.attempts += 1;
        if self.attempts > 1 {
            act.note(cmd.note_key(), self.attempts.to_string());
        }
        let t = act.d.vehicle.borrow_mut().send_command(cmd.command());
        self.phase = Phase::Sent(cmd, t);
    }

    fn next(&mut self, act: &mut Act<'_>) -> Step {
        loop {
            let d = act.d;
            match self.phase {
                Phase::Sent(cmd, t) => match poll(d, t) {
                    CommandState::Pending => return Step::Running,
                    CommandState::Accepted => match cmd {
                        Cmd::Arm => {
                            // A setpoint must stream before offboard is accepted.
                            if let Step::Fail(c, r) = self.goal.command(d, TargetKind::Vertical) {
                                return Step::Fail(c, r);
                            }
                            self.send_first(act, Cmd::Offboard);
                        }
                        Cmd::Offboard => self.phase = Phase::Climb,
                    },
                    CommandState::Rejected { reason }
                        if is_temporary_rejection(&reason)
                            && self.attempts < TEMP_REJECT_ATTEMPTS =>
                    {
                        self.phase = Phase::Again(cmd, d.time_us() + TEMP_REJECT_DELAY_US);
                        return Step::Running;
                    }
                    other => {
                        let why = describe(cmd.what(), &other);
                        let reason = if self.attempts > 1 {
                            format!(
                                "{why} ({} attempts over {:.1} s)",
                                self.attempts,
                                d.time_us().saturating_sub(self.first_sent_us) as f64 / 1e6
                            )
                        } else {
                            why
                        };
                        return Step::Fail("command_rejected", reason);
                    }
                },
                Phase::Again(cmd, at_us) => {
                    if d.time_us() < at_us {
                        return Step::Running;
                    }
                    self.send(act, cmd);
                }
                Phase::Climb => {
                    let st = d.vehicle.borrow().status();
                    if st.armed {
                        self.seen_armed = true;
                    } else if self.seen_armed {
                        // Only on the ground where it stood: a disarm in the
                        // air, or a person's disarm after it left, is final.
                        let standing = st.landed == LandedState::OnGround
                            && (d.position().z - self.start_z).abs() < 0.15;
                        if standing && self.rearms < REARM_ATTEMPTS {
                            self.seen_armed = false;
                            self.rearms += 1;
                            act.note("rearms", self.rearms.to_string());
                            self.send_first(act, Cmd::Arm);
                            continue;
                        }
                        return Step::Fail(
                            "disarmed",
                            format!(
                                "the vehicle disarmed during the takeoff ({} re-arms tried)",
                                self.rearms
                            ),
                        );
                    }
                    return if self.goal.reached(d) {
                        Step::Success
                    } else {
                        Step::Running
                    };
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
            self.rearms = 0;
            self.seen_armed = false;
            self.start_z = d.position().z;
            // Check the envelope before arming.
            let from = d.position();
            if let Err(v) =
                d.envelope
                    .borrow_mut()
                    .admit(d.time_us(), from, target.vec(), TargetKind::Vertical)
            {
                return Ok(Step::Fail("envelope", v.reason));
            }
            self.send_first(act, Cmd::Arm);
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

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::collections::BTreeSet;
    use std::path::PathBuf;
    use std::rc::Rc;

    use srdrone_msg::{
        ActionStatus, CameraId, CommandState, CommandTicket, Detections, FlightEvent, FlightHeader,
        FlightLog, FlightMode, TrajectorySetpoint, TruthState, Vehicle, VehicleAttitude,
        VehicleCommand, VehicleError, VehicleLocalPosition, VehicleStatus,
    };
    use srdrone_sim::SimVehicle;

    use crate::{fly_vehicle, Envelope, EnvelopeMode, Profile, VehicleFlight};

    /// The simulator, except that its first `reject` OFFBOARD requests are
    /// answered `Rejected { reason: answer }`, like PX4 without a stream.
    struct Grudging {
        sim: SimVehicle,
        reject: u32,
        answer: String,
        refused: BTreeSet<u64>,
        next: u64,
        offboard_requests: Rc<RefCell<Vec<u64>>>,
        /// Disarm shortly after this many accepted OFFBOARD requests, like
        /// an auto-disarm firing between arming and the climb.
        disarm_after_offboard: u32,
        /// Steps until that disarm.
        disarm_in: Option<u32>,
    }

    impl Vehicle for Grudging {
        fn time_us(&self) -> u64 {
            self.sim.time_us()
        }
        fn local_position(&self) -> VehicleLocalPosition {
            self.sim.local_position()
        }
        fn attitude(&self) -> VehicleAttitude {
            self.sim.attitude()
        }
        fn status(&self) -> VehicleStatus {
            self.sim.status()
        }
        fn send_command(&mut self, cmd: VehicleCommand) -> CommandTicket {
            if cmd
                == (VehicleCommand::SetMode {
                    mode: FlightMode::Offboard,
                })
            {
                self.offboard_requests.borrow_mut().push(self.sim.time_us());
                if self.reject > 0 {
                    self.reject -= 1;
                    self.next += 1;
                    self.refused.insert(self.next);
                    return CommandTicket(self.next);
                }
                if self.disarm_after_offboard > 0 {
                    self.disarm_after_offboard -= 1;
                    self.disarm_in = Some(3);
                }
            }
            self.sim.send_command(cmd)
        }
        fn poll_command(&mut self, ticket: CommandTicket) -> CommandState {
            if self.refused.contains(&ticket.0) {
                return CommandState::Rejected {
                    reason: self.answer.clone(),
                };
            }
            self.sim.poll_command(ticket)
        }
        fn set_setpoint(&mut self, sp: TrajectorySetpoint) {
            self.sim.set_setpoint(sp)
        }
        fn latest_detections(&self, camera: CameraId) -> Option<Detections> {
            self.sim.latest_detections(camera)
        }
        fn spin(&mut self, dt_us: u64) -> Result<(), VehicleError> {
            match self.disarm_in {
                Some(0) => {
                    self.disarm_in = None;
                    self.sim.send_command(VehicleCommand::Disarm);
                }
                Some(n) => self.disarm_in = Some(n - 1),
                None => {}
            }
            self.sim.spin(dt_us)
        }
        fn drain_events(&mut self) -> Vec<FlightEvent> {
            self.sim.drain_events()
        }
        fn truth(&self) -> Option<TruthState> {
            self.sim.truth()
        }
        fn describe(&self) -> String {
            "grudging sim".into()
        }
    }

    /// Flies TakeOff + Land in T01's room; returns the log and the vehicle
    /// times of the OFFBOARD requests.
    fn fly_grudging(reject: u32, answer: &str) -> (FlightLog, Vec<u64>) {
        fly_grudging_disarming(reject, answer, 0)
    }

    fn fly_grudging_disarming(reject: u32, answer: &str, disarms: u32) -> (FlightLog, Vec<u64>) {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        let task = srdrone_eval::load_task(root.join("tasks/t01-forward-then-left.toml")).unwrap();
        let profile = Profile::resolve(&task.profile, Some(&root.join("profiles"))).unwrap();
        let params = profile.sim_params();
        let mut world = srdrone_sim::instantiate(&task, 1).unwrap();
        world.room = task.room;
        let envelope = Envelope::new(
            EnvelopeMode::Monitor,
            task.room,
            params.radius_m,
            &profile.limits,
        );
        let sim = SimVehicle::new(world.clone(), task.start, params, 1).unwrap();
        let requests = Rc::new(RefCell::new(Vec::new()));
        let v = Grudging {
            sim,
            reject,
            answer: answer.into(),
            refused: BTreeSet::new(),
            next: 1 << 40,
            offboard_requests: requests.clone(),
            disarm_after_offboard: disarms,
            disarm_in: None,
        };
        let header = FlightHeader {
            schema_version: 0,
            task_id: Some(task.id.clone()),
            instruction: None,
            seed: 1,
            plan_xml: String::new(),
            profile: String::new(),
            vehicle: String::new(),
            envelope: String::new(),
            start: task.start,
            briefing: task.briefing.clone(),
            world,
            telemetry_period_us: 20_000,
        };
        let plan = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence><TakeOff takeoff_target="0;0;1"/><Land/></Sequence></BehaviorTree></root>"#;
        let log = fly_vehicle(
            Rc::new(RefCell::new(v)),
            plan,
            VehicleFlight {
                header,
                profile,
                envelope,
                time_limit_s: 60.0,
                record_transitions: false,
                settle_s: 0.0,
            },
        )
        .unwrap();
        let times = requests.borrow().clone();
        (log, times)
    }

    #[test]
    fn offboard_is_retried_while_temporarily_rejected() {
        let (log, times) = fly_grudging(3, "TEMPORARILY_REJECTED");
        let t = &log.actions[0];
        assert_eq!(t.node_id, "TakeOff");
        assert_eq!(t.status, ActionStatus::Success, "{:?}", t.failure);
        assert_eq!(
            t.ports.get("offboard_attempts").map(String::as_str),
            Some("4")
        );
        assert_eq!(times.len(), 4, "three refusals, then accepted");
        for w in times.windows(2) {
            assert!(w[1] - w[0] >= super::TEMP_REJECT_DELAY_US, "{times:?}");
        }
        assert_eq!(log.actions[1].status, ActionStatus::Success);
    }

    #[test]
    fn offboard_rejected_for_good_fails_with_the_reason_after_the_bounded_retries() {
        let (log, times) = fly_grudging(100, "TEMPORARILY_REJECTED");
        let t = &log.actions[0];
        assert_eq!(t.status, ActionStatus::Failure);
        let f = t.failure.as_ref().unwrap();
        assert_eq!(f.code, "command_rejected");
        assert!(
            f.reason
                .contains("switch to offboard refused by the vehicle: TEMPORARILY_REJECTED")
                && f.reason
                    .contains(&format!("{} attempts", super::TEMP_REJECT_ATTEMPTS)),
            "{}",
            f.reason
        );
        assert_eq!(times.len() as u32, super::TEMP_REJECT_ATTEMPTS);
    }

    #[test]
    fn a_firm_refusal_is_not_retried() {
        let (log, times) = fly_grudging(1, "DENIED");
        let f = log.actions[0].failure.as_ref().unwrap();
        assert_eq!(f.code, "command_rejected");
        assert_eq!(
            f.reason,
            "switch to offboard refused by the vehicle: DENIED"
        );
        assert_eq!(times.len(), 1);
    }

    #[test]
    fn a_disarm_on_the_ground_before_the_climb_is_armed_again() {
        let (log, times) = fly_grudging_disarming(0, "", 1);
        let t = &log.actions[0];
        assert_eq!(t.status, ActionStatus::Success, "{:?}", t.failure);
        assert_eq!(t.ports.get("rearms").map(String::as_str), Some("1"));
        assert_eq!(times.len(), 2, "offboard again after the re-arm");
        assert!(t.pose.position.z > 0.8, "{:?}", t.pose);
    }

    #[test]
    fn a_vehicle_that_keeps_disarming_fails_the_takeoff_with_the_reason() {
        let (log, _) = fly_grudging_disarming(0, "", 100);
        let f = log.actions[0].failure.as_ref().unwrap();
        assert_eq!(f.code, "disarmed");
        assert_eq!(
            f.reason,
            format!(
                "the vehicle disarmed during the takeoff ({} re-arms tried)",
                super::REARM_ATTEMPTS
            )
        );
    }
}
