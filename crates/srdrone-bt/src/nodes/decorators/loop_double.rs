//! `LoopDouble`: loops over a queue of numbers (see `loop_node.rs` for the
//! behaviour).
//!
//! ```xml
//! <LoopDouble queue="{items}" value="{item}"><UseItem item="{item}"/></LoopDouble>
//! ```

use crate::port::NodeDecl;

pub(crate) fn decl() -> NodeDecl {
    super::loop_node::decl::<f64>("LoopDouble", "number")
}
