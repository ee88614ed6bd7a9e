//! `ForwardDetect2D`: detect an object class with the forward camera.

use srdrone_bt::{NodeDecl, PortDecl};
use srdrone_msg::CameraId;

use super::detect::{class_port, window_port, Detector, Outputs};
use crate::types::{ObjData, Position3D};

/// The node ID.
pub const ID: &str = "ForwardDetect2D";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Look with the forward camera for an object of class `classtype`. RUNNING during the \
             observation window; SUCCESS with the object's box and estimated world position as soon \
             as it has been seen in 5 frames (or at the end of the window); FAILURE when it is not \
             in view (it never reports the drone's own position).",
        )
        .port(class_port(None))
        .port(PortDecl::output::<ObjData>("ForwardObjData").description("Detection (class, score, box in px, world position), JSON"))
        .port(
            PortDecl::output::<Position3D>("ForwardObjPosition")
                .description("Estimated world position of the object, NWU")
                .unit("m")
                .format("x;y;z"),
        )
        .port(window_port(1.0))
}

/// A new instance.
pub fn make() -> Detector {
    Detector::new(
        ID,
        CameraId::Forward,
        None,
        Outputs::Obj2D {
            data: "ForwardObjData",
            position: "ForwardObjPosition",
        },
    )
}
