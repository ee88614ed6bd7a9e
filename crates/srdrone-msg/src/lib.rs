//! srdrone-msg: the shared vocabulary of srdrone.
//!
//! Like PX4's `msg/` folder, this crate holds the typed values that modules
//! exchange, and nothing that processes them:
//!
//! * [`topics`]: vehicle messages ([`VehicleLocalPosition`],
//!   [`TrajectorySetpoint`], [`VehicleCommand`], [`Detections`], …);
//! * [`Vehicle`]: the trait every backend (simulator, MAVLink) implements and
//!   the only interface flight nodes use;
//! * [`scene`] and [`task`]: rooms, objects, benchmark tasks and their
//!   success specifications, as data;
//! * [`FlightLog`]: the recorded flight (telemetry, action records, events)
//!   and its JSON-lines form.
//!
//! Frames and units: NWU metres; yaw radians in messages, degrees in files,
//! ports and logs; time in microseconds of vehicle time.
//!
//! # Example
//!
//! ```
//! use srdrone_msg::Vec3;
//! let forward = Vec3::new(1.0, 0.0, 0.0);
//! // Facing +y, body-forward is world +y.
//! let w = forward.body_to_world(90f64.to_radians());
//! assert!((w.y - 1.0).abs() < 1e-9);
//! ```

#![deny(missing_docs)]

pub mod events;
pub mod flightlog;
pub mod geometry;
pub mod scene;
pub mod task;
pub mod topics;
pub mod vehicle;

pub use events::{EventKind, FlightEvent};
pub use flightlog::{
    ActionRecord, ActionStatus, FailureTag, FlightEnd, FlightHeader, FlightLog, FlightLogError,
    LogRecord, Observation, Pose, TelemetrySample, TransitionRecord, FLIGHT_LOG_SCHEMA_VERSION,
};
pub use geometry::{wrap_180, wrap_pi, Vec3};
pub use scene::{Room, Scene, SceneObject, Shape};
pub use task::{
    Briefing, Category, HiddenObject, NamedPoint, Placement, Start, SuccessCriterion, Task,
};
pub use topics::{
    CameraId, CommandState, CommandTicket, Detection, Detections, FlightMode, LandedState,
    TrajectorySetpoint, VehicleAttitude, VehicleCommand, VehicleLocalPosition, VehicleStatus,
    VelocityFrame,
};
pub use vehicle::{TruthState, Vehicle, VehicleError};
