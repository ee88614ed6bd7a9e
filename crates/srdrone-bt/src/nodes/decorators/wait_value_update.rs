//! `WaitValueUpdate` (`entry`): like `SkipUnlessUpdated`, but returns
//! RUNNING while the entry has not been updated.
//!
//! ```xml
//! <WaitValueUpdate entry="{detections}"><ProcessDetections/></WaitValueUpdate>
//! ```

use super::skip_unless_updated::{make, ENTRY};
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "WaitValueUpdate",
        "Waits (RUNNING) until the blackboard entry is updated, then ticks the child.",
    )
    .port(
        PortDecl::input::<crate::value::Value>(ENTRY)
            .description("Blackboard key to watch (name or {key})"),
    )
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    make(site, NodeStatus::Running)
}
