//! `WasEntryUpdated` (`entry`): SUCCESS if the blackboard entry was written
//! since this node last looked (its sequence id changed), else FAILURE.
//!
//! ```xml
//! <WasEntryUpdated entry="{target}"/>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;
use crate::value::Value;

const ENTRY: &str = "entry";

pub(crate) fn decl() -> NodeDecl {
    super::super::condition(
        "WasEntryUpdated",
        "SUCCESS if the blackboard entry was updated since the last check.",
    )
    .port(PortDecl::input::<Value>(ENTRY).description("Blackboard key to watch (name or {key})"))
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let slot = site
        .key_slot(ENTRY)
        .ok_or_else(|| super::super::invalid("WasEntryUpdated needs the port `entry`"))?;
    Ok(Box::new(WasUpdated { slot, seen: 0 }))
}

struct WasUpdated {
    slot: u32,
    seen: u64,
}

impl Behavior for WasUpdated {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let e = cx.bbs().entry(self.slot);
        if !e.exists {
            return Ok(NodeStatus::Failure);
        }
        let cur = e.seq;
        let prev = std::mem::replace(&mut self.seen, cur);
        Ok(if prev != cur {
            NodeStatus::Success
        } else {
            NodeStatus::Failure
        })
    }
}
