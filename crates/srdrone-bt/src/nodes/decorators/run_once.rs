//! `RunOnce` (`then_skip` default true): ticks the child until it completes
//! once; afterwards returns SKIPPED (or, with `then_skip=false`, the cached
//! result) forever. Compat never re-arms (quirk Q14); strict re-arms on
//! `Tree::halt`.
//!
//! ```xml
//! <RunOnce><TakeOff/></RunOnce>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;
use crate::Mode;

const THEN_SKIP: &str = "then_skip";

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "RunOnce",
        "Runs the child until it completes once; afterwards skips it (or repeats its result).",
    )
    .port(
        PortDecl::input::<bool>(THEN_SKIP)
            .default_value("true")
            .description(
                "After the first completion return SKIPPED (true) or the first result (false)",
            ),
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(RunOnce { done: None }))
}

struct RunOnce {
    done: Option<NodeStatus>,
}

impl Behavior for RunOnce {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        if let Some(s) = self.done {
            let skip: bool = cx.get_input(THEN_SKIP).map_err(|e| cx.err(e.into()))?;
            return Ok(if skip { NodeStatus::Skipped } else { s });
        }
        cx.set_running();
        let s = cx.tick_child(0)?;
        if s.is_completed() {
            self.done = Some(s);
        }
        Ok(s)
    }

    fn on_tree_reset(&mut self, mode: Mode) {
        if mode == Mode::Strict {
            self.done = None;
        }
    }
}
