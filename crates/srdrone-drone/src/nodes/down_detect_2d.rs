//! `DownDetect2D`: detect an object class with the downward camera.

use srdrone_bt::{NodeDecl, PortDecl};
use srdrone_msg::CameraId;

use super::detect::{class_port, window_port, Detector, Outputs};
use crate::types::{ObjData, Position3D};

/// The node ID.
pub const ID: &str = "DownDetect2D";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Look with the downward camera for an object of class `classtype` (e.g. landing_mark) \
             below the drone (footprint about ±1 m at 2 m altitude, range 3 m). SUCCESS with the \
             box and world position of the object; FAILURE when it is not in view.",
        )
        .port(class_port(None))
        .port(
            PortDecl::output::<ObjData>("DownObjData")
                .description("Detection (class, score, box in px, world position), JSON"),
        )
        .port(
            PortDecl::output::<Position3D>("DownObjPosition")
                .description(
                    "Estimated world position of the object (on the floor for a landing mark), NWU",
                )
                .unit("m")
                .format("x;y;z"),
        )
        .port(window_port(1.0))
}

/// A new instance.
pub fn make() -> Detector {
    Detector::new(
        ID,
        CameraId::Down,
        None,
        Outputs::Obj2D {
            data: "DownObjData",
            position: "DownObjPosition",
        },
    )
}
