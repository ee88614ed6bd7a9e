//! The core shared by the non-reactive ordered controls: `Sequence`,
//! `AsyncSequence`, `SequenceWithMemory`, `Fallback` and `AsyncFallback`.
//!
//! All of them tick their children in order and keep the current index
//! across ticks while a child is RUNNING. They differ in three choices,
//! which are the fields of [`Ordered`]:
//!
//! * which child status ends the node early (FAILURE for the sequences,
//!   SUCCESS for the fallbacks) — any other non-running status advances;
//! * whether an early end resets every child and the index (`Sequence`,
//!   `Fallback`) or only halts the children from the current one and keeps
//!   the index (`SequenceWithMemory`);
//! * whether the node yields RUNNING after a child finished synchronously
//!   while more remain (`Async*` always, `SequenceWithMemory` when
//!   `BuildOptions::yield_loops` is set — quirk Q1).
//!
//! SKIPPED children advance; when every child was skipped the node returns
//! SKIPPED.

use crate::error::TickError;
use crate::node::{Behavior, LeafCtx};
use crate::status::NodeStatus;

/// When an ordered control yields between synchronously finished children.
#[derive(Clone, Copy)]
pub(crate) enum Yield {
    /// Never: all synchronous children run in one tick.
    Never,
    /// Always (the `Async*` controls).
    Always,
    /// When the tree was built with `yield_loops`.
    WhenYieldLoops,
}

/// See the module documentation.
pub(crate) struct Ordered {
    /// The child status that ends the node with that same status.
    stop_on: NodeStatus,
    /// The status returned when every child ran without stopping.
    complete: NodeStatus,
    /// Keep the index and halt only the remaining children on an early end.
    memory: bool,
    yields: Yield,
    current: usize,
    skipped: usize,
}

impl Ordered {
    /// `Sequence` (`asynch` = `AsyncSequence`).
    pub(crate) fn sequence(asynch: bool) -> Self {
        Self::new(NodeStatus::Failure, false, asynch)
    }

    /// `Fallback` (`asynch` = `AsyncFallback`).
    pub(crate) fn fallback(asynch: bool) -> Self {
        Self::new(NodeStatus::Success, false, asynch)
    }

    /// `SequenceWithMemory`.
    pub(crate) fn sequence_with_memory() -> Self {
        Ordered {
            yields: Yield::WhenYieldLoops,
            ..Self::new(NodeStatus::Failure, true, false)
        }
    }

    fn new(stop_on: NodeStatus, memory: bool, asynch: bool) -> Self {
        let complete = if stop_on == NodeStatus::Failure {
            NodeStatus::Success
        } else {
            NodeStatus::Failure
        };
        Ordered {
            stop_on,
            complete,
            memory,
            yields: if asynch { Yield::Always } else { Yield::Never },
            current: 0,
            skipped: 0,
        }
    }
}

impl Behavior for Ordered {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let n = cx.child_count();
        if !cx.status().is_active() {
            self.skipped = 0;
        }
        let yields = match self.yields {
            Yield::Never => false,
            Yield::Always => true,
            Yield::WhenYieldLoops => cx.opts().yield_loops,
        };
        cx.set_running();
        while self.current < n {
            let prev = cx.child_status(self.current);
            let status = cx.tick_child(self.current)?;
            if status == NodeStatus::Running {
                return Ok(NodeStatus::Running);
            }
            if status == self.stop_on {
                if self.memory {
                    for i in self.current..n {
                        cx.halt_child(i);
                    }
                } else {
                    cx.reset_children();
                    self.current = 0;
                }
                return Ok(status);
            }
            match status {
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(idle_error(cx)),
                _ => {
                    self.current += 1;
                    if yields && prev == NodeStatus::Idle && self.current < n {
                        cx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
            }
        }
        Ok(finish(cx, self, n, self.complete))
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        // BT.CPP's SequenceWithMemory keeps its index on halt
        if !self.memory {
            self.current = 0;
            self.skipped = 0;
        }
        cx.reset_children();
    }
}

/// The common end of an ordered pass over `n` children: reset the children
/// and the counters, and return SKIPPED when every child was skipped, else
/// `done`.
fn finish(cx: &mut LeafCtx<'_>, state: &mut Ordered, n: usize, done: NodeStatus) -> NodeStatus {
    finish_pass(cx, &mut state.current, &mut state.skipped, n, done)
}

/// [`finish`] for controls with their own state (e.g. `TryCatch`).
pub(crate) fn finish_pass(
    cx: &mut LeafCtx<'_>,
    current: &mut usize,
    skipped: &mut usize,
    n: usize,
    done: NodeStatus,
) -> NodeStatus {
    let all_skipped = *skipped == n;
    cx.reset_children();
    *current = 0;
    *skipped = 0;
    if all_skipped {
        NodeStatus::Skipped
    } else {
        done
    }
}

/// `tick_child` already rejects IDLE; this keeps the matches exhaustive.
#[cold]
pub(crate) fn idle_error(cx: &LeafCtx<'_>) -> TickError {
    cx.logic("a child returned IDLE")
}
