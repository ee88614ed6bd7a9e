//! `Inverter`: child SUCCESS → FAILURE, FAILURE → SUCCESS; RUNNING and
//! SKIPPED pass through.
//!
//! ```xml
//! <Inverter><IsLanded/></Inverter>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator("Inverter", "Swaps the child's SUCCESS and FAILURE.")
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Map(|s| match s {
        NodeStatus::Success => NodeStatus::Failure,
        NodeStatus::Failure => NodeStatus::Success,
        other => other,
    })))
}

/// A decorator that maps the child's status (Inverter, ForceSuccess, ForceFailure).
pub(crate) struct Map(pub fn(NodeStatus) -> NodeStatus);

impl Behavior for Map {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        cx.set_running();
        let s = cx.tick_child(0)?;
        Ok((self.0)(s))
    }
}
