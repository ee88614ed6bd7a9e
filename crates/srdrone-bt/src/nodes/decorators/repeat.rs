//! `Repeat` (`num_cycles`, −1 = forever): re-ticks the child after each
//! SUCCESS until it succeeded `num_cycles` times (then SUCCESS); a FAILURE
//! fails at once. After a synchronous success it yields (wake-up + RUNNING,
//! quirk Q1). SKIPPED child → SKIPPED, counter kept. `num_cycles = 0` →
//! SUCCESS without ticking.
//!
//! ```xml
//! <Repeat num_cycles="4"><TurnLeft angle="90"/></Repeat>
//! ```

use super::counted::Counted;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::{NodeDecl, PortDecl};

const NUM_CYCLES: &str = "num_cycles";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "Repeat",
        "Repeats the child num_cycles times while it succeeds; fails as soon as it fails.",
    )
    .port(PortDecl::input::<i32>(NUM_CYCLES).description("Repetitions (-1 = forever)"))
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Counted::repeat(NUM_CYCLES)))
}
