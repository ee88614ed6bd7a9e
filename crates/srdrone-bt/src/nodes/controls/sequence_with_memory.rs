//! `SequenceWithMemory`: a sequence that remembers its position. FAILURE
//! halts/resets the children from the current one onward and keeps the
//! index, so the next tick retries the failed child without re-running
//! earlier successes. Yields after a synchronous success when more children
//! remain (quirk Q1; see `BuildOptions::yield_loops`). Halt keeps the index.
//!
//! ```xml
//! <SequenceWithMemory><TakeOff/><Detect/><Land/></SequenceWithMemory>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "SequenceWithMemory",
        "Sequence that does not re-tick children that already succeeded, even after a failure.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(SequenceWithMemory {
        current: 0,
        skipped: 0,
    }))
}

struct SequenceWithMemory {
    current: usize,
    skipped: usize,
}

impl Behavior for SequenceWithMemory {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        if !cx.status().is_active() {
            self.skipped = 0;
        }
        let yield_loops = cx.opts().yield_loops;
        cx.set_running();
        while self.current < n {
            let prev = cx.child_status(self.current);
            match cx.tick_child(self.current)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Failure => {
                    for i in self.current..n {
                        cx.halt_child(i);
                    }
                    return Ok(NodeStatus::Failure);
                }
                NodeStatus::Success => {
                    self.current += 1;
                    if yield_loops && prev == NodeStatus::Idle && self.current < n {
                        cx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(super::sequence::idle_error(cx)),
            }
        }
        let all_skipped = self.skipped == n;
        cx.reset_children();
        self.current = 0;
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Success
        })
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        // BT.CPP keeps the index on halt
        cx.reset_children();
    }
}
