//! `LoopInt`: loops over a queue of integers (see `loop_node.rs` for the
//! behaviour).
//!
//! ```xml
//! <LoopInt queue="{items}" value="{item}"><UseItem item="{item}"/></LoopInt>
//! ```

use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::loop_node::decl::<i32>("LoopInt", "integer")
}
