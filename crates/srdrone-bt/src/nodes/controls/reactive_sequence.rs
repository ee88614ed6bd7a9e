//! `ReactiveSequence`: every tick restarts at child 0. SUCCESS continues;
//! RUNNING halts every other child and returns RUNNING; FAILURE resets all
//! and fails; SKIPPED resets that child and continues. After the last
//! child: reset, SUCCESS (SKIPPED if all skipped).
//!
//! The newly RUNNING child has already been started when its siblings are
//! halted (quirk Q6, kept in both modes).
//!
//! ```xml
//! <ReactiveSequence><BatteryOk/><FlyToCoordinates coordinates="2;0;1"/></ReactiveSequence>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "ReactiveSequence",
        "Re-ticks all children from the first every tick; a running child is halted when an earlier one fails.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Reactive { sequence: true }))
}

/// Shared by `ReactiveSequence` (`sequence = true`) and `ReactiveFallback`.
pub(crate) struct Reactive {
    pub(crate) sequence: bool,
}

impl Behavior for Reactive {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        let (go_on, stop) = if self.sequence {
            (NodeStatus::Success, NodeStatus::Failure)
        } else {
            (NodeStatus::Failure, NodeStatus::Success)
        };
        let mut all_skipped = true;
        cx.set_running();
        for i in 0..n {
            let s = cx.tick_child(i)?;
            all_skipped &= s == NodeStatus::Skipped;
            match s {
                NodeStatus::Running => {
                    for j in 0..n {
                        if j != i {
                            cx.halt_child(j);
                        }
                    }
                    return Ok(NodeStatus::Running);
                }
                NodeStatus::Skipped => cx.halt_child(i),
                s if s == stop => {
                    cx.reset_children();
                    return Ok(stop);
                }
                s if s == go_on => {}
                _ => return Err(super::ordered::idle_error(cx)),
            };
        }
        cx.reset_children();
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            go_on
        })
    }
}
