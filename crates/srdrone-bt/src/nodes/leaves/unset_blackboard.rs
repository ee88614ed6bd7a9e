//! `UnsetBlackboard` (`key`): removes the entry (value and type); SUCCESS.
//!
//! ```xml
//! <UnsetBlackboard key="target"/>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;
use crate::value::Value;

const KEY: &str = "key";

pub(crate) fn decl() -> NodeDecl {
    super::super::action("UnsetBlackboard", "Removes a blackboard entry.")
        .port(PortDecl::input::<Value>(KEY).description("Key to remove (name or {key})"))
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let slot = site
        .key_slot(KEY)
        .ok_or_else(|| super::super::invalid("UnsetBlackboard needs the port `key`"))?;
    Ok(Box::new(Unset(slot)))
}

struct Unset(u32);

impl Behavior for Unset {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let s = self.0;
        cx.bbs().unset(s);
        Ok(NodeStatus::Success)
    }
}
