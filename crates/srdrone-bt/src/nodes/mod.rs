//! Built-in nodes, one per file: `controls/`, `decorators/`, `leaves/`.
//! Each file declares its model (ports with descriptions) and its
//! behaviour; `factory.rs` registers them all.

pub(crate) mod controls;
pub(crate) mod decorators;
pub(crate) mod leaves;

use crate::error::BuildErrorKind;
use crate::manifest::NodeKind;
use crate::port::NodeDecl;

pub(crate) fn control(id: &str, description: &str) -> NodeDecl {
    NodeDecl::new(id, NodeKind::Control).description(description)
}

pub(crate) fn decorator(id: &str, description: &str) -> NodeDecl {
    NodeDecl::new(id, NodeKind::Decorator).description(description)
}

pub(crate) fn action(id: &str, description: &str) -> NodeDecl {
    NodeDecl::new(id, NodeKind::Action).description(description)
}

pub(crate) fn condition(id: &str, description: &str) -> NodeDecl {
    NodeDecl::new(id, NodeKind::Condition).description(description)
}

pub(crate) fn invalid(msg: impl Into<String>) -> BuildErrorKind {
    BuildErrorKind::Invalid(msg.into())
}
