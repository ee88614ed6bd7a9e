//! `LoopBool`: loops over a queue of booleans (see `loop_node.rs` for the
//! behaviour).
//!
//! ```xml
//! <LoopBool queue="{items}" value="{item}"><UseItem item="{item}"/></LoopBool>
//! ```

use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::loop_node::decl::<bool>("LoopBool", "boolean")
}
