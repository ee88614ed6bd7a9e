//! `srdrone embed` (not implemented yet).

use std::process::ExitCode;

/// Arguments of `srdrone embed`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arguments (not implemented yet).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    rest: Vec<String>,
}

/// Runs `srdrone embed`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`srdrone embed` is not implemented yet (args: {:?})", args.rest)
}
