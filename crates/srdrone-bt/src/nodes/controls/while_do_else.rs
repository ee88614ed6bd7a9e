//! `WhileDoElse` (2 or 3 children). The condition is re-ticked every tick.
//! SUCCESS halts the else-branch and ticks the do-branch; FAILURE halts the
//! do-branch and ticks the else-branch (with 2 children: FAILURE). A
//! completed branch resets all children and is returned.
//!
//! Quirk Q3: a SKIPPED condition makes BT.CPP return IDLE, which its parent
//! rejects (compat: an error); strict returns SKIPPED.
//!
//! ```xml
//! <WhileDoElse><TargetVisible/><Track/><Search/></WhileDoElse>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;
use crate::Mode;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "WhileDoElse",
        "Re-checks the first child every tick; runs the second while it succeeds, the third otherwise.",
    )
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let n = site.child_count();
    if site.strict() && n != 2 && n != 3 {
        return Err(site.child_count_error("2 or 3"));
    }
    Ok(Box::new(WhileDoElse))
}

struct WhileDoElse;

impl Behavior for WhileDoElse {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        if n != 2 && n != 3 {
            return Err(cx.logic("WhileDoElse must have either 2 or 3 children"));
        }
        cx.set_running();
        let s = match cx.tick_child(0)? {
            NodeStatus::Running => return Ok(NodeStatus::Running),
            NodeStatus::Success => {
                if n == 3 {
                    cx.halt_child(2);
                }
                cx.tick_child(1)?
            }
            NodeStatus::Failure => {
                if n == 3 {
                    cx.halt_child(1);
                    cx.tick_child(2)?
                } else {
                    NodeStatus::Failure
                }
            }
            NodeStatus::Skipped => {
                cx.reset_children();
                if cx.mode() == Mode::Strict {
                    return Ok(NodeStatus::Skipped);
                }
                return Err(cx.err(NodeError::InvalidStatus {
                    status: NodeStatus::Idle,
                    reason: "WhileDoElse returned IDLE because its condition was SKIPPED (BT.CPP 4.10 quirk Q3)".into(),
                }));
            }
            NodeStatus::Idle => return Err(super::ordered::idle_error(cx)),
        };
        if s == NodeStatus::Running {
            return Ok(NodeStatus::Running);
        }
        cx.reset_children();
        Ok(s)
    }
}
