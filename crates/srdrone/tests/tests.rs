//! Integration tests of the `srdrone` binary. One module per topic.

mod bt_cli;
mod util;
