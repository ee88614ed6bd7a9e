//! `Fallback`: ticks children in order; FAILURE advances within the same
//! tick, SUCCESS resets all children and succeeds, RUNNING returns RUNNING
//! (index kept), SKIPPED advances. All failed → FAILURE; all skipped →
//! SKIPPED.
//!
//! ```xml
//! <Fallback><IsLanded/><Land/></Fallback>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "Fallback",
        "Ticks children in order until one succeeds; fails when all fail.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(FallbackNode::new(false)))
}

/// Shared by `Fallback` and `AsyncFallback`.
pub(crate) struct FallbackNode {
    asynch: bool,
    current: usize,
    skipped: usize,
}

impl FallbackNode {
    pub(crate) fn new(asynch: bool) -> Self {
        FallbackNode {
            asynch,
            current: 0,
            skipped: 0,
        }
    }
}

impl Behavior for FallbackNode {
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
                NodeStatus::Success => {
                    cx.reset_children();
                    self.current = 0;
                    return Ok(NodeStatus::Success);
                }
                NodeStatus::Failure => {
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
                NodeStatus::Idle => return Err(super::sequence::idle_error(cx)),
            }
        }
        let all_skipped = self.skipped == n;
        cx.reset_children();
        self.current = 0;
        self.skipped = 0;
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Failure
        })
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.current = 0;
        self.skipped = 0;
        cx.reset_children();
    }
}
