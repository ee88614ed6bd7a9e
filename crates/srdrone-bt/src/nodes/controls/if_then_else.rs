//! `IfThenElse` (2 or 3 children: condition, then, [else]). The condition
//! is ticked only while no branch is active. SUCCESS → then-branch; FAILURE
//! → else-branch, or with 2 children FAILURE at once. The branch's
//! completion resets all children and is returned.
//!
//! Quirks: a SKIPPED condition is an error in compat (Q2) and gives SKIPPED
//! in strict; with 2 children a failing condition is not reset in compat
//! (Q17) and is reset in strict.
//!
//! ```xml
//! <IfThenElse><IsAirborne/><Land/><AlwaysSuccess/></IfThenElse>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;
use crate::Mode;

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "IfThenElse",
        "If the first child succeeds tick the second, otherwise the third (or fail).",
    )
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let n = site.child_count();
    if site.strict() && n != 2 && n != 3 {
        return Err(site.child_count_error("2 or 3"));
    }
    Ok(Box::new(IfThenElse { branch: 0 }))
}

struct IfThenElse {
    branch: usize,
}

impl Behavior for IfThenElse {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        if n != 2 && n != 3 {
            return Err(cx.logic("IfThenElse must have either 2 or 3 children"));
        }
        cx.set_running();
        if self.branch == 0 {
            match cx.tick_child(0)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Success => self.branch = 1,
                NodeStatus::Failure => {
                    if n == 3 {
                        self.branch = 2;
                    } else {
                        if cx.mode() == Mode::Strict {
                            cx.reset_children();
                        }
                        return Ok(NodeStatus::Failure);
                    }
                }
                NodeStatus::Skipped => {
                    if cx.mode() == Mode::Strict {
                        cx.reset_children();
                        return Ok(NodeStatus::Skipped);
                    }
                    return Err(cx.logic(
                        "something unexpected happened in IfThenElse: the condition was SKIPPED",
                    ));
                }
                NodeStatus::Idle => return Err(super::ordered::idle_error(cx)),
            }
        }
        let s = cx.tick_child(self.branch)?;
        if s == NodeStatus::Running {
            return Ok(NodeStatus::Running);
        }
        cx.reset_children();
        self.branch = 0;
        Ok(s)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.branch = 0;
        cx.reset_children();
    }
}
