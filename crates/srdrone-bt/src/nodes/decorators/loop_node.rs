//! Shared implementation of `LoopInt`, `LoopBool`, `LoopDouble` and
//! `LoopString` (`queue`, `if_empty` default SUCCESS, `value` out).
//!
//! `queue` is a literal (`"1;2;3"`, parsed when the tree is built) or a
//! blackboard entry holding a list or a string (read at the start of each
//! activation). While the child is not running the front item is popped
//! into `value` and the child is ticked; a child FAILURE fails the loop.
//! Compat (quirk Q15): RUNNING after every item, `if_empty` once the queue
//! is dry, so N items take N + 1 ticks and end with `if_empty`. Strict:
//! SUCCESS right after the last item succeeds; `if_empty` only for a queue
//! that was empty from the start.

use std::collections::VecDeque;

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;
use crate::value::{PortValue, Value};
use crate::Mode;

pub(crate) const QUEUE: &str = "queue";
pub(crate) const IF_EMPTY: &str = "if_empty";
pub(crate) const VALUE: &str = "value";

pub(crate) fn decl<T: PortValue>(id: &str, what: &str) -> NodeDecl {
    super::super::decorator(
        id,
        &format!("Ticks the child once per {what} of `queue`, writing the item to `value`."),
    )
    .port(
        PortDecl::inout::<Value>(QUEUE)
            .format("a;b;c")
            .description("Items: a `;`-separated literal or a blackboard list"),
    )
    .port(
        PortDecl::input::<NodeStatus>(IF_EMPTY)
            .default_value("SUCCESS")
            .description("Status returned when the queue is empty"),
    )
    .port(PortDecl::output::<T>(VALUE).description("The current item"))
}

pub(crate) fn build<T: PortValue>(
    site: &mut NodeSite<'_>,
) -> Result<Box<dyn Behavior>, BuildErrorKind>
where
    Vec<T>: PortValue,
{
    let lenient = site.mode() == Mode::Compat;
    let static_queue = match site.literal(QUEUE) {
        Some(text) => Some(crate::value::parse_with::<Vec<T>>(text, lenient).map_err(
            |reason| BuildErrorKind::BadLiteral {
                port: QUEUE.into(),
                value: text.to_string(),
                type_name: <Vec<T>>::TYPE_NAME.into(),
                reason,
            },
        )?),
        None => None,
    };
    Ok(Box::new(LoopNode::<T> {
        static_queue,
        queue: VecDeque::new(),
        child_running: false,
        processed: 0,
    }))
}

struct LoopNode<T> {
    static_queue: Option<Vec<T>>,
    queue: VecDeque<T>,
    child_running: bool,
    processed: u64,
}

impl<T: PortValue> LoopNode<T>
where
    Vec<T>: PortValue,
{
    fn load(&mut self, cx: &LeafCtx<'_>) -> Result<(), TickError> {
        self.queue.clear();
        self.processed = 0;
        if let Some(q) = &self.static_queue {
            self.queue.extend(q.iter().cloned());
            return Ok(());
        }
        match cx.get_input::<Value>(QUEUE) {
            Ok(v) => {
                let items = <Vec<T>>::from_value(&v, cx.mode() == Mode::Compat)
                    .map_err(|reason| cx.logic(format!("port `queue`: {reason}")))?;
                self.queue.extend(items);
                Ok(())
            }
            Err(crate::PortError::Missing { .. }) | Err(crate::PortError::EntryNotFound { .. }) => {
                Ok(())
            }
            Err(crate::PortError::EntryEmpty { .. }) => Ok(()),
            Err(e) => Err(cx.err(e.into())),
        }
    }
}

impl<T: PortValue> Behavior for LoopNode<T>
where
    Vec<T>: PortValue,
{
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let strict = cx.mode() == Mode::Strict;
        if cx.status() == NodeStatus::Idle {
            self.child_running = false;
            self.load(cx)?;
        }
        let mut popped = false;
        if !self.child_running {
            if let Some(item) = self.queue.pop_front() {
                match cx.set_output(VALUE, item) {
                    // like BT.CPP, a loop without a `value` port still runs its child
                    Ok(()) | Err(crate::PortError::Missing { .. }) => {}
                    Err(e) => return Err(cx.err(e.into())),
                }
                popped = true;
            }
        }
        if !popped && !self.child_running {
            if strict && self.processed > 0 {
                self.processed = 0;
                return Ok(NodeStatus::Success);
            }
            return cx
                .get_input::<NodeStatus>(IF_EMPTY)
                .map_err(|e| cx.err(e.into()));
        }
        cx.set_running();
        let s = cx.tick_child(0)?;
        self.child_running = s == NodeStatus::Running;
        if s == NodeStatus::Failure {
            return Ok(NodeStatus::Failure);
        }
        if s == NodeStatus::Success {
            self.processed += 1;
            if strict && self.queue.is_empty() {
                self.processed = 0;
                return Ok(NodeStatus::Success);
            }
        }
        Ok(NodeStatus::Running)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.child_running = false;
        self.queue.clear();
        cx.reset_children();
    }
}
