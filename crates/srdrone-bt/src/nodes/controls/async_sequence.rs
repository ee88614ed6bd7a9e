//! `AsyncSequence`: a `Sequence` that yields (wake-up + RUNNING) after a
//! child that was IDLE succeeds synchronously while more children remain, so
//! reactive ancestors can interrupt between children. With `tickOnce` it
//! still completes in one call.
//!
//! ```xml
//! <AsyncSequence><AlwaysSuccess/><AlwaysSuccess/></AsyncSequence>
//! ```

use super::ordered::Ordered;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "AsyncSequence",
        "Like Sequence, but yields between synchronously succeeding children.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Ordered::sequence(true)))
}
