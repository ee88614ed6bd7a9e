//! Decorator nodes (exactly one child). The engine resets a completed child
//! to IDLE after every tick of its decorator (spec §4).

pub(crate) mod counted;
pub(crate) mod delay;
pub(crate) mod force_failure;
pub(crate) mod force_success;
pub(crate) mod inverter;
pub(crate) mod keep_running_until_failure;
pub(crate) mod loop_bool;
pub(crate) mod loop_double;
pub(crate) mod loop_int;
pub(crate) mod loop_node;
pub(crate) mod loop_string;
pub(crate) mod precondition;
pub(crate) mod repeat;
pub(crate) mod retry_until_successful;
pub(crate) mod run_once;
pub(crate) mod skip_unless_updated;
pub(crate) mod sub_tree;
pub(crate) mod timeout;
pub(crate) mod wait_value_update;
