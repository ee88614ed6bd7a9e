//! `AlwaysFailure`: returns FAILURE.
//!
//! ```xml
//! <AlwaysFailure/>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::action("AlwaysFailure", "Returns FAILURE.")
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(AlwaysFailure))
}

struct AlwaysFailure;

impl Behavior for AlwaysFailure {
    #[inline]
    fn tick(&mut self, _: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        Ok(NodeStatus::Failure)
    }
}
