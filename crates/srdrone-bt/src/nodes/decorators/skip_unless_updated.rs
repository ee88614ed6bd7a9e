//! `SkipUnlessUpdated` (`entry`): ticks the child only if the blackboard
//! entry was written since this node last looked (its sequence id
//! changed); otherwise SKIPPED. Once the child runs it is ticked until it
//! completes without re-checking.
//!
//! ```xml
//! <SkipUnlessUpdated entry="{target}"><FlyToCoordinates coordinates="{target}"/></SkipUnlessUpdated>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

pub(crate) const ENTRY: &str = "entry";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "SkipUnlessUpdated",
        "Skips the child unless the blackboard entry was updated since the last check.",
    )
    .port(
        PortDecl::input::<crate::value::Value>(ENTRY)
            .description("Blackboard key to watch (name or {key})"),
    )
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    make(site, NodeStatus::Skipped)
}

pub(crate) fn make(
    site: &mut NodeSite<'_>,
    if_not_updated: NodeStatus,
) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let slot = site
        .key_slot(ENTRY)
        .ok_or_else(|| super::super::invalid("missing port `entry`"))?;
    Ok(Box::new(EntryUpdated {
        slot,
        seen: 0,
        running: false,
        if_not_updated,
    }))
}

struct EntryUpdated {
    slot: u32,
    seen: u64,
    running: bool,
    if_not_updated: NodeStatus,
}

impl Behavior for EntryUpdated {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        if self.running {
            let s = cx.tick_child(0)?;
            self.running = s == NodeStatus::Running;
            return Ok(s);
        }
        let e = cx.bbs().entry(self.slot);
        if !e.exists {
            return Ok(self.if_not_updated);
        }
        let cur = e.seq;
        let prev = self.seen;
        self.seen = cur;
        if prev == cur {
            return Ok(self.if_not_updated);
        }
        let s = cx.tick_child(0)?;
        self.running = s == NodeStatus::Running;
        Ok(s)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.running = false;
        cx.reset_children();
    }
}
