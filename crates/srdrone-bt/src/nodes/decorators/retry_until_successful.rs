//! `RetryUntilSuccessful` (`num_attempts`, −1 = forever): re-ticks the child
//! after each FAILURE until it succeeds (SUCCESS) or the attempts are used
//! up (FAILURE). `num_attempts` is re-read after each failure. Yields after
//! a synchronous failure (quirk Q1). SKIPPED child → SKIPPED.
//! `num_attempts = 0` → FAILURE without ticking.
//!
//! ```xml
//! <RetryUntilSuccessful num_attempts="3"><ForwardDetect2D/></RetryUntilSuccessful>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const NUM_ATTEMPTS: &str = "num_attempts";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "RetryUntilSuccessful",
        "Retries the child up to num_attempts times until it succeeds.",
    )
    .port(PortDecl::input::<i32>(NUM_ATTEMPTS).description("Attempts (-1 = forever)"))
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Retry { tries: 0 }))
}

struct Retry {
    tries: i64,
}

impl Behavior for Retry {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let mut max = cx
            .get_input::<i32>(NUM_ATTEMPTS)
            .map_err(|e| cx.err(e.into()))? as i64;
        let opts = cx.opts();
        let mut do_loop = self.tries < max || max == -1;
        cx.set_running();
        let mut iterations = 0u64;
        while do_loop {
            iterations += 1;
            if iterations > opts.max_loop {
                return Err(cx.err(NodeError::LoopLimit(opts.max_loop)));
            }
            let prev = cx.child_status(0);
            match cx.tick_child(0)? {
                NodeStatus::Success => {
                    self.tries = 0;
                    cx.reset_child(0);
                    return Ok(NodeStatus::Success);
                }
                NodeStatus::Failure => {
                    self.tries += 1;
                    if let Ok(m) = cx.get_input::<i32>(NUM_ATTEMPTS) {
                        max = m as i64;
                    }
                    do_loop = self.tries < max || max == -1;
                    cx.reset_child(0);
                    if opts.yield_loops && prev == NodeStatus::Idle && do_loop {
                        cx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    cx.reset_child(0);
                    return Ok(NodeStatus::Skipped);
                }
                NodeStatus::Idle => return Err(cx.logic("child returned IDLE")),
            }
        }
        self.tries = 0;
        Ok(NodeStatus::Failure)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.tries = 0;
        cx.reset_children();
    }
}
