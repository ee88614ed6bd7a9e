//! `ReactiveFallback`: every tick restarts at child 0. FAILURE continues;
//! RUNNING halts every other child and returns RUNNING; SUCCESS resets all
//! and succeeds; SKIPPED resets that child and continues. All failed →
//! FAILURE (SKIPPED if all skipped).
//!
//! ```xml
//! <ReactiveFallback><TargetVisible/><TurnLeft angle="30"/></ReactiveFallback>
//! ```

use super::reactive_sequence::Reactive;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "ReactiveFallback",
        "Re-ticks all children from the first every tick; a running child is halted when an earlier one succeeds.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Reactive { sequence: false }))
}
