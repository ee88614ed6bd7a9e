//! `AsyncFallback`: a `Fallback` that yields (wake-up + RUNNING) after a
//! child that was IDLE fails synchronously while more children remain.
//!
//! ```xml
//! <AsyncFallback><AlwaysFailure/><AlwaysSuccess/></AsyncFallback>
//! ```

use super::ordered::Ordered;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "AsyncFallback",
        "Like Fallback, but yields between synchronously failing children.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Ordered::fallback(true)))
}
