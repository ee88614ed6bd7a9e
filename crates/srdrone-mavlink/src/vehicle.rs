//! [`MavlinkVehicle`]: the [`Vehicle`] trait over a MAVLink link to PX4
//! (offboard) or ArduPilot (guided).
//!
//! A background I/O thread owns the link: it receives and caches telemetry,
//! sends the companion heartbeat (1 Hz), streams the setpoint (20 Hz, from a
//! smooth trapezoidal reference since PX4 offboard does no smoothing),
//! retransmits unacknowledged commands and watches the autopilot's heartbeat
//! for the link-loss failsafe. The [`Vehicle`] methods only read and write
//! shared state and never block longer than [`Vehicle::spin`]'s period.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use mavlink::dialects::ardupilotmega as mav;
use srdrone_msg::{
    wrap_pi, CameraId, CommandState, CommandTicket, Detections, EventKind, FlightEvent, FlightMode,
    LandedState, TrajectorySetpoint, Vec3, Vehicle, VehicleAttitude, VehicleCommand, VehicleError,
    VehicleLocalPosition, VehicleStatus, VelocityFrame,
};

use crate::error::MavlinkError;
use crate::frames::{self, px4};
use crate::link::{Link, LinkUrl, Msg, Received, IDLE_SLEEP};

/// The flight stack on the other end, from its HEARTBEAT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Autopilot {
    /// PX4 (`MAV_AUTOPILOT_PX4`, 12): offboard mode, setpoint stream required.
    Px4,
    /// ArduPilot (`MAV_AUTOPILOT_ARDUPILOTMEGA`, 3): GUIDED mode, NAV_TAKEOFF.
    ArduPilot,
}

impl Autopilot {
    /// From a HEARTBEAT's autopilot field; `None` for GCS/companions and others.
    pub fn from_heartbeat(a: mav::MavAutopilot) -> Option<Autopilot> {
        match a {
            mav::MavAutopilot::MAV_AUTOPILOT_PX4 => Some(Autopilot::Px4),
            mav::MavAutopilot::MAV_AUTOPILOT_ARDUPILOTMEGA => Some(Autopilot::ArduPilot),
            _ => None,
        }
    }
    /// `PX4` or `ArduPilot`.
    pub fn name(self) -> &'static str {
        match self {
            Autopilot::Px4 => "PX4",
            Autopilot::ArduPilot => "ArduPilot",
        }
    }
}

/// Options of [`connect`].
#[derive(Debug, Clone)]
pub struct ConnectOptions {
    /// Our system id (default 245, like a GCS/companion).
    pub system_id: u8,
    /// Our component id (default 191, `MAV_COMP_ID_ONBOARD_COMPUTER`).
    pub component_id: u8,
    /// Only talk to this system id (default: the first autopilot heard).
    pub target_system: Option<u8>,
    /// Treat a HEARTBEAT with `MAV_AUTOPILOT_GENERIC` (0) as this flight
    /// stack. MAVSDK's server components (ActionServer / TelemetryServer
    /// "vehicles") and some custom autopilots announce themselves as GENERIC;
    /// by default (`None`) such heartbeats are ignored and [`connect`]'s
    /// error says that one was heard.
    pub generic_autopilot: Option<Autopilot>,
    /// How long [`connect`] waits for the autopilot's heartbeat and first position.
    pub connect_timeout: Duration,
    /// No heartbeat for this long → link lost (default 1 s).
    pub heartbeat_timeout: Duration,
    /// After link loss: command a landing when the link stays down this long (`None`: hold only).
    pub land_after_link_loss: Option<Duration>,
    /// Wait this long for a COMMAND_ACK before resending (default 1 s).
    pub ack_timeout: Duration,
    /// Resends before a command times out (default 3).
    pub retries: u32,
    /// Setpoint stream rate, Hz (default 20; PX4 needs > 2).
    pub setpoint_hz: f64,
    /// Smooth position setpoints with a trapezoidal reference (default true).
    pub smooth: bool,
    /// Reference speed when a setpoint carries no speed, m/s.
    pub cruise_m_s: f64,
    /// Reference acceleration, m/s².
    pub accel_m_s2: f64,
    /// Reference yaw rate limit, rad/s.
    pub yaw_rate_max: f64,
    /// Telemetry rate requested with SET_MESSAGE_INTERVAL, Hz (default 50).
    pub telemetry_hz: f64,
    /// Print log lines on stderr (default true).
    pub log: bool,
}

impl Default for ConnectOptions {
    fn default() -> Self {
        ConnectOptions {
            system_id: 245,
            component_id: 191,
            target_system: None,
            generic_autopilot: None,
            connect_timeout: Duration::from_secs(10),
            heartbeat_timeout: Duration::from_secs(1),
            land_after_link_loss: Some(Duration::from_secs(3)),
            ack_timeout: Duration::from_secs(1),
            retries: 3,
            setpoint_hz: 20.0,
            smooth: true,
            cruise_m_s: 1.0,
            accel_m_s2: 1.5,
            yaw_rate_max: 60f64.to_radians(),
            telemetry_hz: 50.0,
            log: true,
        }
    }
}

