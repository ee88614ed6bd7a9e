//! `ForceSuccess`: a completed child gives SUCCESS; RUNNING and SKIPPED pass
//! through.
//!
//! ```xml
//! <ForceSuccess><TryDetect/></ForceSuccess>
//! ```

use super::inverter::Map;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "ForceSuccess",
        "Returns SUCCESS whenever the child completes.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Map(|s| {
        if s.is_completed() {
            NodeStatus::Success
        } else {
            s
        }
    })))
}
