//! `MoveBack`: move backward by `MoveBack_distance` metres (body frame).

use srdrone_bt::NodeDecl;
use srdrone_msg::Vec3;

use super::relative::RelativeMove;

/// The node ID.
pub const ID: &str = "MoveBack";

/// The declaration.
pub fn decl() -> NodeDecl {
    super::relative::decl(ID, "backward")
}

/// A new instance (body axis (-1.0, 0.0, 0.0)).
pub fn make() -> RelativeMove {
    RelativeMove::new(ID, Vec3::new(-1.0, 0.0, 0.0))
}