impl ConnectOptions {
    fn validate(&self) -> Result<(), MavlinkError> {
        let pos = |v: f64, what: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(MavlinkError::Options(format!(
                    "{what} must be positive, got {v}"
                )))
            }
        };
        pos(self.setpoint_hz, "setpoint_hz")?;
        pos(self.cruise_m_s, "cruise_m_s")?;
        pos(self.accel_m_s2, "accel_m_s2")?;
        pos(self.yaw_rate_max, "yaw_rate_max")?;
        pos(self.telemetry_hz, "telemetry_hz")?;
        if self.setpoint_hz <= 2.0 {
            return Err(MavlinkError::Options(format!(
                "setpoint_hz must exceed 2 Hz (PX4's offboard proof of life), got {}",
                self.setpoint_hz
            )));
        }
        Ok(())
    }
}

#[derive(Debug, Clone)]
struct PendingCmd {
    msg: mav::COMMAND_LONG_DATA,
    attempts: u32,
    sent_at: Option<Instant>,
    /// Extra check once accepted: PX4 takeoff waits for nothing more.
    label: String,
}

/// Counters of what the link saw.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Messages received from the autopilot.
    pub received: u64,
    /// Frames that did not parse.
    pub bad_frames: u64,
    /// Messages from other systems, ignored.
    pub foreign: u64,
    /// Messages sent.
    pub sent: u64,
    /// Command retransmissions.
    pub resent: u64,
}

#[derive(Debug)]
struct Shared {
    t0: Instant,
    target: Option<(u8, u8)>,
    autopilot: Option<Autopilot>,
    last_heartbeat: Option<Instant>,
    custom_mode: u32,
    /// `autopilot` and `type` fields of the last autopilot HEARTBEAT.
    heartbeat_kind: Option<(u8, u8)>,
    armed: bool,
    critical: bool,
    landed: LandedState,
    have_landed_state: bool,
    pos: Option<VehicleLocalPosition>,
    att: VehicleAttitude,
    link_ok: bool,
    link_down_since: Option<Instant>,
    landing_commanded: bool,
    events: Vec<FlightEvent>,
    setpoint: Option<TrajectorySetpoint>,
    ref_pos: Option<Vec3>,
    ref_vel: Vec3,
    ref_yaw: Option<f64>,
    next_ticket: u64,
    commands: BTreeMap<u64, CommandState>,
    pending: BTreeMap<u64, PendingCmd>,
    stats: LinkStats,
    warned_foreign: bool,
    /// A GENERIC-autopilot heartbeat heard while none is accepted: (system, component).
    heard_generic: Option<(u8, u8)>,
    /// Autopilots heard but not taken (`target_system` asks for another).
    passed_over: std::collections::BTreeSet<u8>,
    closed: Option<String>,
    log: bool,
}

impl Shared {
    fn now_us(&self) -> u64 {
        self.t0.elapsed().as_micros() as u64
    }
    fn event(&mut self, kind: EventKind) {
        let t_us = self.now_us();
        self.events.push(FlightEvent { t_us, kind });
    }
    fn log(&self, line: &str) {
        if self.log {
            eprintln!("srdrone-mavlink: {line}");
        }
    }
    fn mode(&self) -> FlightMode {
        match self.autopilot {
            Some(Autopilot::Px4) => frames::px4_mode_of(self.custom_mode),
            Some(Autopilot::ArduPilot) => frames::copter_mode_of(self.custom_mode),
            None => FlightMode::Other,
        }
    }
}

/// A PX4 or ArduPilot vehicle over MAVLink, implementing [`Vehicle`].
///
/// Open one with [`connect`]. Dropping it stops the I/O thread.
pub struct MavlinkVehicle {
    shared: Arc<Mutex<Shared>>,
    stop: Arc<AtomicBool>,
    io: Option<JoinHandle<()>>,
    url: LinkUrl,
    opts: ConnectOptions,
}

impl std::fmt::Debug for MavlinkVehicle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MavlinkVehicle")
            .field("url", &self.url)
            .finish_non_exhaustive()
    }
}

