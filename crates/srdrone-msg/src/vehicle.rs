//! The [`Vehicle`] trait: the only way flight nodes talk to a drone.
//!
//! Implemented by the built-in simulator (`srdrone-sim`) and by the MAVLink
//! backend (`srdrone-mavlink`). A node library written against this trait
//! flies either without change.
//!
//! The executor drives a vehicle in control cycles: it ticks the behavior
//! tree, then calls [`Vehicle::spin`] with the control period. The simulator
//! advances its physics by exactly that much simulated time; a real vehicle
//! waits for that much wall time while it pumps its link. No method blocks
//! for longer than `spin`'s period.

use serde::{Deserialize, Serialize};

use crate::events::FlightEvent;
use crate::geometry::Vec3;
use crate::topics::{
    CameraId, CommandState, CommandTicket, Detections, TrajectorySetpoint, VehicleAttitude,
    VehicleCommand, VehicleLocalPosition, VehicleStatus,
};

/// Errors a vehicle backend reports.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[non_exhaustive]
pub enum VehicleError {
    /// The link to the vehicle is down (no heartbeat).
    #[error("link to the vehicle lost: {0}")]
    LinkLost(String),
    /// The vehicle has crashed; the flight is over.
    #[error("vehicle crashed: {0}")]
    Crashed(String),
    /// An I/O error on the transport.
    #[error("transport error: {0}")]
    Transport(String),
    /// A request the backend cannot serve.
    #[error("unsupported: {0}")]
    Unsupported(String),
}

/// Ground truth the simulator knows and a real vehicle does not (for the
/// recorder and the task oracles only; never shown to planners or evaluators).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TruthState {
    /// Vehicle time, µs.
    pub timestamp_us: u64,
    /// True position, NWU m.
    pub position: Vec3,
    /// True velocity, NWU m/s.
    pub velocity: Vec3,
    /// True yaw, rad.
    pub yaw: f64,
}

/// A drone: telemetry, commands, setpoints and camera detections.
pub trait Vehicle {
    /// Vehicle time, µs.
    fn time_us(&self) -> u64;
    /// Latest local position estimate.
    fn local_position(&self) -> VehicleLocalPosition;
    /// Latest attitude estimate.
    fn attitude(&self) -> VehicleAttitude;
    /// Latest arming / mode / landed / link state.
    fn status(&self) -> VehicleStatus;
    /// Sends a command; poll its outcome with [`Vehicle::poll_command`].
    fn send_command(&mut self, cmd: VehicleCommand) -> CommandTicket;
    /// The current state of a sent command.
    fn poll_command(&mut self, ticket: CommandTicket) -> CommandState;
    /// Replaces the active setpoint (streamed by the backend as needed).
    fn set_setpoint(&mut self, sp: TrajectorySetpoint);
    /// The most recent frame of `camera`, if the vehicle has that camera and
    /// a frame has been produced.
    fn latest_detections(&self, camera: CameraId) -> Option<Detections>;
    /// Advances one control period of `dt_us` microseconds (simulated time in
    /// the simulator, wall time on a real vehicle).
    fn spin(&mut self, dt_us: u64) -> Result<(), VehicleError>;
    /// Events since the last call (collisions, zone entries, link loss, …).
    fn drain_events(&mut self) -> Vec<FlightEvent>;
    /// Ground truth, where the backend knows it (the simulator).
    fn truth(&self) -> Option<TruthState> {
        None
    }
    /// A short description of the backend (e.g. `sim`, `mavlink:udpin:0.0.0.0:14540 (PX4)`).
    fn describe(&self) -> String;
}
