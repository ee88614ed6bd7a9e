//! `Repeat` (`num_cycles`, −1 = forever): re-ticks the child after each
//! SUCCESS until it succeeded `num_cycles` times (then SUCCESS); a FAILURE
//! fails at once. After a synchronous success it yields (wake-up + RUNNING,
//! quirk Q1). SKIPPED child → SKIPPED, counter kept. `num_cycles = 0` →
//! SUCCESS without ticking.
//!
//! ```xml
//! <Repeat num_cycles="4"><TurnLeft angle="90"/></Repeat>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const NUM_CYCLES: &str = "num_cycles";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "Repeat",
        "Repeats the child num_cycles times while it succeeds; fails as soon as it fails.",
    )
    .port(PortDecl::input::<i32>(NUM_CYCLES).description("Repetitions (-1 = forever)"))
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Repeat { count: 0 }))
}

struct Repeat {
    count: i64,
}

impl Behavior for Repeat {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n: i32 = cx.get_input(NUM_CYCLES).map_err(|e| cx.err(e.into()))?;
        let n = n as i64;
        let opts = cx.opts();
        let mut do_loop = self.count < n || n == -1;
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
                    self.count += 1;
                    do_loop = self.count < n || n == -1;
                    cx.reset_child(0);
                    if opts.yield_loops && prev == NodeStatus::Idle && do_loop {
                        cx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                NodeStatus::Failure => {
                    self.count = 0;
                    cx.reset_child(0);
                    return Ok(NodeStatus::Failure);
                }
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    cx.reset_child(0);
                    return Ok(NodeStatus::Skipped);
                }
                NodeStatus::Idle => return Err(cx.logic("child returned IDLE")),
            }
        }
        self.count = 0;
        Ok(NodeStatus::Success)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.count = 0;
        cx.reset_children();
    }
}
