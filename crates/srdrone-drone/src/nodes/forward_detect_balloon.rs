//! `ForwardDetectBalloon` (named in the paper, absent from the release):
//! locate a balloon with the forward camera.

use srdrone_bt::{NodeDecl, PortDecl};
use srdrone_msg::CameraId;

use super::detect::{window_port, Detector, Outputs};
use crate::types::Position3D;

/// The node ID.
pub const ID: &str = "ForwardDetectBalloon";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Locate a balloon in front of the drone with the forward camera (range about 6 m, field \
             of view 87° × 58°). SUCCESS with its estimated world position; FAILURE when no balloon \
             is in view.",
        )
        .port(
            PortDecl::output::<Position3D>("BalloonPosition")
                .description("Estimated centre of the balloon, NWU")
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
        Some("balloon"),
        Outputs::Position("BalloonPosition"),
    )
}
