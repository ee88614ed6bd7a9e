//! `MoveLeft`: move to the left by `MoveLeft_distance` metres (body frame).

use srdrone_bt::NodeDecl;
use srdrone_msg::Vec3;

use super::relative::RelativeMove;

/// The node ID.
pub const ID: &str = "MoveLeft";

/// The declaration.
pub fn decl() -> NodeDecl {
    super::relative::decl(ID, "to the left")
}

/// A new instance (body axis (0.0, 1.0, 0.0)).
pub fn make() -> RelativeMove {
    RelativeMove::new(ID, Vec3::new(0.0, 1.0, 0.0))
}
