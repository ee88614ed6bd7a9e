//! `Parallel` (`success_count` default −1, `failure_count` default 1):
//! ticks every child that has not completed in this activation. After each
//! child it checks success (`successes ≥ threshold`, or with a negative
//! `success_count` also `successes + skipped ≥ threshold`) and then failure
//! (success impossible, or `failures == failure threshold`); on either it
//! resets all children (halting RUNNING ones). Negative thresholds count
//! from the number of children (−1 = all). SKIPPED children are counted per
//! tick and ticked again (quirk Q18, kept in both modes).
//!
//! ```xml
//! <Parallel success_count="1" failure_count="1"><Hover/><WaitForTarget/></Parallel>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const SUCCESS_COUNT: &str = "success_count";
const FAILURE_COUNT: &str = "failure_count";

pub(crate) fn decl() -> NodeDecl {
    super::super::control(
        "Parallel",
        "Ticks all children concurrently; succeeds or fails when the thresholds are reached.",
    )
    .port(
        PortDecl::input::<i32>(SUCCESS_COUNT)
            .default_value("-1")
            .description("Children that must succeed (negative: N + value + 1; -1 = all)"),
    )
    .port(
        PortDecl::input::<i32>(FAILURE_COUNT)
            .default_value("1")
            .description("Children that must fail to fail the node (negative: N + value + 1)"),
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Parallel {
        completed: Vec::new(),
        successes: 0,
        failures: 0,
    }))
}

pub(crate) fn threshold(n: usize, t: i32) -> usize {
    if t < 0 {
        (n as i64 + t as i64 + 1).max(0) as usize
    } else {
        t as usize
    }
}

struct Parallel {
    completed: Vec<bool>,
    successes: usize,
    failures: usize,
}

impl Parallel {
    fn clear(&mut self) {
        self.completed.iter_mut().for_each(|c| *c = false);
        self.successes = 0;
        self.failures = 0;
    }
}

impl Behavior for Parallel {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        let sc: i32 = cx.get_input(SUCCESS_COUNT).map_err(|e| cx.err(e.into()))?;
        let fc: i32 = cx.get_input(FAILURE_COUNT).map_err(|e| cx.err(e.into()))?;
        let st = threshold(n, sc);
        let ft = threshold(n, fc);
        if n < st {
            return Err(cx.logic(
                "number of children is less than the success threshold: can never succeed",
            ));
        }
        if n < ft {
            return Err(
                cx.logic("number of children is less than the failure threshold: can never fail")
            );
        }
        if self.completed.len() != n {
            self.completed = vec![false; n];
        }
        cx.set_running();
        let mut skipped = 0usize;
        for i in 0..n {
            if !self.completed[i] {
                match cx.tick_child(i)? {
                    NodeStatus::Skipped => skipped += 1,
                    NodeStatus::Success => {
                        self.completed[i] = true;
                        self.successes += 1;
                    }
                    NodeStatus::Failure => {
                        self.completed[i] = true;
                        self.failures += 1;
                    }
                    NodeStatus::Running => {}
                    NodeStatus::Idle => return Err(super::ordered::idle_error(cx)),
                }
            }
            if self.successes >= st || (sc < 0 && self.successes + skipped >= st) {
                self.clear();
                cx.reset_children();
                return Ok(NodeStatus::Success);
            }
            if n - self.failures < st || self.failures == ft {
                self.clear();
                cx.reset_children();
                return Ok(NodeStatus::Failure);
            }
        }
        Ok(if skipped == n {
            NodeStatus::Skipped
        } else {
            NodeStatus::Running
        })
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.clear();
        cx.reset_children();
    }
}
