//! One module per subcommand. Each exposes `Args` (clap) and
//! `run(Args) -> anyhow::Result<ExitCode>`.

pub mod bench;
pub mod bt;
pub mod common;
pub mod demo;
pub mod embed;
pub mod eval;
pub mod exec;
pub mod experience;
pub mod models;
pub mod run;
pub mod sim;
