//! `MoveUp`: move up by `MoveUp_distance` metres (body frame).

use srdrone_bt::NodeDecl;
use srdrone_msg::Vec3;

use super::relative::RelativeMove;

/// The node ID.
pub const ID: &str = "MoveUp";

/// The declaration.
pub fn decl() -> NodeDecl {
    super::relative::decl(ID, "up")
}

/// A new instance (body axis (0.0, 0.0, 1.0)).
pub fn make() -> RelativeMove {
    RelativeMove::new(ID, Vec3::new(0.0, 0.0, 1.0))
}
