//! [`MavlinkServer`]: any [`Vehicle`] (the simulator, typically) served as a
//! PX4-like MAVLink vehicle, for QGroundControl, MAVSDK, pymavlink and
//! srdrone's own [`crate::MavlinkVehicle`].
//!
//! It speaks the subset of PX4's MAVLink that offboard clients use: a 2 Hz
//! HEARTBEAT (`MAV_AUTOPILOT_PX4`, quadrotor, PX4 custom modes, armed flag),
//! COMMAND_LONG with COMMAND_ACK (arm/disarm, DO_SET_MODE, NAV_TAKEOFF,
//! NAV_LAND, SET_MESSAGE_INTERVAL, REQUEST_MESSAGE,
//! REQUEST_AUTOPILOT_CAPABILITIES), SET_MODE, SET_POSITION_TARGET_LOCAL_NED
//! with PX4's offboard rules (OFFBOARD is refused without a fresh > 2 Hz
//! stream; the vehicle falls back to Hold when the stream stops for
//! [`ServeOptions::offboard_loss`]), and LOCAL_POSITION_NED, ATTITUDE,
//! EXTENDED_SYS_STATE, SYS_STATUS and STATUSTEXT telemetry.
//!
//! A server made [`MavlinkServer::with_reset`] also takes
//! [`SIM_RESET_COMMAND`] (`MAV_CMD_USER_1`, a command id MAVLink leaves to
//! its users): while disarmed (or crashed) the vehicle and its world are
//! built again at the start, like a simulator's "reset world". The
//! refinement loop uses it between iterations (`srdrone run --reset sim`);
//! a real autopilot answers UNSUPPORTED.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mavlink::dialects::ardupilotmega as mav;
use srdrone_msg::{
    CommandState, CommandTicket, EventKind, FlightMode, LandedState, TrajectorySetpoint, Vehicle,
    VehicleCommand, VehicleError, VelocityFrame,
};

use crate::error::MavlinkError;
use crate::frames;
use crate::link::{Link, LinkUrl, Msg, Received};

/// Options of [`MavlinkServer`].
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// Our system id (default 1).
    pub system_id: u8,
    /// Our component id (default 1, the autopilot).
    pub component_id: u8,
    /// Simulated seconds per wall second (default 1: real time).
    pub speed: f64,
    /// Vehicle step, µs (default 20 ms).
    pub step_us: u64,
    /// LOCAL_POSITION_NED / ATTITUDE rate, Hz (default 50).
    pub telemetry_hz: f64,
    /// Offboard setpoint stream loss timeout (PX4 `COM_OF_LOSS_T`, default 1 s).
    pub offboard_loss: Duration,
    /// Stop after this much wall time (`None`: until asked to stop).
    pub duration: Option<Duration>,
    /// Answer the first this many OFFBOARD requests `TEMPORARILY_REJECTED`
    /// even with a fresh setpoint stream, like a PX4 that is still settling
    /// (default 0; for testing clients' retries).
    pub refuse_offboard: u32,
    /// Print log lines on stderr.
    pub log: bool,
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions {
            system_id: 1,
            component_id: 1,
            speed: 1.0,
            step_us: 20_000,
            telemetry_hz: 50.0,
            offboard_loss: Duration::from_secs(1),
            duration: None,
            refuse_offboard: 0,
            log: true,
        }
    }
}

/// What a serve run did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ServeReport {
    /// Vehicle steps taken.
    pub steps: u64,
    /// Messages received.
    pub received: u64,
    /// Frames that did not parse.
    pub bad_frames: u64,
    /// Messages for other systems, ignored.
    pub foreign: u64,
    /// Commands acknowledged (any result).
    pub acks: u64,
    /// Setpoints taken.
    pub setpoints: u64,
    /// Why the run ended.
    pub end: String,
    /// The vehicle crashed.
    pub crashed: bool,
}

