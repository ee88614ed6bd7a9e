//! `Precondition` (`if` script, `else` status, default FAILURE): when the
//! child is not already running, evaluates `if`; false → returns `else`
//! (FAILURE, SUCCESS, RUNNING or SKIPPED; RUNNING gives "wait until");
//! true → ticks the child, and keeps ticking it without re-checking while
//! it is RUNNING. Compat keeps the "child running" latch across a halt
//! (quirk Q13); strict clears it.
//!
//! ```xml
//! <Precondition if="battery > 20" else="FAILURE"><TakeOff/></Precondition>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::script::{truthy, Program};
use crate::status::NodeStatus;
use crate::{Mode, NodeError};

const IF: &str = "if";
const ELSE: &str = "else";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "Precondition",
        "Ticks the child only if the script `if` is true; otherwise returns `else`.",
    )
    .port(PortDecl::input::<String>(IF).description("Condition script"))
    .port(
        PortDecl::input::<NodeStatus>(ELSE)
            .default_value("FAILURE")
            .description("Status returned when the condition is false"),
    )
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let program = match site.literal(IF).map(str::to_string) {
        Some(code) => Some((code.clone(), site.compile(IF, &code)?)),
        None if site.slot(IF).is_some() => None,
        None => return Err(super::super::invalid("Precondition needs the port `if`")),
    };
    Ok(Box::new(Precondition {
        program,
        latch: false,
    }))
}

struct Precondition {
    program: Option<(String, Program)>,
    latch: bool,
}

impl Behavior for Precondition {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let else_status: NodeStatus = cx.get_input(ELSE).map_err(|e| cx.err(e.into()))?;
        if !self.latch {
            // a script read from the blackboard is re-parsed when it changes
            if cx.port_literal(IF).is_none() {
                let code: String = cx.get_input(IF).map_err(|e| cx.err(e.into()))?;
                if self.program.as_ref().is_none_or(|(c, _)| *c != code) {
                    let p = cx.compile_runtime(&code)?;
                    self.program = Some((code, p));
                }
            }
            let Some((_, p)) = &self.program else {
                return Err(cx.logic("Precondition has no script"));
            };
            let v = cx.eval(p)?;
            self.latch = truthy(&v).map_err(|e| cx.err(NodeError::Script(e)))?;
        }
        if !self.latch {
            return Ok(else_status);
        }
        let s = cx.tick_child(0)?;
        if s.is_completed() {
            self.latch = false;
        }
        Ok(s)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        if cx.mode() == Mode::Strict {
            self.latch = false;
        }
        cx.reset_children();
    }

    fn on_tree_reset(&mut self, mode: Mode) {
        if mode == Mode::Strict {
            self.latch = false;
        }
    }
}
