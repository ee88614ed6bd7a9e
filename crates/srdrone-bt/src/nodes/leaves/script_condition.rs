//! `ScriptCondition` (`code`): runs the script; SUCCESS if its value is
//! true (non-zero number, or a `true` string), else FAILURE.
//!
//! ```xml
//! <ScriptCondition code="battery > 30 && !landed"/>
//! ```

use super::script::{code, Code, CODE};
use crate::build::NodeSite;
use crate::error::{BuildErrorKind, NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::script::truthy;
use crate::status::NodeStatus;

pub(crate) fn decl() -> NodeDecl {
    super::super::condition(
        "ScriptCondition",
        "Evaluates a script; SUCCESS if it is true, FAILURE otherwise.",
    )
    .port(PortDecl::input::<String>(CODE).description("The condition script"))
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(ScriptCondition(code(site)?)))
}

struct ScriptCondition(Code);

impl Behavior for ScriptCondition {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let v = self.0.run(cx)?;
        Ok(if truthy(&v).map_err(|e| cx.err(NodeError::Script(e)))? {
            NodeStatus::Success
        } else {
            NodeStatus::Failure
        })
    }
}
