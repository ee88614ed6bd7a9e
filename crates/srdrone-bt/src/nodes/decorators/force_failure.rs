//! `ForceFailure`: a completed child gives FAILURE; RUNNING and SKIPPED pass
//! through.
//!
//! ```xml
//! <ForceFailure><AlwaysSuccess/></ForceFailure>
//! ```

use super::inverter::Map;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "ForceFailure",
        "Returns FAILURE whenever the child completes.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Map(|s| {
        if s.is_completed() {
            NodeStatus::Failure
        } else {
            s
        }
    })))
}
