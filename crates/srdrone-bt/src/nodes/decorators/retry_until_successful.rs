//! `RetryUntilSuccessful` (`num_attempts`, −1 = forever): re-ticks the child
//! after each FAILURE until it succeeds (SUCCESS) or the attempts are used
//! up (FAILURE). `num_attempts` is re-read after each failure. Yields after
//! a synchronous failure (quirk Q1). SKIPPED child → SKIPPED.
//! `num_attempts = 0` → FAILURE without ticking.
//!
//! ```xml
//! <RetryUntilSuccessful num_attempts="3"><ForwardDetect2D/></RetryUntilSuccessful>
//! ```

use super::counted::Counted;
use crate::build::NodeSite;
use crate::error::BuildErrorKind;
use crate::node::Behavior;
use crate::port::{NodeDecl, PortDecl};

const NUM_ATTEMPTS: &str = "num_attempts";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "RetryUntilSuccessful",
        "Retries the child up to num_attempts times until it succeeds.",
    )
    .port(PortDecl::input::<i32>(NUM_ATTEMPTS).description("Attempts (-1 = forever)"))
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Counted::retry(NUM_ATTEMPTS)))
}