/// The command that resets a served simulator to its start:
/// `MAV_CMD_USER_1` (31010), all parameters zero.
pub const SIM_RESET_COMMAND: mav::MavCmd = mav::MavCmd::MAV_CMD_USER_1;

/// Builds the served vehicle afresh (see [`MavlinkServer::with_reset`]).
pub type ResetFn<V> = Box<dyn FnMut() -> Result<V, String> + Send>;

struct AckWait {
    ticket: CommandTicket,
    cmd: mav::MavCmd,
    to: (u8, u8),
}

/// A [`Vehicle`] served as a PX4-like MAVLink vehicle on one link.
pub struct MavlinkServer<V: Vehicle> {
    link: Link,
    vehicle: V,
    opts: ServeOptions,
    report: ServeReport,
    setpoint_times: VecDeque<Instant>,
    waits: Vec<AckWait>,
    ext_state_period: Duration,
    warned_foreign: bool,
    started: Instant,
    crashed: Option<String>,
    refuse_offboard_left: u32,
    reset: Option<ResetFn<V>>,
}

impl<V: Vehicle> MavlinkServer<V> {
    /// Opens `url` (usually `udpin:0.0.0.0:14540`) for `vehicle`.
    pub fn new(url: &str, vehicle: V, opts: ServeOptions) -> Result<Self, MavlinkError> {
        if !(opts.speed.is_finite() && opts.speed > 0.0) {
            return Err(MavlinkError::Options(format!(
                "speed must be positive, got {}",
                opts.speed
            )));
        }
        if opts.step_us == 0 || !(opts.telemetry_hz.is_finite() && opts.telemetry_hz > 0.0) {
            return Err(MavlinkError::Options(
                "step and telemetry rate must be positive".into(),
            ));
        }
        let link = Link::open(&LinkUrl::parse(url)?, opts.system_id, opts.component_id)?;
        Ok(MavlinkServer {
            link,
            vehicle,
            report: ServeReport::default(),
            setpoint_times: VecDeque::new(),
            waits: Vec::new(),
            ext_state_period: Duration::from_millis(500),
            warned_foreign: false,
            started: Instant::now(),
            crashed: None,
            refuse_offboard_left: opts.refuse_offboard,
            reset: None,
            opts,
        })
    }

    /// Accepts [`SIM_RESET_COMMAND`]: `rebuild` makes the vehicle (and its
    /// world) again at the start.
    pub fn with_reset(mut self, rebuild: ResetFn<V>) -> Self {
        self.reset = Some(rebuild);
        self
    }

    /// Answers [`SIM_RESET_COMMAND`].
    fn reset_vehicle(&mut self, cmd: mav::MavCmd, from: (u8, u8)) {
        use mav::MavResult::*;
        let armed = self.vehicle.status().armed;
        let Some(rebuild) = self.reset.as_mut() else {
            self.log("reset requested, but this vehicle cannot be reset: UNSUPPORTED");
            return self.ack(cmd, MAV_RESULT_UNSUPPORTED, from);
        };
        if armed && self.crashed.is_none() {
            self.log("reset refused while armed: DENIED");
            self.status_text(
                mav::MavSeverity::MAV_SEVERITY_WARNING,
                "reset refused: armed",
            );
            return self.ack(cmd, MAV_RESULT_DENIED, from);
        }
        match rebuild() {
            Ok(v) => {
                self.vehicle = v;
                self.crashed = None;
                self.setpoint_times.clear();
                self.waits.clear();
                self.log("vehicle and world reset to the start");
                self.status_text(mav::MavSeverity::MAV_SEVERITY_INFO, "reset to the start");
                self.ack(cmd, MAV_RESULT_ACCEPTED, from);
            }
            Err(why) => {
                self.log(&format!("reset failed: {why}"));
                self.ack(cmd, MAV_RESULT_FAILED, from);
            }
        }
    }

    /// The served vehicle.
    pub fn vehicle(&self) -> &V {
        &self.vehicle
    }

    /// Consumes the server, giving the vehicle back.
    pub fn into_vehicle(self) -> V {
        self.vehicle
    }

