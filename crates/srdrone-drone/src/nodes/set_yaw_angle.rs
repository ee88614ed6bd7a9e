//! `SetYawAngle`: turn to an absolute heading (`yaw`, degrees).

use srdrone_bt::{NodeDecl, PortDecl};

use super::common::timeout_port;
use super::turn::{Turn, YawRule};
use crate::types::Distance;

/// The node ID.
pub const ID: &str = "SetYawAngle";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Turn to an absolute heading, holding position and altitude (0° faces +x, the start \
             heading; 90° faces +y, left). SUCCESS when within 2° and the turn has stopped.",
        )
        .port(
            PortDecl::input::<Distance>("yaw")
                .description(
                    "Absolute heading in degrees (not radians), 0 = +x, positive counter-clockwise",
                )
                .unit("deg")
                .format("number"),
        )
        .port(timeout_port(20.0))
}

/// A new instance.
pub fn make() -> Turn {
    Turn::new(ID, "yaw", YawRule::Absolute)
}
