//! `AlwaysSuccess`: returns SUCCESS.
//!
//! ```xml
//! <AlwaysSuccess/>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::action("AlwaysSuccess", "Returns SUCCESS.")
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(AlwaysSuccess))
}

struct AlwaysSuccess;

impl Behavior for AlwaysSuccess {
    #[inline]
    fn tick(&mut self, _: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        Ok(NodeStatus::Success)
    }
}