    fn log(&self, line: &str) {
        if self.opts.log {
            eprintln!("srdrone sim serve: {line}");
        }
    }

    fn send(&mut self, m: Msg) {
        if let Err(e) = self.link.send(&m) {
            self.log(&format!("send failed: {e}"));
        }
    }

    fn status_text(&mut self, severity: mav::MavSeverity, text: &str) {
        let mut t = text.to_string();
        t.truncate(50);
        self.send(Msg::STATUSTEXT(mav::STATUSTEXT_DATA {
            severity,
            text: t.as_str().into(),
            id: 0,
            chunk_seq: 0,
        }));
    }

    /// Runs until `stop` is set, the duration passes or the link closes.
    pub fn run(&mut self, stop: &AtomicBool) -> Result<ServeReport, MavlinkError> {
        self.started = Instant::now();
        let step = Duration::from_micros(self.opts.step_us);
        let wall_step = step.div_f64(self.opts.speed);
        let telem_every = ((1e6 / self.opts.telemetry_hz) / self.opts.step_us as f64)
            .round()
            .max(1.0) as u64;
        let mut last_hb: Option<Instant> = None;
        let mut last_ext: Option<Instant> = None;
        let mut last_sys: Option<Instant> = None;
        let mut next = Instant::now();
        let mut k: u64 = 0;
        loop {
            if stop.load(Ordering::SeqCst) {
                self.report.end = "stopped".into();
                break;
            }
            if let Some(d) = self.opts.duration {
                if self.started.elapsed() >= d {
                    self.report.end = format!("duration of {:.1} s reached", d.as_secs_f64());
                    break;
                }
            }
            // Receive.
            for _ in 0..512 {
                match self.link.try_recv() {
                    Received::Nothing => break,
                    Received::Message(h, m) => self.handle(h, *m),
                    Received::Bad(why) => {
                        self.report.bad_frames += 1;
                        self.log(&format!("ignored a malformed MAVLink frame: {why}"));
                    }
                    Received::Closed(why) => {
                        self.report.end = format!("link closed: {why}");
                        return Ok(self.report.clone());
                    }
                }
            }
            self.answer_waits();
            self.offboard_watch();
            // Step the vehicle.
            if self.crashed.is_none() {
                match self.vehicle.spin(self.opts.step_us) {
                    Ok(()) => {}
                    Err(VehicleError::Crashed(why)) => {
                        self.log(&format!("vehicle crashed: {why}"));
                        self.status_text(
                            mav::MavSeverity::MAV_SEVERITY_CRITICAL,
                            &format!("crash: {why}"),
                        );
                        self.crashed = Some(why);
                        self.report.crashed = true;
                    }
                    Err(e) => self.log(&format!("vehicle error: {e}")),
                }
                self.report.steps += 1;
            }
            for ev in self.vehicle.drain_events() {
                let line = match &ev.kind {
                    EventKind::Collision { object, .. } => Some(format!("collision with {object}")),
                    EventKind::StatusText { text, .. } => Some(text.clone()),
                    EventKind::GeofenceBreach { .. } => Some("geofence breach".into()),
                    _ => None,
                };
                if let Some(l) = line {
                    self.status_text(mav::MavSeverity::MAV_SEVERITY_WARNING, &l);
                }
            }
            // Telemetry.
            let now = Instant::now();
            // 2 Hz, so that a 1 s heartbeat timeout on the client survives scheduling jitter.
            if last_hb.is_none_or(|t| now - t >= Duration::from_millis(500)) {
                last_hb = Some(now);
                let hb = self.heartbeat();
                self.send(hb);
            }
            if k.is_multiple_of(telem_every) {
                let (p, a) = self.position_attitude();
                self.send(p);
                self.send(a);
            }
            if last_ext.is_none_or(|t| now - t >= self.ext_state_period) {
                last_ext = Some(now);
                let m = self.ext_state();
                self.send(m);
            }
            if last_sys.is_none_or(|t| now - t >= Duration::from_secs(1)) {
                last_sys = Some(now);
                self.send(sys_status());
            }
            k += 1;
            // Pace.
            next += wall_step;
            let now = Instant::now();
            if next > now {
                std::thread::sleep(next - now);
            } else if now - next > Duration::from_millis(500) {
                next = now; // fell behind: do not try to catch up in a burst
            }
        }
        Ok(self.report.clone())
    }

