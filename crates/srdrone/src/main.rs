//! The `srdrone` command-line front end.
//!
//! This crate is glue: it parses arguments, calls into the library crates and
//! prints results. Each subcommand lives in its own module under `cmd/`.
//!
//! # Exit codes
//!
//! * `0` — success (the plan is valid, the flight passed its oracle, …).
//! * `1` — the checked thing failed (invalid plan, oracle says no, …).
//! * `2` — bad input or environment (unreadable file, bad flag, no model, …).
//!
//! Every command that reports a result accepts `--json` and then prints one
//! JSON object on stdout whose `success` field carries the verdict.

mod cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// srdrone: LLM-driven self-refinement for embodied drone task planning.
#[derive(Parser, Debug)]
#[command(name = "srdrone", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Behavior trees: validate, run, format, diff, export node models.
    Bt(cmd::bt::Args),
    /// Fly one plan on one task and check it with the task oracle.
    Exec(cmd::exec::Args),
    /// The simulator as a service (e.g. a MAVLink vehicle).
    Sim(cmd::sim::Args),
    /// Continuous state evaluation: narrate flights, run evaluator benchmarks.
    Eval(cmd::eval::Args),
    /// Sentence embeddings: print dimension and cosine similarity matrix.
    Embed(cmd::embed::Args),
    /// Provision embedding models.
    Models(cmd::models::Args),
    /// The self-refinement loop on one task.
    Run(cmd::run::Args),
    /// Offline demo of the refinement loop on several tasks.
    Demo(cmd::demo::Args),
    /// The paper's benchmark: methods, ablations, reports.
    Bench(cmd::bench::Args),
    /// Inspect and manage the experience base.
    Experience(cmd::experience::Args),
}

fn main() -> ExitCode {
    quiet_broken_pipe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}

/// `srdrone … | head` closes stdout early; `println!` then panics with
/// "failed printing to stdout: Broken pipe". The reader chose to stop, so
/// this is not an error of ours: end quietly with 0, as other Unix tools do.
/// Every other panic goes to the default hook. (Rust ignores SIGPIPE, so
/// sockets keep returning EPIPE errors to the MAVLink code as before.)
fn quiet_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info);
    }));
}

/// Dispatches to one function per subcommand.
fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Bt(a) => cmd::bt::run(a),
        Command::Exec(a) => cmd::exec::run(a),
        Command::Sim(a) => cmd::sim::run(a),
        Command::Eval(a) => cmd::eval::run(a),
        Command::Embed(a) => cmd::embed::run(a),
        Command::Models(a) => cmd::models::run(a),
        Command::Run(a) => cmd::run::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        Command::Experience(a) => cmd::experience::run(a),
    }
}
