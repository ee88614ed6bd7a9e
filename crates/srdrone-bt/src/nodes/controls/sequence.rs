//! `Sequence`: ticks children in order; SUCCESS advances within the same
//! tick, RUNNING returns RUNNING (the index is kept, earlier children are not
//! re-ticked), FAILURE resets all children and fails, SKIPPED advances.
//! All children skipped → SKIPPED.
//!
//! ```xml
//! <Sequence><TakeOff/><FlyToCoordinates coordinates="1;0;1"/><Land/></Sequence>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "Sequence",
        "Ticks children in order until one fails; succeeds when all succeed.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(SequenceNode::new(false)))
}

/// Shared by `Sequence` and `AsyncSequence`.
pub(crate) struct SequenceNode {
    asynch: bool,
    current: usize,
    skipped: usize,
}

impl SequenceNode {
    pub(crate) fn new(asynch: bool) -> Self {
        SequenceNode {
            asynch,
            current: 0,
            skipped: 0,
        }
    }
}

impl Behavior for SequenceNode {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        if !cx.status().is_active() {
            self.skipped = 0;
        }
        cx.set_running();
        while self.current < n {
            let prev = cx.child_status(self.current);
            match cx.tick_child(self.current)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Failure => {
                    cx.reset_children();
                    self.current = 0;
                    return Ok(NodeStatus::Failure);
                }
                NodeStatus::Success => {
                    self.current += 1;
                    if self.asynch && prev == NodeStatus::Idle && self.current < n {
                        cx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(idle_error(cx)),
            }
        }
        let all_skipped = self.skipped == n;
        cx.reset_children();
        self.current = 0;
        self.skipped = 0;
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Success
        })
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.current = 0;
        self.skipped = 0;
        cx.reset_children();
    }
}

/// `tick_child` already rejects IDLE; this keeps the matches exhaustive.
#[cold]
pub(crate) fn idle_error(cx: &LeafCtx<'_>) -> TickError {
    cx.logic("a child returned IDLE")
}
