//! `Delay` (`delay_msec`): the first tick of an activation starts a timer on
//! the tree clock and returns RUNNING; once the delay has elapsed the child
//! is ticked and its status returned. Halting cancels the timer.
//!
//! ```xml
//! <Delay delay_msec="500"><ForwardDetect2D/></Delay>
//! ```

use std::time::Duration;

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const DELAY_MSEC: &str = "delay_msec";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator("Delay", "Waits delay_msec, then ticks the child.").port(
        PortDecl::input::<u32>(DELAY_MSEC)
            .unit("ms")
            .description("Time to wait before ticking the child"),
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Delay { deadline: None }))
}

struct Delay {
    deadline: Option<Duration>,
}

impl Behavior for Delay {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let Some(deadline) = self.deadline else {
            let ms: u32 = cx.get_input(DELAY_MSEC).map_err(|e| cx.err(e.into()))?;
            let d = cx.now() + Duration::from_millis(ms as u64);
            self.deadline = Some(d);
            cx.set_running();
            cx.request_deadline(d);
            return Ok(NodeStatus::Running);
        };
        if cx.now() < deadline {
            cx.request_deadline(deadline);
            return Ok(NodeStatus::Running);
        }
        let s = cx.tick_child(0)?;
        if s.is_completed() {
            self.deadline = None;
        }
        Ok(s)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.deadline = None;
        cx.reset_children();
    }
}
