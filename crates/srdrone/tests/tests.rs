//! Integration tests of the `srdrone` binary. One module per topic.

mod bench_cli;
mod bt_cli;
mod embed_cli;
mod eval_cli;
mod exec_cli;
mod mavlink_cli;
mod profile_cli;
mod run_cli;
mod util;
