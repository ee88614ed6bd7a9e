//! `ForwardDetectFrame`: locate a square frame with the forward camera.

use srdrone_bt::{NodeDecl, PortDecl};
use srdrone_msg::CameraId;

use super::detect::{window_port, Detector, Outputs};
use crate::types::{ObjsData3D, Position3D};

/// The node ID.
pub const ID: &str = "ForwardDetectFrame";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Locate a square frame (gate) in front of the drone with the forward camera. SUCCESS with \
             the estimated world position of the centre of its opening; FAILURE when no frame is in \
             view (it never reports the drone's own position).",
        )
        .port(PortDecl::output::<ObjsData3D>("ForwardDetectFrameData").description("Detection (class, x, y, z, score), JSON"))
        .port(
            PortDecl::output::<Position3D>("FramePosition")
                .description("Centre of the frame's opening, NWU, e.g. bound to {frame_position}")
                .unit("m")
                .format("x;y;z"),
        )
        .port(
            PortDecl::output::<Position3D>(super::detect::APPROACH_PORT)
                .description(
                    "A point 1 m before the opening on the frame's normal, on the drone's side \
                     (e.g. {frame_approach}): fly here first to cross the frame head-on",
                )
                .unit("m")
                .format("x;y;z"),
        )
        .port(
            PortDecl::output::<Position3D>(super::detect::EXIT_PORT)
                .description(
                    "A point 1 m past the opening on the frame's normal (e.g. {frame_exit}): fly \
                     here from the approach point to cross",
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
        CameraId::Forward,
        Some("frame"),
        Outputs::Obj3D {
            data: "ForwardDetectFrameData",
            position: "FramePosition",
        },
    )
}
