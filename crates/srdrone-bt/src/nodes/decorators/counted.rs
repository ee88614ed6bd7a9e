//! The core shared by `Repeat` and `RetryUntilSuccessful`: re-tick the child
//! while it keeps returning one status (SUCCESS for `Repeat`, FAILURE for
//! `RetryUntilSuccessful`), at most the number of times in an `i32` port
//! (−1 = forever). The other final status ends the decorator with that
//! status at once; running out of repetitions ends it with the repeated
//! status. A synchronous repetition yields (wake-up + RUNNING) when the tree
//! was built with `yield_loops` (quirk Q1); a SKIPPED child makes the
//! decorator SKIPPED with its counter kept.

use crate::error::{NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::status::NodeStatus;

/// See the module documentation.
pub(crate) struct Counted {
    /// The child status that triggers another repetition.
    again_on: NodeStatus,
    /// The `i32` port holding the repetition limit.
    port: &'static str,
    /// Re-read the limit after each repetition (`RetryUntilSuccessful`).
    reread: bool,
    count: i64,
}

impl Counted {
    /// `Repeat`: again on SUCCESS, limit read once per tick.
    pub(crate) fn repeat(port: &'static str) -> Self {
        Counted {
            again_on: NodeStatus::Success,
            port,
            reread: false,
            count: 0,
        }
    }

    /// `RetryUntilSuccessful`: again on FAILURE, limit re-read each time.
    pub(crate) fn retry(port: &'static str) -> Self {
        Counted {
            again_on: NodeStatus::Failure,
            port,
            reread: true,
            count: 0,
        }
    }
}

impl Behavior for Counted {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let mut max = cx
            .get_input::<i32>(self.port)
            .map_err(|e| cx.err(e.into()))? as i64;
        let opts = cx.opts();
        let mut do_loop = self.count < max || max == -1;
        cx.set_running();
        let mut iterations = 0u64;
        while do_loop {
            iterations += 1;
            if iterations > opts.max_loop {
                return Err(cx.err(NodeError::LoopLimit(opts.max_loop)));
            }
            let prev = cx.child_status(0);
            let status = cx.tick_child(0)?;
            match status {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    cx.reset_child(0);
                    return Ok(NodeStatus::Skipped);
                }
                NodeStatus::Idle => return Err(cx.logic("child returned IDLE")),
                s if s == self.again_on => {
                    self.count += 1;
                    if self.reread {
                        if let Ok(m) = cx.get_input::<i32>(self.port) {
                            max = m as i64;
                        }
                    }
                    do_loop = self.count < max || max == -1;
                    cx.reset_child(0);
                    if opts.yield_loops && prev == NodeStatus::Idle && do_loop {
                        cx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                other => {
                    self.count = 0;
                    cx.reset_child(0);
                    return Ok(other);
                }
            }
        }
        self.count = 0;
        Ok(self.again_on)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.count = 0;
        cx.reset_children();
    }
}
