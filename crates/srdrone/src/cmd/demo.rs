//! `srdrone demo` (not implemented yet).

use std::process::ExitCode;

/// Arguments of `srdrone demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arguments (not implemented yet).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    rest: Vec<String>,
}

/// Runs `srdrone demo`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`srdrone demo` is not implemented yet (args: {:?})", args.rest)
}
