//! `srdrone run` (not implemented yet).

use std::process::ExitCode;

/// Arguments of `srdrone run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arguments (not implemented yet).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    rest: Vec<String>,
}

/// Runs `srdrone run`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`srdrone run` is not implemented yet (args: {:?})", args.rest)
}
