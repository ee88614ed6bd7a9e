//! `Sequence`: ticks children in order; SUCCESS advances within the same
//! tick, RUNNING returns RUNNING (the index is kept, earlier children are not
//! re-ticked), FAILURE resets all children and fails, SKIPPED advances.
//! All children skipped → SKIPPED.
//!
//! ```xml
//! <Sequence><TakeOff/><FlyToCoordinates coordinates="1;0;1"/><Land/></Sequence>
//! ```

use super::ordered::Ordered;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "Sequence",
        "Ticks children in order until one fails; succeeds when all succeed.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Ordered::sequence(false)))
}
