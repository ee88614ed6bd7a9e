//! `SubTree` (`ID`, `_autoremap`, remapped ports): a decorator over the root
//! of another `<BehaviorTree>`, with its own blackboard whose parent is the
//! caller's. `port="{key}"` aliases the caller's `key`, `port="{=}"` the
//! same name, `port="literal"` stores a typed value in the subtree's board;
//! `_autoremap="true"` makes every non-`_` key visible from the caller.
//! Built by `build.rs`, which expands the subtree.
//!
//! ```xml
//! <SubTree ID="SearchFrame" target="{frame_position}" _autoremap="false"/>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::manifest::NodeKind;
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    NodeDecl::new("SubTree", NodeKind::SubTree)
        .description("Runs another BehaviorTree of the document with its own, remapped blackboard.")
        .port(PortDecl::input::<String>("ID").description("ID of the BehaviorTree to run"))
        .port(
            PortDecl::input::<bool>("_autoremap")
                .default_value("false")
                .description("Make every blackboard key of the caller visible (except keys starting with `_`)"),
        )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(SubTreeNode))
}

/// The SubTree decorator.
pub(crate) struct SubTreeNode;

impl Behavior for SubTreeNode {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        if cx.status() == NodeStatus::Idle {
            cx.set_running();
        }
        cx.tick_child(0)
    }
}
