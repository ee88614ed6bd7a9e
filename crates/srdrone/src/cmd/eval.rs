//! `srdrone eval` (not implemented yet).

use std::process::ExitCode;

/// Arguments of `srdrone eval`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arguments (not implemented yet).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    rest: Vec<String>,
}

/// Runs `srdrone eval`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`srdrone eval` is not implemented yet (args: {:?})", args.rest)
}
