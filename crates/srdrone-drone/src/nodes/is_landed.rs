//! `IsLanded`: condition — is the drone on the ground?

use std::rc::Rc;

use srdrone_bt::{Condition, LeafCtx, NodeDecl, NodeError};
use srdrone_msg::LandedState;

use crate::drone::DroneCtx;

/// The node ID.
pub const ID: &str = "IsLanded";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::condition(ID).description(
        "Condition: SUCCESS when the vehicle reports that it is on the ground, else FAILURE.",
    )
}

/// The node.
pub struct IsLanded {
    d: Rc<DroneCtx>,
}

impl IsLanded {
    /// A new instance.
    pub fn new(d: Rc<DroneCtx>) -> Self {
        IsLanded { d }
    }
}

impl Condition for IsLanded {
    fn check(&mut self, _ctx: &mut LeafCtx<'_>) -> Result<bool, NodeError> {
        Ok(self.d.vehicle.borrow().status().landed == LandedState::OnGround)
    }
}
