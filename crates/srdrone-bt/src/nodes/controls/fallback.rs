//! `Fallback`: ticks children in order; FAILURE advances within the same
//! tick, SUCCESS resets all children and succeeds, RUNNING returns RUNNING
//! (index kept), SKIPPED advances. All failed → FAILURE; all skipped →
//! SKIPPED.
//!
//! ```xml
//! <Fallback><IsLanded/><Land/></Fallback>
//! ```

use super::ordered::Ordered;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "Fallback",
        "Ticks children in order until one succeeds; fails when all fail.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Ordered::fallback(false)))
}
