//! srdrone-mavlink: srdrone's MAVLink backend, on rust-mavlink 0.21.
//!
//! * [`MavlinkVehicle`] implements [`srdrone_msg::Vehicle`] for a PX4
//!   (offboard) or ArduPilot (GUIDED) autopilot, detected from its
//!   HEARTBEAT; open it with [`connect`] and [`ConnectOptions`]. A background
//!   I/O thread streams setpoints (> 2 Hz, from a smooth trapezoidal
//!   reference), sends the companion heartbeat, retries commands until their
//!   COMMAND_ACK and runs the link-loss failsafe (hold, then land).
//! * [`MavlinkServer`] serves any [`srdrone_msg::Vehicle`] (the simulator)
//!   as a PX4-like MAVLink vehicle for QGroundControl, MAVSDK, pymavlink and
//!   [`MavlinkVehicle`] itself.
//! * [`frames`]: the only NED ↔ NWU conversions in srdrone, `type_mask` and
//!   PX4 / ArduCopter custom-mode encodings.
//! * [`LinkUrl`]: `udpin:`, `udpout:`, `tcpout:`, `tcpin:`, `serial:` URLs.
//!
//! # Example
//!
//! ```
//! use srdrone_mavlink::{frames, LinkUrl};
//! assert_eq!(frames::px4_custom_mode(6, 0), 0x0006_0000); // OFFBOARD
//! assert_eq!(frames::type_mask(true, false, true, false), 0x09F8); // position + yaw
//! let url = LinkUrl::parse("udpin:0.0.0.0:14540").unwrap();
//! assert_eq!(url.to_string(), "udpin:0.0.0.0:14540");
//! ```

#![deny(missing_docs)]

mod error;
pub mod frames;
mod link;
#[allow(deprecated)]
// SET_MODE, BODY_NED and REQUEST_AUTOPILOT_CAPABILITIES: still sent by real clients
mod server;
mod vehicle;

pub use error::MavlinkError;
pub use link::{Link, LinkUrl, Msg, Received};
pub use server::{MavlinkServer, ResetFn, ServeOptions, ServeReport, SIM_RESET_COMMAND};
pub use vehicle::{connect, trapezoid_step, Autopilot, ConnectOptions, LinkStats, MavlinkVehicle};
