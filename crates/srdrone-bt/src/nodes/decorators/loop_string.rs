//! `LoopString`: loops over a queue of strings (see `loop_node.rs` for the
//! behaviour).
//!
//! ```xml
//! <LoopString queue="{items}" value="{item}"><UseItem item="{item}"/></LoopString>
//! ```

use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::loop_node::decl::<String>("LoopString", "string")
}