    fn custom_mode(&self) -> u32 {
        let st = self.vehicle.status();
        let (main, sub) = match st.mode {
            FlightMode::Manual if !st.armed => (frames::px4::MAIN_AUTO, frames::px4::SUB_LOITER),
            m => frames::px4_mode_for(m).unwrap_or((frames::px4::MAIN_POSCTL, 0)),
        };
        frames::px4_custom_mode(main, sub)
    }

    fn heartbeat(&self) -> Msg {
        let st = self.vehicle.status();
        let mut base = mav::MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
        if st.armed {
            base |= mav::MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED;
        }
        let system_status = if st.crashed {
            mav::MavState::MAV_STATE_EMERGENCY
        } else if st.armed {
            mav::MavState::MAV_STATE_ACTIVE
        } else {
            mav::MavState::MAV_STATE_STANDBY
        };
        Msg::HEARTBEAT(mav::HEARTBEAT_DATA {
            custom_mode: self.custom_mode(),
            mavtype: mav::MavType::MAV_TYPE_QUADROTOR,
            autopilot: mav::MavAutopilot::MAV_AUTOPILOT_PX4,
            base_mode: base,
            system_status,
            mavlink_version: 3,
        })
    }

    fn boot_ms(&self) -> u32 {
        (self.vehicle.time_us() / 1000) as u32
    }

    fn position_attitude(&self) -> (Msg, Msg) {
        let lp = self.vehicle.local_position();
        let p = frames::nwu_to_ned(lp.position);
        let v = frames::nwu_to_ned(lp.velocity);
        let a = self.vehicle.attitude();
        let pitch = -a.pitch;
        let yaw = frames::yaw_nwu_to_ned(a.yaw);
        (
            Msg::LOCAL_POSITION_NED(mav::LOCAL_POSITION_NED_DATA {
                time_boot_ms: self.boot_ms(),
                x: p[0] as f32,
                y: p[1] as f32,
                z: p[2] as f32,
                vx: v[0] as f32,
                vy: v[1] as f32,
                vz: v[2] as f32,
            }),
            Msg::ATTITUDE(mav::ATTITUDE_DATA {
                time_boot_ms: self.boot_ms(),
                roll: a.roll as f32,
                pitch: pitch as f32,
                yaw: yaw as f32,
                rollspeed: 0.0,
                pitchspeed: 0.0,
                yawspeed: -a.yaw_rate as f32,
            }),
        )
    }

    fn ext_state(&self) -> Msg {
        let landed_state = match self.vehicle.status().landed {
            LandedState::OnGround => mav::MavLandedState::MAV_LANDED_STATE_ON_GROUND,
            LandedState::InAir => mav::MavLandedState::MAV_LANDED_STATE_IN_AIR,
            LandedState::TakingOff => mav::MavLandedState::MAV_LANDED_STATE_TAKEOFF,
            LandedState::Landing => mav::MavLandedState::MAV_LANDED_STATE_LANDING,
            LandedState::Unknown => mav::MavLandedState::MAV_LANDED_STATE_UNDEFINED,
        };
        Msg::EXTENDED_SYS_STATE(mav::EXTENDED_SYS_STATE_DATA {
            vtol_state: mav::MavVtolState::MAV_VTOL_STATE_MC,
            landed_state,
        })
    }

