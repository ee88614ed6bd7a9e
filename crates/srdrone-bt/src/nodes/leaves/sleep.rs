//! `Sleep` (`msec`): RUNNING until `msec` have passed on the tree clock,
//! then SUCCESS. `msec = 0` → SUCCESS at once. Halting cancels it.
//!
//! ```xml
//! <Sleep msec="1000"/>
//! ```

use std::time::Duration;

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const MSEC: &str = "msec";

pub(crate) fn decl() -> NodeDecl {
    super::super::action("Sleep", "Waits msec (RUNNING), then returns SUCCESS.").port(
        PortDecl::input::<u32>(MSEC)
            .unit("ms")
            .description("Time to wait"),
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Sleep { deadline: None }))
}

struct Sleep {
    deadline: Option<Duration>,
}

impl Behavior for Sleep {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        match (cx.status(), self.deadline) {
            (NodeStatus::Running, Some(d)) => {
                if cx.now() >= d {
                    self.deadline = None;
                    Ok(NodeStatus::Success)
                } else {
                    cx.request_deadline(d);
                    Ok(NodeStatus::Running)
                }
            }
            (NodeStatus::Success | NodeStatus::Failure, _) => Ok(cx.status()),
            _ => {
                let ms: u32 = cx.get_input(MSEC).map_err(|e| cx.err(e.into()))?;
                if ms == 0 {
                    return Ok(NodeStatus::Success);
                }
                let d = cx.now() + Duration::from_millis(ms as u64);
                self.deadline = Some(d);
                cx.request_deadline(d);
                Ok(NodeStatus::Running)
            }
        }
    }

    fn halt(&mut self, _: &mut LeafCtx<'_>) {
        self.deadline = None;
    }
}
