//! `TurnLeft`: Turn left (counter-clockwise seen from above) by a relative angle (`turn_attitude`, degrees).

use srdrone_bt::{NodeDecl, PortDecl};

use super::common::timeout_port;
use super::turn::{Turn, YawRule};

/// The node ID.
pub const ID: &str = "TurnLeft";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::action(ID)
        .description(
            "Turn left (counter-clockwise seen from above) by a relative angle, holding position and altitude. RUNNING while turning; SUCCESS when the heading              is within 2° of the target and the turn has stopped.",
        )
        .port(
            PortDecl::input::<f64>("turn_attitude")
                .description("Angle to turn, relative to the current heading")
                .unit("deg")
                .format("number"),
        )
        .port(timeout_port(20.0))
}

/// A new instance.
pub fn make() -> Turn {
    Turn::new(ID, "turn_attitude", YawRule::Relative(1.0))
}
