//! Built-in leaves.

pub(crate) mod always_failure;
pub(crate) mod always_success;
pub(crate) mod script;
pub(crate) mod script_condition;
pub(crate) mod set_blackboard;
pub(crate) mod sleep;
pub(crate) mod unset_blackboard;
pub(crate) mod was_entry_updated;
