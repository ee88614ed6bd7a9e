//! `SequenceWithMemory`: a sequence that remembers its position. FAILURE
//! halts/resets the children from the current one onward and keeps the
//! index, so the next tick retries the failed child without re-running
//! earlier successes. Yields after a synchronous success when more children
//! remain (quirk Q1; see `BuildOptions::yield_loops`). Halt keeps the index.
//!
//! ```xml
//! <SequenceWithMemory><TakeOff/><Detect/><Land/></SequenceWithMemory>
//! ```

use super::ordered::Ordered;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "SequenceWithMemory",
        "Sequence that does not re-tick children that already succeeded, even after a failure.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Ordered::sequence_with_memory()))
}
