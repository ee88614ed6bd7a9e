//! `TryCatch` (≥ 2 children; `catch_on_halt` default false). Children
//! 0..N−2 form the try block (run like a `Sequence`), the last child is the
//! catch. A try child's FAILURE resets the children and ticks the catch
//! child in the same tick; when the catch completes (any status) the node
//! returns FAILURE. All try children done → SUCCESS (SKIPPED if all were
//! skipped). With `catch_on_halt`, halting an active node outside catch
//! mode halts the try block and ticks the catch child once.
//!
//! ```xml
//! <TryCatch><TakeOff/><FlyToCoordinates coordinates="3;0;1"/><Land/></TryCatch>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const CATCH_ON_HALT: &str = "catch_on_halt";

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "TryCatch",
        "Runs the first children as a sequence; if one fails, runs the last child (the catch) and fails.",
    )
    .port(
        PortDecl::input::<bool>(CATCH_ON_HALT)
            .default_value("false")
            .description("Also run the catch child when the node is halted"),
    )
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    if site.child_count() < 2 {
        return Err(site.child_count_error("at least 2"));
    }
    Ok(Box::new(TryCatch {
        current: 0,
        skipped: 0,
        in_catch: false,
    }))
}

struct TryCatch {
    current: usize,
    skipped: usize,
    in_catch: bool,
}

impl TryCatch {
    fn run_catch(&mut self, cx: &mut LeafCtx<'_>, last: usize) -> Result<NodeStatus, TickError> {
        let s = cx.tick_child(last)?;
        if s == NodeStatus::Running {
            return Ok(NodeStatus::Running);
        }
        cx.reset_children();
        self.in_catch = false;
        self.current = 0;
        self.skipped = 0;
        Ok(NodeStatus::Failure)
    }
}

impl Behavior for TryCatch {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        if n < 2 {
            return Err(cx.logic("TryCatch must have at least 2 children"));
        }
        let last = n - 1;
        if !cx.status().is_active() {
            self.skipped = 0;
        }
        cx.set_running();
        if self.in_catch {
            return self.run_catch(cx, last);
        }
        while self.current < last {
            match cx.tick_child(self.current)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Failure => {
                    cx.reset_children();
                    self.in_catch = true;
                    return self.run_catch(cx, last);
                }
                NodeStatus::Success => self.current += 1,
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(super::ordered::idle_error(cx)),
            }
        }
        Ok(super::ordered::finish_pass(
            cx,
            &mut self.current,
            &mut self.skipped,
            last,
            NodeStatus::Success,
        ))
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        let catch_on_halt = cx.get_input::<bool>(CATCH_ON_HALT).unwrap_or(false);
        let n = cx.child_count();
        if catch_on_halt && cx.status().is_active() && !self.in_catch && n >= 2 {
            for i in 0..n - 1 {
                cx.halt_child(i);
            }
            // best effort: one synchronous tick of the catch child
            if let Ok(NodeStatus::Running) = cx.tick_child(n - 1) {
                cx.halt_child(n - 1);
            }
        }
        self.current = 0;
        self.skipped = 0;
        self.in_catch = false;
        cx.reset_children();
    }
}