    fn autopilot_version(&self) -> Msg {
        use mav::MavProtocolCapability as C;
        Msg::AUTOPILOT_VERSION(mav::AUTOPILOT_VERSION_DATA {
            capabilities: C::MAV_PROTOCOL_CAPABILITY_MAVLINK2
                | C::MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | C::MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
                | C::MAV_PROTOCOL_CAPABILITY_MISSION_INT,
            uid: 0x5344_524f_4e45_0001,
            flight_sw_version: (1 << 24) | (15 << 16) | 0xff,
            ..Default::default()
        })
    }

    /// True when a setpoint arrived within the last half second.
    fn stream_fresh(&mut self) -> bool {
        let now = Instant::now();
        while self
            .setpoint_times
            .front()
            .is_some_and(|t| now - *t > Duration::from_secs(1))
        {
            self.setpoint_times.pop_front();
        }
        // PX4 needs a recent setpoint; MAVSDK switches right after its first one.
        self.setpoint_times
            .back()
            .is_some_and(|t| now - *t <= Duration::from_millis(500))
    }

    fn offboard_watch(&mut self) {
        if self.vehicle.status().mode != FlightMode::Offboard {
            return;
        }
        let last = self.setpoint_times.back().copied();
        if last.is_none_or(|t| t.elapsed() > self.opts.offboard_loss) {
            self.log("offboard setpoint stream lost: switching to Hold");
            self.status_text(
                mav::MavSeverity::MAV_SEVERITY_WARNING,
                "Offboard signal lost: Hold",
            );
            let _ = self.vehicle.send_command(VehicleCommand::Hold);
        }
    }

    fn ack(&mut self, cmd: mav::MavCmd, result: mav::MavResult, to: (u8, u8)) {
        self.report.acks += 1;
        self.send(Msg::COMMAND_ACK(mav::COMMAND_ACK_DATA {
            command: cmd,
            result,
            progress: 0,
            result_param2: 0,
            target_system: to.0,
            target_component: to.1,
        }));
    }

    fn answer_waits(&mut self) {
        let waits = std::mem::take(&mut self.waits);
        for w in waits {
            match self.vehicle.poll_command(w.ticket) {
                CommandState::Pending => self.waits.push(w),
                CommandState::Accepted => {
                    self.ack(w.cmd, mav::MavResult::MAV_RESULT_ACCEPTED, w.to)
                }
                CommandState::Rejected { reason } => {
                    self.log(&format!("{:?} denied: {reason}", w.cmd));
                    self.status_text(mav::MavSeverity::MAV_SEVERITY_WARNING, &reason);
                    self.ack(w.cmd, mav::MavResult::MAV_RESULT_DENIED, w.to);
                }
                CommandState::TimedOut | CommandState::Unknown => {
                    self.ack(w.cmd, mav::MavResult::MAV_RESULT_FAILED, w.to)
                }
            }
        }
    }

    fn vehicle_command(&mut self, cmd: VehicleCommand, mav_cmd: mav::MavCmd, to: (u8, u8)) {
        let ticket = self.vehicle.send_command(cmd);
        self.waits.push(AckWait {
            ticket,
            cmd: mav_cmd,
            to,
        });
        self.answer_waits();
    }

    /// Mode change from PX4 (main, sub); acks when `ack_to` is given.
    fn set_mode(&mut self, custom_mode: u32, ack_to: Option<(u8, u8)>) {
        let cmd = mav::MavCmd::MAV_CMD_DO_SET_MODE;
        let mode = frames::px4_mode_of(custom_mode);
        let deny = |me: &mut Self, result: mav::MavResult, why: &str| {
            me.log(why);
            me.status_text(mav::MavSeverity::MAV_SEVERITY_WARNING, why);
            if let Some(to) = ack_to {
                me.ack(cmd, result, to);
            }
        };
        match mode {
            FlightMode::Offboard if self.refuse_offboard_left > 0 => {
                self.refuse_offboard_left -= 1;
                deny(
                    self,
                    mav::MavResult::MAV_RESULT_TEMPORARILY_REJECTED,
                    "Offboard refused: not ready yet",
                )
            }
            FlightMode::Offboard if !self.stream_fresh() => deny(
                self,
                mav::MavResult::MAV_RESULT_TEMPORARILY_REJECTED,
                "Offboard refused: no setpoint stream (> 2 Hz)",
            ),
            FlightMode::Other => deny(
                self,
                mav::MavResult::MAV_RESULT_UNSUPPORTED,
                &format!("mode 0x{custom_mode:08x} not supported by the simulator"),
            ),
            m => match ack_to {
                Some(to) => self.vehicle_command(VehicleCommand::SetMode { mode: m }, cmd, to),
                None => {
                    let _ = self
                        .vehicle
                        .send_command(VehicleCommand::SetMode { mode: m });
                }
            },
        }
    }

