//! The SRDrone node library: one node per file, IDs and port names as in
//! the authors' release (see the crate README for the table).

use std::rc::Rc;

use srdrone_bt::{Factory, NodeDecl, NodeModel};
use srdrone_msg::CameraId;

use crate::drone::DroneCtx;

pub mod common;
pub mod detect;
pub mod relative;
pub mod turn;

pub mod down_detect_2d;
pub mod find_frame;
pub mod fly_to_coordinates;
pub mod forward_detect_2d;
pub mod forward_detect_balloon;
pub mod forward_detect_frame;
pub mod hland;
pub mod is_landed;
pub mod land;
pub mod move_back;
pub mod move_down;
pub mod move_forward;
pub mod move_left;
pub mod move_right;
pub mod move_up;
pub mod object_detected;
pub mod send_velocity;
pub mod set_yaw_angle;
pub mod takeoff;
pub mod turn_left;
pub mod turn_right;

use common::Tracked;

type Register = fn(&mut Factory, NodeModel, Rc<DroneCtx>);

/// One entry of the node table.
pub struct NodeEntry {
    /// Declaration with reference defaults (no profile ranges).
    pub decl: fn() -> NodeDecl,
    /// Camera the node needs, if any.
    pub camera: Option<CameraId>,
    register: Register,
}

macro_rules! stateful {
    ($make:expr) => {
        |f: &mut Factory, m: NodeModel, d: Rc<DroneCtx>| {
            f.register_stateful_action(m, move |_| Tracked::new($make, d.clone()));
        }
    };
}

/// Every drone node, in documentation order.
pub const NODES: &[NodeEntry] = &[
    NodeEntry {
        decl: takeoff::decl,
        camera: None,
        register: stateful!(takeoff::TakeOff::default()),
    },
    NodeEntry {
        decl: land::decl,
        camera: None,
        register: stateful!(land::Land::default()),
    },
    NodeEntry {
        decl: fly_to_coordinates::decl,
        camera: None,
        register: stateful!(fly_to_coordinates::FlyToCoordinates::default()),
    },
    NodeEntry {
        decl: move_forward::decl,
        camera: None,
        register: stateful!(move_forward::make()),
    },
    NodeEntry {
        decl: move_back::decl,
        camera: None,
        register: stateful!(move_back::make()),
    },
    NodeEntry {
        decl: move_left::decl,
        camera: None,
        register: stateful!(move_left::make()),
    },
    NodeEntry {
        decl: move_right::decl,
        camera: None,
        register: stateful!(move_right::make()),
    },
    NodeEntry {
        decl: move_up::decl,
        camera: None,
        register: stateful!(move_up::make()),
    },
    NodeEntry {
        decl: move_down::decl,
        camera: None,
        register: stateful!(move_down::make()),
    },
    NodeEntry {
        decl: turn_left::decl,
        camera: None,
        register: stateful!(turn_left::make()),
    },
    NodeEntry {
        decl: turn_right::decl,
        camera: None,
        register: stateful!(turn_right::make()),
    },
    NodeEntry {
        decl: set_yaw_angle::decl,
        camera: None,
        register: stateful!(set_yaw_angle::make()),
    },
    NodeEntry {
        decl: send_velocity::decl,
        camera: None,
        register: stateful!(send_velocity::SendVelocity::default()),
    },
    NodeEntry {
        decl: forward_detect_2d::decl,
        camera: Some(CameraId::Forward),
        register: stateful!(forward_detect_2d::make()),
    },
    NodeEntry {
        decl: down_detect_2d::decl,
        camera: Some(CameraId::Down),
        register: stateful!(down_detect_2d::make()),
    },
    NodeEntry {
        decl: forward_detect_frame::decl,
        camera: Some(CameraId::Forward),
        register: stateful!(forward_detect_frame::make()),
    },
    NodeEntry {
        decl: forward_detect_balloon::decl,
        camera: Some(CameraId::Forward),
        register: stateful!(forward_detect_balloon::make()),
    },
    NodeEntry {
        decl: find_frame::decl,
        camera: Some(CameraId::Forward),
        register: stateful!(find_frame::FindFrame::default()),
    },
    NodeEntry {
        decl: hland::decl,
        camera: Some(CameraId::Down),
        register: stateful!(hland::HLand::default()),
    },
    NodeEntry {
        decl: object_detected::decl,
        camera: None,
        register: |f, m, d| {
            f.register_condition(m, move |_| object_detected::ObjectDetected::new(d.clone()));
        },
    },
    NodeEntry {
        decl: is_landed::decl,
        camera: None,
        register: |f, m, d| {
            f.register_condition(m, move |_| is_landed::IsLanded::new(d.clone()));
        },
    },
];

/// The models of every drone node (reference defaults, no profile).
pub fn all_models() -> Vec<NodeModel> {
    NODES.iter().map(|e| (e.decl)().model().clone()).collect()
}

/// The camera node `id` needs, if any.
pub fn required_camera(id: &str) -> Option<CameraId> {
    NODES
        .iter()
        .find(|e| (e.decl)().model().id == id)
        .and_then(|e| e.camera)
}

/// Registers the drone port types on `f`.
pub fn register_port_types(f: &mut Factory) {
    f.register_port_type::<crate::types::Position3D>()
        .register_port_type::<crate::types::Distance>()
        .register_port_type::<crate::types::ObjData>()
        .register_port_type::<crate::types::ObjsData3D>();
}

/// Registers every node of `models` (profile-filtered and ranged models).
pub(crate) fn register_models(f: &mut Factory, models: Vec<NodeModel>, d: &Rc<DroneCtx>) {
    register_port_types(f);
    for m in models {
        if let Some(e) = NODES.iter().find(|e| (e.decl)().model().id == m.id) {
            (e.register)(f, m, d.clone());
        }
    }
}