/// Opens `url` (`udpin:0.0.0.0:14540`, `udpout:…`, `tcpout:…`, `serial:…`),
/// waits for an autopilot heartbeat and a first LOCAL_POSITION_NED, requests
/// telemetry rates and starts the setpoint stream.
pub fn connect(url: &str, opts: ConnectOptions) -> Result<MavlinkVehicle, MavlinkError> {
    opts.validate()?;
    let url = LinkUrl::parse(url)?;
    let link = Link::open(&url, opts.system_id, opts.component_id)?;
    let shared = Arc::new(Mutex::new(Shared {
        t0: Instant::now(),
        target: None,
        autopilot: None,
        last_heartbeat: None,
        custom_mode: 0,
        heartbeat_kind: None,
        armed: false,
        critical: false,
        landed: LandedState::Unknown,
        have_landed_state: false,
        pos: None,
        att: VehicleAttitude::default(),
        link_ok: false,
        link_down_since: None,
        landing_commanded: false,
        events: Vec::new(),
        setpoint: None,
        ref_pos: None,
        ref_vel: Vec3::ZERO,
        ref_yaw: None,
        next_ticket: 1,
        commands: BTreeMap::new(),
        pending: BTreeMap::new(),
        stats: LinkStats::default(),
        warned_foreign: false,
        heard_generic: None,
        passed_over: Default::default(),
        closed: None,
        log: opts.log,
    }));
    let stop = Arc::new(AtomicBool::new(false));
    let io = {
        let shared = shared.clone();
        let stop = stop.clone();
        let opts = opts.clone();
        std::thread::Builder::new()
            .name("srdrone-mavlink-io".into())
            .spawn(move || io_loop(link, shared, stop, opts))
            .map_err(|e| MavlinkError::Io {
                url: url.to_string(),
                reason: format!("cannot start the I/O thread: {e}"),
            })?
    };
    let mut v = MavlinkVehicle {
        shared,
        stop,
        io: Some(io),
        url: url.clone(),
        opts,
    };
    let deadline = Instant::now() + v.opts.connect_timeout;
    loop {
        {
            let s = v.lock();
            if let Some(why) = &s.closed {
                return Err(MavlinkError::Io {
                    url: url.to_string(),
                    reason: why.clone(),
                });
            }
            if s.autopilot.is_some() && s.pos.is_some() {
                break;
            }
            if Instant::now() >= deadline {
                let reason = match (s.autopilot, s.pos) {
                    (None, _) => {
                        let generic = match s.heard_generic {
                            Some((sys, comp)) => format!(
                                "; heard a MAV_AUTOPILOT_GENERIC heartbeat from system {sys} \
                                 component {comp} (a MAVSDK server component?), ignored \
                                 unless ConnectOptions::generic_autopilot is set"
                            ),
                            None => String::new(),
                        };
                        let generic = if s.passed_over.is_empty() {
                            generic
                        } else {
                            format!(
                                "{generic}; heard autopilot system(s) {:?} but target_system is {}",
                                s.passed_over,
                                v.opts.target_system.unwrap_or(0)
                            )
                        };
                        format!(
                            "no HEARTBEAT from a PX4 or ArduPilot autopilot within {:.1} s ({} messages, {} bad frames){generic}",
                            v.opts.connect_timeout.as_secs_f64(),
                            s.stats.received + s.stats.foreign,
                            s.stats.bad_frames
                        )
                    }
                    (Some(a), None) => format!(
                        "{} heartbeat heard but no LOCAL_POSITION_NED within {:.1} s",
                        a.name(),
                        v.opts.connect_timeout.as_secs_f64()
                    ),
                    _ => unreachable!(),
                };
                drop(s);
                v.shutdown();
                return Err(MavlinkError::NoAutopilot {
                    url: url.to_string(),
                    reason,
                });
            }
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    Ok(v)
}

impl MavlinkVehicle {
    fn lock(&self) -> MutexGuard<'_, Shared> {
        // A panic in the I/O thread would poison the lock; the state is still usable.
        self.shared.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The detected autopilot.
    pub fn autopilot(&self) -> Option<Autopilot> {
        self.lock().autopilot
    }

    /// The autopilot's (system, component) ids.
    pub fn target(&self) -> Option<(u8, u8)> {
        self.lock().target
    }

    /// Link counters.
    pub fn stats(&self) -> LinkStats {
        self.lock().stats
    }

    /// `(autopilot, type)` of the last autopilot HEARTBEAT as sent
    /// (`MAV_AUTOPILOT_*`, `MAV_TYPE_*`), e.g. `(12, 2)` for a PX4 quadrotor,
    /// `(0, 0)` for a MAVSDK server component.
    pub fn heartbeat_kind(&self) -> Option<(u8, u8)> {
        self.lock().heartbeat_kind
    }

    /// The raw PX4/ArduPilot `custom_mode` of the last heartbeat.
    pub fn custom_mode(&self) -> u32 {
        self.lock().custom_mode
    }

    /// Asks a served simulator to rebuild the vehicle and its world at the
    /// start ([`crate::SIM_RESET_COMMAND`], acked like any command; poll
    /// the ticket). A real autopilot answers UNSUPPORTED; `srdrone sim
    /// serve` DENIES it while the vehicle is armed.
    pub fn request_sim_reset(&mut self) -> CommandTicket {
        let mut s = self.lock();
        if !s.link_ok {
            let id = s.next_ticket;
            s.next_ticket += 1;
            s.commands.insert(
                id,
                CommandState::Rejected {
                    reason: "link to the vehicle is down".into(),
                },
            );
            return CommandTicket(id);
        }
        s.setpoint = None;
        s.ref_pos = None;
        s.ref_yaw = None;
        CommandTicket(self.queue(
            &mut s,
            "reset simulation",
            crate::SIM_RESET_COMMAND,
            [0.0; 7],
        ))
    }

    fn shutdown(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(h) = self.io.take() {
            let _ = h.join();
        }
    }

    fn queue(&self, s: &mut Shared, label: &str, cmd: mav::MavCmd, p: [f32; 7]) -> u64 {
        let id = s.next_ticket;
        s.next_ticket += 1;
        let (ts, tc) = s.target.unwrap_or((1, 1));
        let msg = command_long(ts, tc, cmd, p);
        s.commands.insert(id, CommandState::Pending);
        s.pending.insert(
            id,
            PendingCmd {
                msg,
                attempts: 0,
                sent_at: None,
                label: label.to_string(),
            },
        );
        id
    }

    fn set_mode_params(s: &Shared, mode: FlightMode) -> Result<[f32; 7], String> {
        let base = 1.0 + if s.armed { 128.0 } else { 0.0 };
        let nan = f32::NAN;
        match s.autopilot {
            Some(Autopilot::ArduPilot) => {
                let m = frames::copter_mode_for(mode)
                    .ok_or_else(|| format!("no ArduCopter mode for {mode:?}"))?;
                Ok([1.0, m as f32, 0.0, nan, nan, nan, nan])
            }
            _ => {
                let (main, sub) = frames::px4_mode_for(mode)
                    .ok_or_else(|| format!("no PX4 mode for {mode:?}"))?;
                Ok([base, main as f32, sub as f32, nan, nan, nan, nan])
            }
        }
    }
}

impl Drop for MavlinkVehicle {
    fn drop(&mut self) {
        self.shutdown();
    }
}

impl Vehicle for MavlinkVehicle {
    fn time_us(&self) -> u64 {
        self.lock().now_us()
    }

    fn local_position(&self) -> VehicleLocalPosition {
        self.lock().pos.unwrap_or_default()
    }

    fn attitude(&self) -> VehicleAttitude {
        self.lock().att
    }

    fn status(&self) -> VehicleStatus {
        let s = self.lock();
        VehicleStatus {
            timestamp_us: s.now_us(),
            armed: s.armed,
            mode: s.mode(),
            landed: s.landed,
            link_ok: s.link_ok,
            crashed: s.critical,
        }
    }

    fn send_command(&mut self, cmd: VehicleCommand) -> CommandTicket {
        let nan = f32::NAN;
        let mut s = self.lock();
        let reject = |s: &mut Shared, reason: String| {
            let id = s.next_ticket;
            s.next_ticket += 1;
            s.log(&format!("command {cmd:?} refused locally: {reason}"));
            s.commands.insert(id, CommandState::Rejected { reason });
            CommandTicket(id)
        };
        if !s.link_ok {
            return reject(&mut s, "link to the vehicle is down".into());
        }
        use mav::MavCmd::*;
        let id = match cmd {
            VehicleCommand::Arm => self.queue(
                &mut s,
                "arm",
                MAV_CMD_COMPONENT_ARM_DISARM,
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ),
            VehicleCommand::Disarm => self.queue(
                &mut s,
                "disarm",
                MAV_CMD_COMPONENT_ARM_DISARM,
                [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ),
            VehicleCommand::Land => self.queue(
                &mut s,
                "land",
                MAV_CMD_NAV_LAND,
                [nan, nan, nan, nan, nan, nan, nan],
            ),
            VehicleCommand::Hold | VehicleCommand::SetMode { .. } => {
                let mode = match cmd {
                    VehicleCommand::SetMode { mode } => mode,
                    _ => FlightMode::Hold,
                };
                if mode == FlightMode::Offboard {
                    // Start the stream from where the vehicle is, if no setpoint yet.
                    if s.setpoint.is_none() {
                        let p = s.pos.unwrap_or_default().position;
                        let yaw = s.att.yaw;
                        s.setpoint = Some(TrajectorySetpoint {
                            timestamp_us: s.now_us(),
                            position: Some(p),
                            yaw: Some(yaw),
                            ..Default::default()
                        });
                    }
                }
                match Self::set_mode_params(&s, mode) {
                    Ok(p) => self.queue(
                        &mut s,
                        &format!("set mode {mode:?}"),
                        MAV_CMD_DO_SET_MODE,
                        p,
                    ),
                    Err(why) => return reject(&mut s, why),
                }
            }
            VehicleCommand::Takeoff { altitude_m } => {
                if !(altitude_m.is_finite() && altitude_m > 0.0) {
                    return reject(
                        &mut s,
                        format!("takeoff altitude must be positive, got {altitude_m}"),
                    );
                }
                match s.autopilot {
                    Some(Autopilot::ArduPilot) => self.queue(
                        &mut s,
                        "takeoff",
                        MAV_CMD_NAV_TAKEOFF,
                        [0.0, 0.0, 0.0, nan, nan, nan, altitude_m as f32],
                    ),
                    _ => {
                        // PX4, the offboard way: climb via a position setpoint.
                        let p = s.pos.unwrap_or_default().position;
                        let yaw = s.att.yaw;
                        s.setpoint = Some(TrajectorySetpoint {
                            timestamp_us: s.now_us(),
                            position: Some(Vec3::new(p.x, p.y, altitude_m)),
                            yaw: Some(yaw),
                            ..Default::default()
                        });
                        let p = Self::set_mode_params(&s, FlightMode::Offboard).unwrap_or([
                            1.0,
                            px4::MAIN_OFFBOARD as f32,
                            0.0,
                            nan,
                            nan,
                            nan,
                            nan,
                        ]);
                        self.queue(&mut s, "takeoff (offboard)", MAV_CMD_DO_SET_MODE, p)
                    }
                }
            }
        };
        CommandTicket(id)
    }

    fn poll_command(&mut self, ticket: CommandTicket) -> CommandState {
        self.lock()
            .commands
            .get(&ticket.0)
            .cloned()
            .unwrap_or(CommandState::Unknown)
    }

    fn set_setpoint(&mut self, sp: TrajectorySetpoint) {
        let ok = sp.position.is_none_or(|p| p.is_finite())
            && sp.velocity.is_none_or(|v| v.is_finite())
            && sp.yaw.is_none_or(f64::is_finite)
            && sp.yaw_rate.is_none_or(f64::is_finite);
        let mut s = self.lock();
        if ok {
            s.setpoint = Some(sp);
        } else {
            s.log("setpoint ignored: non-finite value");
            s.event(EventKind::StatusText {
                severity: 4,
                text: "setpoint ignored: non-finite value".into(),
            });
        }
    }

    fn latest_detections(&self, _camera: CameraId) -> Option<Detections> {
        // Cameras are not carried over MAVLink; a companion detector feeds them.
        None
    }

    fn spin(&mut self, dt_us: u64) -> Result<(), VehicleError> {
        std::thread::sleep(Duration::from_micros(dt_us));
        let s = self.lock();
        if let Some(why) = &s.closed {
            return Err(VehicleError::Transport(why.clone()));
        }
        if !s.link_ok {
            return Err(VehicleError::LinkLost(format!(
                "no HEARTBEAT from the autopilot for more than {:.1} s",
                self.opts.heartbeat_timeout.as_secs_f64()
            )));
        }
        Ok(())
    }

    fn drain_events(&mut self) -> Vec<FlightEvent> {
        std::mem::take(&mut self.lock().events)
    }

    fn describe(&self) -> String {
        let s = self.lock();
        format!(
            "mavlink:{} ({})",
            self.url,
            s.autopilot.map(Autopilot::name).unwrap_or("no autopilot")
        )
    }
}

// ---------------------------------------------------------------- I/O thread

fn io_loop(link: Link, shared: Arc<Mutex<Shared>>, stop: Arc<AtomicBool>, opts: ConnectOptions) {
    let lock = || shared.lock().unwrap_or_else(|e| e.into_inner());
    let sp_period = Duration::from_secs_f64(1.0 / opts.setpoint_hz);
    let mut last_hb_sent: Option<Instant> = None;
    let mut last_sp_sent = Instant::now();
    let mut intervals_requested = false;
    while !stop.load(Ordering::SeqCst) {
        // 1. Receive everything waiting.
        for _ in 0..256 {
            match link.try_recv() {
                Received::Nothing => break,
                Received::Message(h, m) => handle(&mut lock(), &opts, h, *m),
                Received::Bad(why) => {
                    let mut s = lock();
                    s.stats.bad_frames += 1;
                    s.log(&format!("ignored a malformed MAVLink frame: {why}"));
                }
                Received::Closed(why) => {
                    let mut s = lock();
                    s.log(&format!("link closed: {why}"));
                    s.closed = Some(why);
                    s.link_ok = false;
                    return;
                }
            }
        }
        let now = Instant::now();
        let mut out: Vec<Msg> = Vec::new();
        {
            let mut s = lock();
            // 2. Companion heartbeat, 1 Hz.
            if last_hb_sent.is_none_or(|t| now - t >= Duration::from_secs(1)) {
                last_hb_sent = Some(now);
                out.push(Msg::HEARTBEAT(mav::HEARTBEAT_DATA {
                    custom_mode: 0,
                    mavtype: mav::MavType::MAV_TYPE_ONBOARD_CONTROLLER,
                    autopilot: mav::MavAutopilot::MAV_AUTOPILOT_INVALID,
                    base_mode: mav::MavModeFlag::empty(),
                    system_status: mav::MavState::MAV_STATE_ACTIVE,
                    mavlink_version: 3,
                }));
            }
            if let Some((ts, tc)) = s.target {
                // 3. Telemetry rates, once.
                if !intervals_requested {
                    intervals_requested = true;
                    let us = (1e6 / opts.telemetry_hz) as f32;
                    for (id, interval) in [(32.0, us), (30.0, us), (245.0, 200_000.0), (0.0, 1e6)] {
                        let label = "set message interval".to_string();
                        let k = s.next_ticket;
                        s.next_ticket += 1;
                        s.pending.insert(
                            k,
                            PendingCmd {
                                msg: mav::COMMAND_LONG_DATA {
                                    param1: id,
                                    param2: interval,
                                    command: mav::MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL,
                                    target_system: ts,
                                    target_component: tc,
                                    ..Default::default()
                                },
                                attempts: 0,
                                sent_at: None,
                                label,
                            },
                        );
                        s.commands.insert(k, CommandState::Pending);
                    }
                }
                // 4. Setpoint stream.
                let dt = (now - last_sp_sent).as_secs_f64();
                if now - last_sp_sent >= sp_period && s.link_ok {
                    last_sp_sent = now;
                    if let Some(m) = setpoint_message(&mut s, &opts, dt.min(0.2), ts, tc) {
                        out.push(m);
                    }
                }
                // 5. Commands: first sends and retransmissions.
                let mut timed_out = Vec::new();
                for (&k, p) in s.pending.iter_mut() {
                    let due = p.sent_at.is_none_or(|t| now - t >= opts.ack_timeout);
                    if !due {
                        continue;
                    }
                    if p.attempts > opts.retries {
                        timed_out.push(k);
                        continue;
                    }
                    p.msg.confirmation = p.attempts.min(255) as u8;
                    p.msg.target_system = ts;
                    p.msg.target_component = tc;
                    p.attempts += 1;
                    p.sent_at = Some(now);
                    out.push(Msg::COMMAND_LONG(p.msg.clone()));
                }
                let resent = out
                    .iter()
                    .filter(|m| matches!(m, Msg::COMMAND_LONG(c) if c.confirmation > 0))
                    .count() as u64;
                s.stats.resent += resent;
                for k in timed_out {
                    if let Some(p) = s.pending.remove(&k) {
                        let line = format!(
                            "command `{}` ({:?}) timed out: no COMMAND_ACK after {} attempts",
                            p.label, p.msg.command, p.attempts
                        );
                        s.log(&line);
                        s.commands.insert(k, CommandState::TimedOut);
                    }
                }
            }
            // 6. Link watch and failsafe.
            link_watch(&mut s, &opts, now, &mut out);
            s.stats.sent += out.len() as u64;
        }
        for m in &out {
            if let Err(e) = link.send(m) {
                lock().log(&format!("send failed: {e}"));
            }
        }
        std::thread::sleep(IDLE_SLEEP);
    }
}

fn link_watch(s: &mut Shared, opts: &ConnectOptions, now: Instant, out: &mut Vec<Msg>) {
    let Some(last) = s.last_heartbeat else {
        return;
    };
    let silent = now - last;
    if silent > opts.heartbeat_timeout {
        if s.link_ok {
            s.link_ok = false;
            s.link_down_since = Some(now);
            s.landing_commanded = false;
            let why = format!(
                "no HEARTBEAT for {:.1} s: link lost, hold commanded",
                silent.as_secs_f64()
            );
            s.log(&why);
            s.event(EventKind::Failsafe { reason: why });
            if let Some((ts, tc)) = s.target {
                let p = MavlinkVehicle::set_mode_params(s, FlightMode::Hold).unwrap_or_default();
                out.push(command_now(ts, tc, mav::MavCmd::MAV_CMD_DO_SET_MODE, p));
            }
            // Fail whatever was waiting for an answer.
            let keys: Vec<u64> = s.pending.keys().copied().collect();
            for k in keys {
                s.pending.remove(&k);
                s.commands.insert(
                    k,
                    CommandState::Rejected {
                        reason: "link to the vehicle lost".into(),
                    },
                );
            }
        } else if let (Some(after), Some(since)) = (opts.land_after_link_loss, s.link_down_since) {
            if !s.landing_commanded && now - since >= after {
                s.landing_commanded = true;
                let why = format!(
                    "link still down after {:.1} s: land commanded",
                    (now - since).as_secs_f64()
                );
                s.log(&why);
                s.event(EventKind::Failsafe { reason: why });
                if let Some((ts, tc)) = s.target {
                    let nan = f32::NAN;
                    out.push(command_now(ts, tc, mav::MavCmd::MAV_CMD_NAV_LAND, [nan; 7]));
                }
            }
        }
    } else if !s.link_ok {
        let was_down = s.link_down_since.take().is_some();
        s.link_ok = true;
        if was_down {
            let why = "HEARTBEAT back: link restored".to_string();
            s.log(&why);
            s.event(EventKind::Failsafe { reason: why });
        }
    }
}

fn command_now(ts: u8, tc: u8, cmd: mav::MavCmd, p: [f32; 7]) -> Msg {
    Msg::COMMAND_LONG(command_long(ts, tc, cmd, p))
}

/// A COMMAND_LONG for `ts`/`tc` with parameters 1–7 from `p`, first send.
fn command_long(ts: u8, tc: u8, cmd: mav::MavCmd, p: [f32; 7]) -> mav::COMMAND_LONG_DATA {
    mav::COMMAND_LONG_DATA {
        param1: p[0],
        param2: p[1],
        param3: p[2],
        param4: p[3],
        param5: p[4],
        param6: p[5],
        param7: p[6],
        command: cmd,
        target_system: ts,
        target_component: tc,
        confirmation: 0,
    }
}

/// Advances the smooth reference by `dt` and builds the setpoint to stream.
fn setpoint_message(s: &mut Shared, opts: &ConnectOptions, dt: f64, ts: u8, tc: u8) -> Option<Msg> {
    let est = s.pos?;
    let yaw_now = s.att.yaw;
    let offboard = s.mode() == FlightMode::Offboard;
    let sp = match s.setpoint {
        Some(sp) => sp,
        None => {
            // Proof of life: hold where the vehicle is.
            s.ref_pos = None;
            TrajectorySetpoint {
                position: Some(est.position),
                yaw: Some(yaw_now),
                ..Default::default()
            }
        }
    };
    if !offboard || s.setpoint.is_none() {
        // Not following us yet: keep the reference at the vehicle.
        s.ref_pos = Some(est.position);
        s.ref_vel = Vec3::ZERO;
        s.ref_yaw = Some(yaw_now);
    }
    let (pos, vel, yaw, yaw_rate) = match (sp.position, sp.velocity) {
        (Some(target), v) => {
            if opts.smooth {
                let speed = v
                    .map(|v| v.norm())
                    .filter(|n| *n > 0.05)
                    .unwrap_or(opts.cruise_m_s);
                let (p, v) = trapezoid_step(
                    s.ref_pos.unwrap_or(est.position),
                    s.ref_vel,
                    target,
                    speed,
                    opts.accel_m_s2,
                    dt,
                );
                s.ref_pos = Some(p);
                s.ref_vel = v;
                (Some(p), Some(v), sp.yaw, None)
            } else {
                (Some(target), None, sp.yaw, None)
            }
        }
        (None, Some(v)) => {
            let w = match sp.velocity_frame {
                VelocityFrame::World => v,
                VelocityFrame::Body => v.body_to_world(yaw_now),
            };
            s.ref_pos = Some(est.position);
            s.ref_vel = w;
            (None, Some(w), sp.yaw, sp.yaw_rate)
        }
        (None, None) => (None, None, sp.yaw, sp.yaw_rate),
    };
    let yaw = yaw.map(|target| {
        let from = s.ref_yaw.unwrap_or(yaw_now);
        let step = opts.yaw_rate_max * dt;
        let e = wrap_pi(target - from);
        let y = if opts.smooth {
            wrap_pi(from + e.clamp(-step, step))
        } else {
            target
        };
        s.ref_yaw = Some(y);
        y
    });
    let m = frames::type_mask(
        pos.is_some(),
        vel.is_some(),
        yaw.is_some(),
        yaw_rate.is_some(),
    );
    let p = pos.map(frames::nwu_to_ned).unwrap_or([0.0; 3]);
    let v = vel.map(frames::nwu_to_ned).unwrap_or([0.0; 3]);
    Some(Msg::SET_POSITION_TARGET_LOCAL_NED(
        mav::SET_POSITION_TARGET_LOCAL_NED_DATA {
            time_boot_ms: (s.now_us() / 1000) as u32,
            x: p[0] as f32,
            y: p[1] as f32,
            z: p[2] as f32,
            vx: v[0] as f32,
            vy: v[1] as f32,
            vz: v[2] as f32,
            afx: 0.0,
            afy: 0.0,
            afz: 0.0,
            yaw: yaw.map(frames::yaw_nwu_to_ned).unwrap_or(0.0) as f32,
            yaw_rate: yaw_rate.map(|r| -r).unwrap_or(0.0) as f32,
            type_mask: mav::PositionTargetTypemask::from_bits_truncate(m),
            target_system: ts,
            target_component: tc,
            coordinate_frame: mav::MavFrame::MAV_FRAME_LOCAL_NED,
        },
    ))
}

/// One step of a trapezoidal (speed- and acceleration-limited) reference
/// from `(p, v)` towards `target`; returns the new position and velocity.
pub fn trapezoid_step(p: Vec3, v: Vec3, target: Vec3, vmax: f64, a: f64, dt: f64) -> (Vec3, Vec3) {
    let d = target - p;
    let dist = d.norm();
    if dist < 1e-3 && v.norm() < a * dt {
        return (target, Vec3::ZERO);
    }
    // Speed that still allows stopping at the target.
    let want_speed = vmax.min((2.0 * a * dist).sqrt());
    let want = if dist > 1e-9 {
        d * (want_speed / dist)
    } else {
        Vec3::ZERO
    };
    let dv = want - v;
    let n = dv.norm();
    let max_dv = a * dt;
    let v2 = if n > max_dv {
        v + dv * (max_dv / n)
    } else {
        want
    };
    let mut p2 = p + v2 * dt;
    // Do not overshoot.
    if (target - p2).dot(d) < 0.0 {
        p2 = target;
        return (p2, Vec3::ZERO);
    }
    (p2, v2)
}

/// The flight stack a heartbeat's autopilot field stands for under `opts`.
fn autopilot_of(opts: &ConnectOptions, a: mav::MavAutopilot) -> Option<Autopilot> {
    match a {
        mav::MavAutopilot::MAV_AUTOPILOT_GENERIC => opts.generic_autopilot,
        a => Autopilot::from_heartbeat(a),
    }
}

fn handle(s: &mut Shared, opts: &ConnectOptions, h: mavlink::MavHeader, m: Msg) {
    let sys = h.system_id.min(255) as u8;
    // Lock onto the first autopilot heard (or the one asked for).
    if s.target.is_none() {
        if let Msg::HEARTBEAT(hb) = &m {
            if hb.autopilot == mav::MavAutopilot::MAV_AUTOPILOT_GENERIC
                && opts.generic_autopilot.is_none()
                && s.heard_generic.is_none()
            {
                s.heard_generic = Some((sys, h.component_id));
                s.log(&format!(
                    "ignoring a MAV_AUTOPILOT_GENERIC heartbeat from system {sys} component {} \
                     (set ConnectOptions::generic_autopilot to fly it)",
                    h.component_id
                ));
            }
            if let Some(ap) = autopilot_of(opts, hb.autopilot) {
                if opts.target_system.is_some_and(|t| t != sys) {
                    if s.passed_over.insert(sys) {
                        s.log(&format!(
                            "ignoring {} autopilot system {sys}: target_system is {}",
                            ap.name(),
                            opts.target_system.unwrap_or(0)
                        ));
                    }
                } else {
                    s.target = Some((sys, h.component_id));
                    s.autopilot = Some(ap);
                    s.log(&format!(
                        "found {} autopilot, system {sys} component {}",
                        ap.name(),
                        h.component_id
                    ));
                }
            }
        }
    }
    let Some((ts, tc)) = s.target else {
        s.stats.foreign += 1;
        return;
    };
    if sys != ts {
        s.stats.foreign += 1;
        if !s.warned_foreign {
            s.warned_foreign = true;
            s.log(&format!(
                "ignoring messages from system {sys} (talking to system {ts})"
            ));
        }
        return;
    }
    s.stats.received += 1;
    let now_us = s.now_us();
    match m {
        Msg::HEARTBEAT(hb) => {
            if h.component_id != tc || autopilot_of(opts, hb.autopilot).is_none() {
                return; // another component of the same system (camera, gimbal …)
            }
            s.last_heartbeat = Some(Instant::now());
            if s.link_down_since.is_none() && !s.link_ok {
                s.link_ok = true;
            }
            let was = s.mode();
            s.custom_mode = hb.custom_mode;
            s.heartbeat_kind = Some((hb.autopilot as u8, hb.mavtype as u8));
            s.armed = hb
                .base_mode
                .contains(mav::MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED);
            s.critical = matches!(
                hb.system_status,
                mav::MavState::MAV_STATE_EMERGENCY | mav::MavState::MAV_STATE_FLIGHT_TERMINATION
            );
            let now = s.mode();
            if was == FlightMode::Offboard && now != FlightMode::Offboard {
                let line = format!("autopilot left offboard (now {now:?})");
                s.log(&line);
                s.event(EventKind::StatusText {
                    severity: 4,
                    text: line,
                });
            }
            if !s.have_landed_state {
                s.landed = LandedState::Unknown;
            }
        }
        Msg::LOCAL_POSITION_NED(p) => {
            let vals = [p.x, p.y, p.z, p.vx, p.vy, p.vz];
            if vals.iter().any(|v| !v.is_finite()) {
                s.log("ignored LOCAL_POSITION_NED with non-finite values");
                return;
            }
            s.pos = Some(VehicleLocalPosition {
                timestamp_us: now_us,
                position: frames::ned_to_nwu(p.x as f64, p.y as f64, p.z as f64),
                velocity: frames::ned_to_nwu(p.vx as f64, p.vy as f64, p.vz as f64),
            });
        }
        Msg::ATTITUDE(a) => {
            if ![a.roll, a.pitch, a.yaw, a.yawspeed]
                .iter()
                .all(|v| v.is_finite())
            {
                s.log("ignored ATTITUDE with non-finite values");
                return;
            }
            let (roll, pitch, yaw) =
                frames::attitude_ned_to_nwu(a.roll as f64, a.pitch as f64, a.yaw as f64);
            s.att = VehicleAttitude {
                timestamp_us: now_us,
                roll,
                pitch,
                yaw,
                yaw_rate: -(a.yawspeed as f64),
            };
        }
        Msg::EXTENDED_SYS_STATE(e) => {
            s.have_landed_state = true;
            s.landed = match e.landed_state {
                mav::MavLandedState::MAV_LANDED_STATE_ON_GROUND => LandedState::OnGround,
                mav::MavLandedState::MAV_LANDED_STATE_IN_AIR => LandedState::InAir,
                mav::MavLandedState::MAV_LANDED_STATE_TAKEOFF => LandedState::TakingOff,
                mav::MavLandedState::MAV_LANDED_STATE_LANDING => LandedState::Landing,
                _ => LandedState::Unknown,
            };
        }
        Msg::STATUSTEXT(t) => {
            let text = t.text.to_str().unwrap_or("<non-UTF-8 text>").to_string();
            let severity = t.severity as u8;
            s.log(&format!("autopilot says ({severity}): {text}"));
            s.event(EventKind::StatusText { severity, text });
        }
        Msg::COMMAND_ACK(ack) => {
            let code = ack.result as u8;
            // The oldest pending command with this id.
            let key = s
                .pending
                .iter()
                .find(|(_, p)| p.msg.command == ack.command && p.sent_at.is_some())
                .map(|(k, _)| *k);
            let Some(k) = key else {
                s.log(&format!(
                    "COMMAND_ACK for {:?} ({}) matches no pending command; ignored",
                    ack.command,
                    frames::mav_result_name(code)
                ));
                return;
            };
            match ack.result {
                mav::MavResult::MAV_RESULT_IN_PROGRESS => {
                    if let Some(p) = s.pending.get_mut(&k) {
                        p.sent_at = Some(Instant::now()); // keep waiting
                    }
                }
                mav::MavResult::MAV_RESULT_ACCEPTED => {
                    s.pending.remove(&k);
                    s.commands.insert(k, CommandState::Accepted);
                }
                _ => {
                    let p = s.pending.remove(&k);
                    let label = p.map(|p| p.label).unwrap_or_default();
                    let reason = frames::mav_result_name(code);
                    s.log(&format!(
                        "command `{label}` rejected by the autopilot: {reason}"
                    ));
                    s.commands.insert(k, CommandState::Rejected { reason });
                }
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_reaches_the_target_within_limits() {
        let mut p = Vec3::ZERO;
        let mut v = Vec3::ZERO;
        let target = Vec3::new(5.0, -2.0, 1.5);
        let dt = 0.05;
        let mut t = 0.0;
        while (target - p).norm() > 1e-6 && t < 30.0 {
            let (p2, v2) = trapezoid_step(p, v, target, 1.0, 1.5, dt);
            assert!(v2.norm() <= 1.0 + 1e-9, "speed {}", v2.norm());
            // The discrete stop at the target brakes harder for its one step.
            if p2 != target {
                assert!(
                    (v2 - v).norm() <= 1.5 * dt + 1e-9,
                    "accel {}",
                    (v2 - v).norm() / dt
                );
            }
            p = p2;
            v = v2;
            t += dt;
        }
        assert_eq!(p, target);
        // Distance 5.59 m at 1 m/s plus ramps: about 6.3 s.
        assert!(t > 5.5 && t < 8.0, "{t}");
    }

    #[test]
    fn options_are_checked() {
        let o = ConnectOptions {
            setpoint_hz: 2.0,
            ..Default::default()
        };
        assert!(o.validate().unwrap_err().to_string().contains("2 Hz"));
    }
}