    fn handle(&mut self, h: mavlink::MavHeader, m: Msg) {
        self.report.received += 1;
        let from = (h.system_id.min(255) as u8, h.component_id);
        let ours = self.opts.system_id;
        let for_us = |t: u8| t == ours || t == 0;
        match m {
            Msg::COMMAND_LONG(c) => {
                if !for_us(c.target_system) {
                    return self.foreign(c.target_system);
                }
                self.command(c, from);
            }
            Msg::SET_MODE(sm) => {
                if !for_us(sm.target_system) {
                    return self.foreign(sm.target_system);
                }
                self.set_mode(sm.custom_mode, None);
            }
            Msg::SET_POSITION_TARGET_LOCAL_NED(sp) => {
                if !for_us(sp.target_system) {
                    return self.foreign(sp.target_system);
                }
                self.setpoint(sp);
            }
            _ => {}
        }
    }

    fn foreign(&mut self, target: u8) {
        self.report.foreign += 1;
        if !self.warned_foreign {
            self.warned_foreign = true;
            self.log(&format!(
                "ignoring messages addressed to system {target} (this vehicle is system {})",
                self.opts.system_id
            ));
        }
    }

    fn setpoint(&mut self, sp: mav::SET_POSITION_TARGET_LOCAL_NED_DATA) {
        let body = match sp.coordinate_frame {
            mav::MavFrame::MAV_FRAME_LOCAL_NED => false,
            mav::MavFrame::MAV_FRAME_BODY_NED => true,
            f => {
                self.log(&format!(
                    "setpoint in frame {f:?} ignored (use MAV_FRAME_LOCAL_NED)"
                ));
                return;
            }
        };
        let u = frames::decode_mask(sp.type_mask.bits());
        let vals = [sp.x, sp.y, sp.z, sp.vx, sp.vy, sp.vz, sp.yaw, sp.yaw_rate];
        let used = [
            u.position, u.position, u.position, u.velocity, u.velocity, u.velocity, u.yaw,
            u.yaw_rate,
        ];
        if vals
            .iter()
            .zip(used)
            .any(|(v, used)| used && !v.is_finite())
        {
            self.log("setpoint with non-finite used fields ignored");
            return;
        }
        let (x, y, z) = (sp.x as f64, sp.y as f64, sp.z as f64);
        let (vx, vy, vz) = (sp.vx as f64, sp.vy as f64, sp.vz as f64);
        let t = TrajectorySetpoint {
            timestamp_us: self.vehicle.time_us(),
            position: (u.position && !body).then(|| frames::ned_to_nwu(x, y, z)),
            velocity: u.velocity.then(|| frames::ned_to_nwu(vx, vy, vz)),
            velocity_frame: if body {
                VelocityFrame::Body
            } else {
                VelocityFrame::World
            },
            yaw: u.yaw.then(|| frames::yaw_ned_to_nwu(sp.yaw as f64)),
            yaw_rate: u.yaw_rate.then_some(-(sp.yaw_rate as f64)),
        };
        if t.position.is_none() && t.velocity.is_none() {
            self.log("setpoint with neither position nor velocity ignored");
            return;
        }
        self.report.setpoints += 1;
        self.setpoint_times.push_back(Instant::now());
        if self.setpoint_times.len() > 64 {
            self.setpoint_times.pop_front();
        }
        self.vehicle.set_setpoint(t);
    }

