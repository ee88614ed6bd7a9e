//! `KeepRunningUntilFailure`: child SUCCESS → reset it and return RUNNING;
//! FAILURE → FAILURE; RUNNING → RUNNING. A SKIPPED child gives RUNNING in
//! compat (quirk Q4) and SKIPPED in strict.
//!
//! ```xml
//! <KeepRunningUntilFailure><TrackTarget/></KeepRunningUntilFailure>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::NodeDecl;
use crate::status::NodeStatus;
use crate::Mode;

pub(crate) fn decl() -> NodeDecl {
    super::super::decorator(
        "KeepRunningUntilFailure",
        "Keeps re-running the child (returning RUNNING) until it fails.",
    )
}

pub(crate) fn build(_: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(KeepRunning))
}

struct KeepRunning;

impl Behavior for KeepRunning {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        cx.set_running();
        Ok(match cx.tick_child(0)? {
            NodeStatus::Failure => NodeStatus::Failure,
            NodeStatus::Success | NodeStatus::Running => NodeStatus::Running,
            NodeStatus::Skipped if cx.mode() == Mode::Strict => NodeStatus::Skipped,
            NodeStatus::Skipped | NodeStatus::Idle => NodeStatus::Running,
        })
    }
}
