//! Typed messages between the vehicle backends (simulator, MAVLink) and the
//! node library, one struct per topic in the manner of PX4's uORB.
//!
//! Conventions for every message: the first field is `timestamp_us`, vehicle
//! time in microseconds (simulated time for the simulator, monotonic time
//! since connection for a real autopilot). Positions are NWU metres,
//! velocities NWU m/s, angles radians. "Not set" is `None`.

use serde::{Deserialize, Serialize};

use crate::geometry::Vec3;

/// Estimated local position and velocity (topic `vehicle_local_position`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleLocalPosition {
    /// Vehicle time, µs.
    pub timestamp_us: u64,
    /// Estimated position, NWU m.
    pub position: Vec3,
    /// Estimated velocity, NWU m/s.
    pub velocity: Vec3,
}

/// Estimated attitude (topic `vehicle_attitude`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleAttitude {
    /// Vehicle time, µs.
    pub timestamp_us: u64,
    /// Roll, rad (positive: right side down, FLU convention rotated about +x).
    pub roll: f64,
    /// Pitch, rad (positive: nose down in FLU about +y).
    pub pitch: f64,
    /// Yaw (heading), rad, 0 facing +x, positive towards +y; in (-π, π].
    pub yaw: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
}

/// Flight mode, in autopilot-neutral terms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightMode {
    /// Disarmed or manual / unknown.
    #[default]
    Manual,
    /// Holding position (PX4 AUTO.LOITER, ArduPilot LOITER/BRAKE).
    Hold,
    /// Following external setpoints (PX4 OFFBOARD, ArduPilot GUIDED).
    Offboard,
    /// Autonomous takeoff.
    Takeoff,
    /// Autonomous landing (PX4 AUTO.LAND, ArduPilot LAND).
    Land,
    /// Return to launch.
    ReturnToLaunch,
    /// Any other mode, with the autopilot's name for it.
    Other,
}

/// Landed state, in stages like PX4's `vehicle_land_detected`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LandedState {
    /// On the ground.
    #[default]
    OnGround,
    /// Taking off.
    TakingOff,
    /// Airborne.
    InAir,
    /// Landing.
    Landing,
    /// Unknown (autopilot does not report it).
    Unknown,
}

/// Arming, mode and landed state (topic `vehicle_status`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct VehicleStatus {
    /// Vehicle time, µs.
    pub timestamp_us: u64,
    /// Motors armed.
    pub armed: bool,
    /// Current flight mode.
    pub mode: FlightMode,
    /// Landed state.
    pub landed: LandedState,
    /// True while the link to the vehicle is healthy (always true in the
    /// simulator; heartbeat-based over MAVLink).
    pub link_ok: bool,
    /// True once the vehicle has crashed (simulator) or reported a critical
    /// failure; a crashed vehicle accepts no further commands.
    pub crashed: bool,
}

/// A position/velocity/yaw setpoint in NWU (topic `trajectory_setpoint`).
///
/// Fields set to `None` are not controlled. A position setpoint with a
/// velocity is a feed-forward; a velocity-only setpoint is velocity control.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySetpoint {
    /// Vehicle time, µs, when the setpoint was issued.
    pub timestamp_us: u64,
    /// Position target, NWU m.
    pub position: Option<Vec3>,
    /// Velocity target or feed-forward, m/s, in the frame given by
    /// [`TrajectorySetpoint::velocity_frame`].
    pub velocity: Option<Vec3>,
    /// Frame of `velocity`.
    pub velocity_frame: VelocityFrame,
    /// Yaw target, rad.
    pub yaw: Option<f64>,
    /// Yaw-rate target, rad/s (used when `yaw` is `None`).
    pub yaw_rate: Option<f64>,
}

/// Frame of a velocity setpoint.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocityFrame {
    /// World NWU.
    #[default]
    World,
    /// Body FLU (forward, left, up), rotated by the current yaw.
    Body,
}

/// A command to the vehicle (topic `vehicle_command`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "cmd", rename_all = "snake_case")]
pub enum VehicleCommand {
    /// Arm the motors.
    Arm,
    /// Disarm the motors (only accepted on the ground unless forced).
    Disarm,
    /// Switch flight mode.
    SetMode {
        /// Target mode.
        mode: FlightMode,
    },
    /// Take off to `altitude_m` above the start (ArduPilot NAV_TAKEOFF; the
    /// PX4 backend implements it with offboard setpoints).
    Takeoff {
        /// Target altitude, m.
        altitude_m: f64,
    },
    /// Land at the current position.
    Land,
    /// Hold the current position.
    Hold,
}

/// Identifies one sent command for later polling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct CommandTicket(pub u64);

/// The state of a sent command (from COMMAND_ACK over MAVLink).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum CommandState {
    /// Sent, no acknowledgement yet.
    Pending,
    /// Accepted by the vehicle.
    Accepted,
    /// Refused, with the vehicle's reason.
    Rejected {
        /// Why (e.g. "DENIED: not in OFFBOARD", "TEMPORARILY_REJECTED").
        reason: String,
    },
    /// No acknowledgement after the retries.
    TimedOut,
    /// Unknown ticket.
    Unknown,
}

/// Which camera produced a detection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CameraId {
    /// Forward-looking camera.
    Forward,
    /// Downward-looking camera.
    Down,
}

/// One detected object in one camera frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// Class label, e.g. `balloon`, `frame`, `landing_mark`.
    pub class_name: String,
    /// Confidence score in [0, 1].
    pub score: f64,
    /// Bounding box in pixels: left, top, right, bottom (640 × 480 image).
    pub bbox_px: [f64; 4],
    /// Estimated object position in the world, NWU m (camera ray + depth
    /// estimate); never the drone's own pose.
    pub position: Vec3,
    /// Estimated range from the camera, m.
    pub range_m: f64,
    /// Estimated heading of the object's normal, degrees, for objects with
    /// an orientation (a square frame's opening normal, from the perspective
    /// of its outline); defined modulo 180°. `None` when unknown.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_deg: Option<f64>,
}

/// All detections of one camera frame (topic `detections`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Detections {
    /// Vehicle time of the frame, µs.
    pub timestamp_us: u64,
    /// Camera.
    pub camera: CameraId,
    /// Detected objects (possibly empty; may contain false positives).
    pub objects: Vec<Detection>,
    /// True when the frame was too blurred to run detection (fast yaw or
    /// speed); `objects` is then empty.
    pub blurred: bool,
}
