//! The leaf API: traits application crates implement for their actions and
//! conditions. See `LEAF_API.md` for a complete example.

use crate::error::{NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::status::NodeStatus;

/// A synchronous action: each tick completes (SUCCESS or FAILURE).
pub trait SyncAction: 'static {
    /// One tick. Returning RUNNING, IDLE or SKIPPED is an error.
    fn tick(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError>;
}

/// An action that runs over several ticks (BT.CPP's `StatefulActionNode`).
pub trait StatefulAction: 'static {
    /// First tick of an activation (node was IDLE). Return RUNNING to be
    /// ticked again through [`StatefulAction::on_running`].
    fn on_start(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError>;
    /// Following ticks while RUNNING.
    fn on_running(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError>;
    /// The node was aborted while RUNNING (never called otherwise).
    fn on_halted(&mut self, _ctx: &mut LeafCtx<'_>) {}
}

/// A condition: a synchronous check (true → SUCCESS, false → FAILURE).
pub trait Condition: 'static {
    /// Evaluates the condition.
    fn check(&mut self, ctx: &mut LeafCtx<'_>) -> Result<bool, NodeError>;
}

fn wrap(ctx: &LeafCtx<'_>, r: Result<NodeStatus, NodeError>) -> Result<NodeStatus, TickError> {
    r.map_err(|e| ctx.err(e))
}

fn invalid(ctx: &LeafCtx<'_>, status: NodeStatus, reason: &str) -> TickError {
    ctx.err(NodeError::InvalidStatus {
        status,
        reason: reason.to_string(),
    })
}

pub(crate) struct SyncAdaptor<A>(pub A);

impl<A: SyncAction> Behavior for SyncAdaptor<A> {
    fn tick(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let r = self.0.tick(ctx);
        match wrap(ctx, r)? {
            s @ (NodeStatus::Success | NodeStatus::Failure) => Ok(s),
            s => Err(invalid(
                ctx,
                s,
                "a synchronous action must return SUCCESS or FAILURE",
            )),
        }
    }
}

pub(crate) struct StatefulAdaptor<A>(pub A);

impl<A: StatefulAction> Behavior for StatefulAdaptor<A> {
    fn tick(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let r = match ctx.status() {
            NodeStatus::Idle | NodeStatus::Skipped => self.0.on_start(ctx),
            NodeStatus::Running => self.0.on_running(ctx),
            // completed and not reset yet: BT.CPP returns the stored status
            s @ (NodeStatus::Success | NodeStatus::Failure) => return Ok(s),
        };
        match wrap(ctx, r)? {
            s @ (NodeStatus::Running | NodeStatus::Success | NodeStatus::Failure) => Ok(s),
            s => Err(invalid(
                ctx,
                s,
                "a stateful action must return RUNNING, SUCCESS or FAILURE",
            )),
        }
    }

    fn halt(&mut self, ctx: &mut LeafCtx<'_>) {
        self.0.on_halted(ctx);
    }
}

pub(crate) struct ConditionAdaptor<C>(pub C);

impl<C: Condition> Behavior for ConditionAdaptor<C> {
    fn tick(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let r = self.0.check(ctx);
        match r {
            Ok(true) => Ok(NodeStatus::Success),
            Ok(false) => Ok(NodeStatus::Failure),
            Err(e) => Err(ctx.err(e)),
        }
    }
}

/// A closure as a synchronous action.
pub(crate) struct FnAction<F>(pub F);

impl<F> SyncAction for FnAction<F>
where
    F: FnMut(&mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> + 'static,
{
    fn tick(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        (self.0)(ctx)
    }
}

/// A closure as a condition.
pub(crate) struct FnCondition<F>(pub F);

impl<F> Condition for FnCondition<F>
where
    F: FnMut(&mut LeafCtx<'_>) -> Result<bool, NodeError> + 'static,
{
    fn check(&mut self, ctx: &mut LeafCtx<'_>) -> Result<bool, NodeError> {
        (self.0)(ctx)
    }
}
