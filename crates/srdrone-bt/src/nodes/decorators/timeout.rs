//! `Timeout` (`msec`, 0 = none): ticks the child; if the child is still
//! RUNNING when `msec` have passed on the tree clock, the child is halted
//! and the node returns FAILURE. Deadlines are checked at tick time on the
//! tick thread (the strict fix of quirk Q5 is the only behaviour here).
//!
//! ```xml
//! <Timeout msec="5000"><FlyToCoordinates coordinates="2;2;1"/></Timeout>
//! ```

use std::time::Duration;

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const MSEC: &str = "msec";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "Timeout",
        "Halts the child and fails if it is still running after msec.",
    )
    .port(
        PortDecl::input::<u32>(MSEC)
            .unit("ms")
            .description("Time limit for the child (0 = no limit)"),
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Timeout {
        started: false,
        deadline: None,
    }))
}

struct Timeout {
    started: bool,
    deadline: Option<Duration>,
}

impl Behavior for Timeout {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        if !self.started {
            let ms: u32 = cx.get_input(MSEC).map_err(|e| cx.err(e.into()))?;
            self.started = true;
            cx.set_running();
            self.deadline = (ms > 0).then(|| cx.now() + Duration::from_millis(ms as u64));
        } else if let Some(d) = self.deadline {
            if cx.now() >= d && cx.child_status(0) == NodeStatus::Running {
                cx.halt_child(0);
                self.started = false;
                self.deadline = None;
                return Ok(NodeStatus::Failure);
            }
        }
        let s = cx.tick_child(0)?;
        if s.is_completed() {
            self.started = false;
            self.deadline = None;
        } else if let Some(d) = self.deadline {
            cx.request_deadline(d);
        }
        Ok(s)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.started = false;
        self.deadline = None;
        cx.reset_children();
    }
}
