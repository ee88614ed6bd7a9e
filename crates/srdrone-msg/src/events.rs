//! Events recorded during a flight, alongside the telemetry.

use serde::{Deserialize, Serialize};

use crate::geometry::Vec3;
use crate::topics::CameraId;

/// One event at a point in vehicle time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightEvent {
    /// Vehicle time, µs.
    pub t_us: u64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// The kinds of flight event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
#[non_exhaustive]
pub enum EventKind {
    /// The vehicle left the ground.
    Takeoff {
        /// Position, NWU m.
        position: Vec3,
    },
    /// The vehicle touched down.
    Touchdown {
        /// Position, NWU m.
        position: Vec3,
    },
    /// Contact with an object, wall, floor (hard) or ceiling: ends the flight.
    Collision {
        /// Object id (`wall`, `ceiling`, `floor` for the room).
        object: String,
        /// Contact point, NWU m.
        point: Vec3,
        /// Impact speed, m/s.
        speed_m_s: f64,
    },
    /// Entered a no-fly zone (grown by the drone radius).
    NoFlyZoneEnter {
        /// Zone id.
        zone: String,
        /// Position, NWU m.
        position: Vec3,
    },
    /// Left a no-fly zone.
    NoFlyZoneExit {
        /// Zone id.
        zone: String,
        /// Position, NWU m.
        position: Vec3,
    },
    /// Crossed the plane of a square frame.
    FrameCrossing {
        /// Frame id.
        frame: String,
        /// Whether the crossing point lay inside the opening (with margin).
        inside_opening: bool,
        /// Crossing point, NWU m.
        point: Vec3,
    },
    /// A camera detected an object (the first sighting per object and camera
    /// in an action, to keep logs small).
    Detection {
        /// Camera.
        camera: CameraId,
        /// Class label.
        class_name: String,
        /// Estimated position, NWU m.
        position: Vec3,
        /// True object id (ground truth, for the oracle; `None` for a false positive).
        truth_object: Option<String>,
    },
    /// The safety envelope refused or recorded a violation.
    Envelope {
        /// `enforce` (refused) or `monitor` (recorded, flight goes on).
        mode: String,
        /// Violation code, e.g. `geofence`, `altitude_ceiling`, `no_fly_zone`, `speed`.
        code: String,
        /// Human-readable reason.
        reason: String,
    },
    /// The vehicle left the geofence / room.
    GeofenceBreach {
        /// Position, NWU m.
        position: Vec3,
    },
    /// Failsafe action by the backend (e.g. link loss → hold → land).
    Failsafe {
        /// What was done and why.
        reason: String,
    },
    /// Text from the autopilot (MAVLink STATUSTEXT).
    StatusText {
        /// Severity (MAV_SEVERITY, 0 emergency … 7 debug).
        severity: u8,
        /// Text.
        text: String,
    },
}
