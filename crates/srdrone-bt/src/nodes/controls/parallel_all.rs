//! `ParallelAll` (`max_failures` default 1): ticks every child that has not
//! completed; never stops early. When every child has completed or been
//! skipped it halts all children and returns FAILURE if `failures ≥
//! max_failures`, else SUCCESS. All skipped → SKIPPED.
//!
//! ```xml
//! <ParallelAll max_failures="1"><Hover/><RecordVideo/></ParallelAll>
//! ```

use super::parallel::threshold;
use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const MAX_FAILURES: &str = "max_failures";

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "ParallelAll",
        "Ticks all children until every one has completed; fails if at least max_failures failed.",
    )
    .port(
        PortDecl::input::<i32>(MAX_FAILURES)
            .default_value("1")
            .description("Failures that make the node fail (negative: N + value + 1)"),
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(ParallelAll {
        completed: Vec::new(),
        failures: 0,
    }))
}

struct ParallelAll {
    completed: Vec<bool>,
    failures: usize,
}

impl Behavior for ParallelAll {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        let mf: i32 = cx.get_input(MAX_FAILURES).map_err(|e| cx.err(e.into()))?;
        let ft = threshold(n, mf);
        if n < ft {
            return Err(cx.logic("number of children is less than max_failures: can never fail"));
        }
        if self.completed.len() != n {
            self.completed = vec![false; n];
        }
        cx.set_running();
        let mut skipped = 0usize;
        for i in 0..n {
            if self.completed[i] {
                continue;
            }
            match cx.tick_child(i)? {
                NodeStatus::Success => self.completed[i] = true,
                NodeStatus::Failure => {
                    self.completed[i] = true;
                    self.failures += 1;
                }
                NodeStatus::Running => {}
                NodeStatus::Skipped => skipped += 1,
                NodeStatus::Idle => return Err(super::ordered::idle_error(cx)),
            }
        }
        if skipped == n {
            return Ok(NodeStatus::Skipped);
        }
        let done = self.completed.iter().filter(|c| **c).count();
        if skipped + done >= n {
            cx.reset_children();
            self.completed.iter_mut().for_each(|c| *c = false);
            let s = if self.failures >= ft {
                NodeStatus::Failure
            } else {
                NodeStatus::Success
            };
            self.failures = 0;
            return Ok(s);
        }
        Ok(NodeStatus::Running)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.completed.iter_mut().for_each(|c| *c = false);
        self.failures = 0;
        cx.reset_children();
    }
}
