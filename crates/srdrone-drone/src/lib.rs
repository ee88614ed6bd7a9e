//! srdrone-drone: the SRDrone node library and everything needed to fly a
//! plan.
//!
//! * [`nodes`]: the drone action and condition nodes with the authors' IDs,
//!   port names and value formats ([`Position3D`] `"x;y;z"`, [`Distance`]),
//!   registered on a BT [`Factory`](srdrone_bt::Factory) by
//!   [`register_nodes`]. Every node is stateful, never blocks a tick,
//!   talks only to a [`Vehicle`](srdrone_msg::Vehicle), has a timeout and
//!   fails with a typed reason.
//! * [`Profile`]: hardware profiles (`profiles/*.toml`) — which nodes exist
//!   and each port's valid range (the action space 𝒜);
//!   [`profile_manifest`] is what plans are validated against.
//! * [`Envelope`]: the safety envelope (geofence, altitude limits, speed
//!   limit, no-fly zones), in [`EnvelopeMode::Enforce`] or
//!   [`EnvelopeMode::Monitor`].
//! * [`Recorder`]: the action-centric flight recorder.
//! * [`fly`] / [`fly_vehicle`]: validate, build and fly a plan, returning
//!   the [`FlightLog`](srdrone_msg::FlightLog).
//!
//! # Example
//!
//! ```
//! use srdrone_drone::{fly, ExecOptions};
//! use srdrone_msg::{Task, Category, SuccessCriterion};
//!
//! let task = Task {
//!     id: "demo".into(), title: "hop".into(), category: Category::PathPlanning,
//!     instruction: "take off and land".into(), profile: "indoor-px4".into(),
//!     reading: String::new(), start: Default::default(), room: Default::default(),
//!     briefing: Default::default(), hidden: vec![],
//!     success: vec![SuccessCriterion::ReachRegion { x_min: Some(0.5), x_max: None, y_min: None, y_max: None }],
//! };
//! let plan = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
//!     <TakeOff takeoff_target="0;0;1.0"/>
//!     <MoveForward MoveForward_distance="1"/>
//!     <Land/>
//! </Sequence></BehaviorTree></root>"#;
//! let log = fly(&task, plan, &ExecOptions::default()).unwrap();
//! assert_eq!(log.end.as_ref().unwrap().tree_status, "SUCCESS");
//! let last = log.actions.last().unwrap();
//! assert_eq!(last.node_id, "Land");
//! assert!(last.pose.position.z < 0.1 && (last.pose.position.x - 1.0).abs() < 0.2);
//! ```

#![deny(missing_docs)]

mod control;
pub mod drone;
pub mod envelope;
pub mod error;
pub mod exec;
pub mod homing;
pub mod nodes;
pub mod profile;
pub mod recorder;
pub mod skill;
pub mod types;

pub use drone::DroneCtx;
pub use envelope::{Envelope, EnvelopeMode, NoFlyZone, TargetKind, Violation};
pub use error::{ExecError, ProfileError};
pub use exec::{fly, fly_vehicle, register_nodes, validate_plan, ExecOptions, VehicleFlight};
pub use profile::{
    drone_models, manifest_for_profile, profile_manifest, Limits, Profile, Sensors, SimPreset,
    BUILTIN_PROFILES,
};
pub use recorder::Recorder;
pub use skill::{SkillSession, TreeOutcome};
pub use types::{Distance, ObjData, ObjsData3D, Position3D};

/// The reference node IDs this library implements (spelled exactly as in
/// the authors' release, plus the paper's `ForwardDetectBalloon` and the
/// condition nodes).
pub const NODE_IDS: &[&str] = &[
    "TakeOff",
    "Land",
    "FlyToCoordinates",
    "MoveForward",
    "MoveBack",
    "MoveLeft",
    "MoveRight",
    "MoveUp",
    "MoveDown",
    "TurnLeft",
    "TurnRight",
    "SetYawAngle",
    "SendVelocity",
    "ForwardDetect2D",
    "DownDetect2D",
    "ForwardDetectFrame",
    "ForwardDetectBalloon",
    "FindFrame",
    "HLand",
    "ObjectDetected",
    "IsLanded",
];