    fn command(&mut self, c: mav::COMMAND_LONG_DATA, from: (u8, u8)) {
        use mav::MavCmd::*;
        use mav::MavResult::*;
        match c.command {
            MAV_CMD_COMPONENT_ARM_DISARM => {
                let cmd = if c.param1 >= 0.5 {
                    VehicleCommand::Arm
                } else {
                    VehicleCommand::Disarm
                };
                self.vehicle_command(cmd, c.command, from);
            }
            MAV_CMD_DO_SET_MODE => {
                if !(c.param2.is_finite() && c.param3.is_finite())
                    || c.param2 < 0.0
                    || c.param3 < 0.0
                {
                    return self.ack(c.command, MAV_RESULT_DENIED, from);
                }
                let custom = frames::px4_custom_mode(c.param2 as u8, c.param3 as u8);
                self.set_mode(custom, Some(from));
            }
            MAV_CMD_NAV_LAND => self.vehicle_command(VehicleCommand::Land, c.command, from),
            SIM_RESET_COMMAND => self.reset_vehicle(c.command, from),
            MAV_CMD_NAV_TAKEOFF => {
                let alt = if c.param7.is_finite() && c.param7 > 0.0 {
                    c.param7 as f64
                } else {
                    2.5
                };
                self.vehicle_command(VehicleCommand::Takeoff { altitude_m: alt }, c.command, from);
            }
            MAV_CMD_SET_MESSAGE_INTERVAL => {
                let id = c.param1 as i64;
                let us = c.param2;
                match id {
                    245 => {
                        if us > 0.0 {
                            self.ext_state_period =
                                Duration::from_micros(us as u64).max(Duration::from_millis(20));
                        }
                        self.ack(c.command, MAV_RESULT_ACCEPTED, from)
                    }
                    0 | 1 | 30 | 32 => self.ack(c.command, MAV_RESULT_ACCEPTED, from),
                    _ => self.ack(c.command, MAV_RESULT_UNSUPPORTED, from),
                }
            }
            MAV_CMD_REQUEST_MESSAGE => {
                let m = match c.param1 as i64 {
                    148 => Some(self.autopilot_version()),
                    242 => Some(Msg::HOME_POSITION(mav::HOME_POSITION_DATA {
                        q: [1.0, 0.0, 0.0, 0.0],
                        ..Default::default()
                    })),
                    245 => Some(self.ext_state()),
                    0 => Some(self.heartbeat()),
                    _ => None,
                };
                match m {
                    Some(m) => {
                        self.ack(c.command, MAV_RESULT_ACCEPTED, from);
                        self.send(m);
                    }
                    None => self.ack(c.command, MAV_RESULT_UNSUPPORTED, from),
                }
            }
            MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES => {
                self.ack(c.command, MAV_RESULT_ACCEPTED, from);
                let m = self.autopilot_version();
                self.send(m);
            }
            other => {
                self.log(&format!("command {other:?} not supported: UNSUPPORTED"));
                self.ack(other, MAV_RESULT_UNSUPPORTED, from);
            }
        }
    }
}

fn sys_status() -> Msg {
    use mav::MavSysStatusSensor as S;
    let all = S::MAV_SYS_STATUS_SENSOR_3D_GYRO
        | S::MAV_SYS_STATUS_SENSOR_3D_ACCEL
        | S::MAV_SYS_STATUS_SENSOR_3D_MAG
        | S::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
        | S::MAV_SYS_STATUS_SENSOR_GPS;
    Msg::SYS_STATUS(mav::SYS_STATUS_DATA {
        onboard_control_sensors_present: all,
        onboard_control_sensors_enabled: all,
        onboard_control_sensors_health: all,
        voltage_battery: 16_000,
        current_battery: -1,
        battery_remaining: 90,
        ..Default::default()
    })
}
