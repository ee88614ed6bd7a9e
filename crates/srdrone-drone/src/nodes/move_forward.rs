//! `MoveForward`: move forward by `MoveForward_distance` metres (body frame).

use srdrone_bt::NodeDecl;
use srdrone_msg::Vec3;

use super::relative::RelativeMove;

/// The node ID.
pub const ID: &str = "MoveForward";

/// The declaration.
pub fn decl() -> NodeDecl {
    super::relative::decl(ID, "forward")
}

/// A new instance (body axis (1.0, 0.0, 0.0)).
pub fn make() -> RelativeMove {
    RelativeMove::new(ID, Vec3::new(1.0, 0.0, 0.0))
}
