//! srdrone-sim: a deterministic, fixed-step quadrotor simulator for
//! srdrone, with no behaviour-tree knowledge.
//!
//! * [`SimVehicle`] (alias [`Simulator`]) implements
//!   [`srdrone_msg::Vehicle`]: commands, setpoints, 50 Hz telemetry,
//!   cameras and events, advancing exactly `dt` of simulated time per
//!   [`Vehicle::spin`](srdrone_msg::Vehicle::spin).
//! * [`SimParams`] holds every parameter, with PX4's `MPC_*` defaults for a
//!   ≈ 1.5 kg research quad: 250 Hz point-mass physics, a jerk-limited
//!   trajectory smoother and PX4's cascaded position → velocity →
//!   acceleration → thrust-vector controller ([`PositionControl`]) at 50 Hz,
//!   drag on the air-relative velocity, wind (mean + Gauss–Markov gusts),
//!   localisation noise profiles ([`LocalisationNoise::lio`],
//!   [`LocalisationNoise::gps`]) applied to the estimate that telemetry
//!   reports, while [`Vehicle::truth`](srdrone_msg::Vehicle::truth) stays exact.
//! * [`World`] is built from a [`srdrone_msg::Scene`]: balloons, square
//!   frames (four bars), landing marks, cylinders, boxes, no-fly zones and the
//!   room; swept-sphere collisions every physics step, frame crossings,
//!   no-fly-zone enter/exit events.
//! * Forward and down cameras ([`CameraParams`]) with frustum, range,
//!   occlusion, apparent-size detection probability, false positives,
//!   range-growing noise and motion blur.
//! * [`instantiate`] draws a task's hidden placements for a seed.
//!
//! Determinism: no wall clock; every subsystem draws from its own ChaCha8
//! stream derived from (seed, [`Subsystem`]); same seed, same inputs →
//! bit-identical telemetry.
//!
//! # Example
//!
//! ```
//! use srdrone_msg::{Scene, Start, Vehicle, VehicleCommand, CommandState, LandedState};
//! use srdrone_sim::{SimParams, SimVehicle};
//!
//! let mut sim = SimVehicle::new(Scene::default(), Start::default(), SimParams::default(), 7).unwrap();
//! let t = sim.send_command(VehicleCommand::Arm);
//! assert_eq!(sim.poll_command(t), CommandState::Accepted);
//! let t = sim.send_command(VehicleCommand::Takeoff { altitude_m: 1.0 });
//! assert_eq!(sim.poll_command(t), CommandState::Accepted);
//! for _ in 0..250 {
//!     sim.spin(20_000).unwrap(); // 5 s of climbing, 50 Hz control cycles
//! }
//! // Hover for one second.
//! for _ in 0..50 {
//!     sim.spin(20_000).unwrap();
//! }
//! let p = sim.local_position().position;
//! assert!((p.z - 1.0).abs() < 0.15, "{p}");
//! assert_eq!(sim.status().landed, LandedState::InAir);
//! ```

#![deny(missing_docs)]

mod camera;
mod control;
mod error;
mod instantiate;
mod params;
mod rng;
mod vehicle;
mod world;

pub use camera::{capture, CameraPose, Motion, TruthDetection};
pub use control::{
    yaw_rate_command, PositionControl, Reference, Smoother, SmootherGoal, SmootherLimits,
};
pub use error::SimError;
pub use instantiate::{instantiate, PLACEMENT_TRIES, START_CLEARANCE_M};
pub use params::{CameraParams, LocalisationNoise, SimParams, WindParams};
pub use rng::{stream, Subsystem};
pub use vehicle::{SimVehicle, Simulator};
pub use world::{
    point_in_polygon, polygon_edge_distance, Contact, Gate, Obstacle, Solid, Target, World, Zone,
};
