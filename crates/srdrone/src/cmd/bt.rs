//! `srdrone bt`: behavior-tree tools — validate, fmt, diff, nodes, run.
//!
//! Exit codes: 0 success (valid / formatted / identical / tree succeeded),
//! 1 the checked thing failed (diagnostics with errors / not formatted /
//! documents differ / tree failed or still running), 2 bad input or
//! environment (unreadable file, bad manifest, unparsable tree for `run`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, Result};
use clap::{Subcommand, ValueEnum};
use serde_json::json;
use srdrone_bt::document::Document;
use srdrone_bt::manifest::Manifest;
use srdrone_bt::parse::{parse_file, ParseError, ParseErrorKind};
use srdrone_bt::validate::{self, Diagnostic};
use srdrone_bt::{diff, write, Factory};

/// Arguments of `srdrone bt`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check a tree file before running it: every problem at once.
    Validate {
        /// BehaviorTree.CPP XML file.
        file: PathBuf,
        /// JSON manifest of application nodes (added to the built-ins).
        /// Without it, nodes declared in the file's <TreeNodesModel> are
        /// accepted too.
        #[arg(long)]
        nodes: Option<PathBuf>,
        /// Hardware profile (name under profiles/ or a file): its node set
        /// and port ranges are the manifest (the action space).
        #[arg(long)]
        profile: Option<String>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Print the file in canonical format.
    Fmt {
        /// BehaviorTree.CPP XML file.
        file: PathBuf,
        /// Exit 1 if the file is not already formatted (prints nothing else).
        #[arg(long)]
        check: bool,
        /// Rewrite the file in place.
        #[arg(long)]
        write: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Structural diff of two tree files.
    Diff {
        /// Old file.
        a: PathBuf,
        /// New file.
        b: PathBuf,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Print the node models (built-ins plus a loaded manifest).
    Nodes {
        /// Output format.
        #[arg(long, value_enum, default_value_t = NodesFormat::Json)]
        format: NodesFormat,
        /// JSON manifest of application nodes to include.
        #[arg(long)]
        nodes: Option<PathBuf>,
        /// Hardware profile (name under profiles/ or a file): export its
        /// action space (built-ins plus the drone nodes it provides, with
        /// port ranges).
        #[arg(long)]
        profile: Option<String>,
    },
    /// Run a tree of built-in nodes on a virtual clock.
    Run {
        /// BehaviorTree.CPP XML file.
        file: PathBuf,
        /// Tree to run (default: the document's main tree).
        #[arg(long)]
        tree: Option<String>,
        /// Execution mode.
        #[arg(long, value_enum, default_value_t = RunMode::Strict)]
        mode: RunMode,
        /// Tick policy.
        #[arg(long, value_enum, default_value_t = Tick::WhileRunning)]
        tick: Tick,
        /// Stop after this many root ticks.
        #[arg(long, default_value_t = 1000)]
        max_ticks: u64,
        /// Virtual milliseconds between ticks.
        #[arg(long, default_value_t = 10)]
        tick_ms: u64,
        /// Write every status transition as JSON lines to this file.
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Print the final root blackboard as one JSON object on the last line.
        #[arg(long)]
        print_blackboard: bool,
        /// Print one JSON object instead of the tick lines.
        #[arg(long)]
        json: bool,
    },
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum NodesFormat {
    Xml,
    Json,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum RunMode {
    Compat,
    Strict,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Tick {
    ExactlyOnce,
    Once,
    WhileRunning,
}

/// Runs `srdrone bt`.
pub fn run(args: Args) -> Result<ExitCode> {
    match args.command {
        Command::Validate {
            file,
            nodes,
            profile,
            json,
        } => cmd_validate(&file, nodes.as_deref(), profile.as_deref(), json),
        Command::Fmt {
            file,
            check,
            write,
            json,
        } => cmd_fmt(&file, check, write, json),
        Command::Diff { a, b, json } => cmd_diff(&a, &b, json),
        Command::Nodes {
            format,
            nodes,
            profile,
        } => cmd_nodes(format, nodes.as_deref(), profile.as_deref()),
        Command::Run {
            file,
            tree,
            mode,
            tick,
            max_ticks,
            tick_ms,
            trace,
            print_blackboard,
            json,
        } => cmd_run(RunArgs {
            file,
            tree,
            mode,
            tick,
            max_ticks,
            tick_ms,
            trace,
            print_blackboard,
            json,
        }),
    }
}

/// Prints `msg` (and a JSON object with `--json`) and returns exit code 2.
fn bad_input(json: bool, msg: &str) -> Result<ExitCode> {
    if json {
        println!("{}", json!({"success": false, "error": msg}));
    } else {
        eprintln!("error: {msg}");
    }
    Ok(ExitCode::from(2))
}

/// Built-in models plus the manifest at `path`, if any (its nodes replace
/// built-ins with the same ID).
fn load_manifest(path: Option<&Path>, profile: Option<&str>) -> Result<Manifest> {
    let mut m = match profile {
        Some(spec) => {
            srdrone_drone::manifest_for_profile(spec, super::common::profiles_dir().as_deref())
                .with_context(|| format!("loading hardware profile `{spec}`"))?
        }
        None => Factory::new().manifest(),
    };
    if let Some(p) = path {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        let extra: Manifest = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a node manifest (JSON)", p.display()))?;
        for n in extra.nodes {
            m.nodes.retain(|o| o.id != n.id);
            m.nodes.push(n);
        }
    }
    Ok(m)
}

fn is_io(e: &ParseError) -> bool {
    matches!(e.kind, ParseErrorKind::Io | ParseErrorKind::TooLarge) && e.pos.line == 0
}

/// A parse error as a diagnostic-shaped JSON object.
fn parse_error_json(e: &ParseError) -> serde_json::Value {
    json!({
        "code": format!("parse_{}", e.kind.code()),
        "severity": "error",
        "message": e.message,
        "pos": e.pos,
        "file": e.file,
    })
}

fn cmd_validate(
    file: &Path,
    nodes: Option<&Path>,
    profile: Option<&str>,
    json: bool,
) -> Result<ExitCode> {
    let manifest = match load_manifest(nodes, profile) {
        Ok(m) => m,
        Err(e) => return bad_input(json, &format!("{e:#}")),
    };
    let doc = match parse_file(file) {
        Ok(d) => d,
        Err(e) if is_io(&e) => return bad_input(json, &e.to_string()),
        Err(e) => {
            if json {
                println!(
                    "{}",
                    json!({"success": false, "errors": 1, "warnings": 0,
                           "diagnostics": [parse_error_json(&e)]})
                );
            } else {
                println!("{e}");
                println!("{}: invalid (the XML does not load)", file.display());
            }
            return Ok(ExitCode::from(1));
        }
    };
    let opts = validate::Options::trusting_document_models(nodes.is_none());
    let diags = validate::validate_with(&doc, &manifest, &opts);
    let ok = validate::is_valid(&diags);
    if json {
        println!("{}", validate::to_json(&diags));
    } else {
        print_diags(file, &diags);
        let errors = diags.iter().filter(|d| d.is_error()).count();
        println!(
            "{}: {} ({} error{}, {} warning{})",
            file.display(),
            if ok { "valid" } else { "invalid" },
            errors,
            if errors == 1 { "" } else { "s" },
            diags.len() - errors,
            if diags.len() - errors == 1 { "" } else { "s" },
        );
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn print_diags(file: &Path, diags: &[Diagnostic]) {
    for d in diags {
        if d.file.is_none() {
            print!("{}:", file.display());
        }
        println!("{d}");
    }
}

fn cmd_fmt(file: &Path, check: bool, write_back: bool, json: bool) -> Result<ExitCode> {
    let original = match std::fs::read_to_string(file) {
        Ok(t) => t,
        Err(e) => return bad_input(json, &format!("cannot read {}: {e}", file.display())),
    };
    // Includes are kept as written and not loaded: formatting a file never
    // depends on other files.
    let doc = match srdrone_bt::parse::parse_str(&original) {
        Ok(d) => d,
        Err(e) => return bad_input(json, &format!("{}: {e}", file.display())),
    };
    let formatted = write::format(&doc);
    let changed = formatted != original;
    if write_back && changed {
        std::fs::write(file, &formatted)
            .with_context(|| format!("cannot write {}", file.display()))?;
    }
    let failed = check && changed && !write_back;
    if json {
        let mut v =
            json!({"success": !failed, "file": file.display().to_string(), "changed": changed});
        if !check && !write_back {
            v["formatted"] = json!(formatted);
        }
        println!("{v}");
    } else if check {
        if changed && !write_back {
            println!("{}: not formatted", file.display());
        }
    } else if !write_back {
        print!("{formatted}");
    }
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn load(file: &Path, json: bool) -> std::result::Result<Document, ExitCode> {
    parse_file(file).map_err(|e| {
        let _ = bad_input(json, &e.to_string());
        ExitCode::from(2)
    })
}

fn cmd_diff(a: &Path, b: &Path, json: bool) -> Result<ExitCode> {
    let da = match load(a, json) {
        Ok(d) => d,
        Err(c) => return Ok(c),
    };
    let db = match load(b, json) {
        Ok(d) => d,
        Err(c) => return Ok(c),
    };
    let d = diff::diff(&da, &db);
    if json {
        println!(
            "{}",
            json!({"success": d.is_empty(), "identical": d.is_empty(), "changes": d.changes})
        );
    } else if d.is_empty() {
        println!("no structural differences");
    } else {
        print!("{d}");
    }
    Ok(if d.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn cmd_nodes(format: NodesFormat, nodes: Option<&Path>, profile: Option<&str>) -> Result<ExitCode> {
    let m = match load_manifest(nodes, profile) {
        Ok(m) => m,
        Err(e) => return bad_input(false, &format!("{e:#}")),
    };
    match format {
        NodesFormat::Json => println!("{}", serde_json::to_string_pretty(&m)?),
        NodesFormat::Xml => print!("{}", write::tree_nodes_model(&m, true)),
    }
    Ok(ExitCode::SUCCESS)
}

struct RunArgs {
    file: PathBuf,
    tree: Option<String>,
    mode: RunMode,
    tick: Tick,
    max_ticks: u64,
    tick_ms: u64,
    trace: Option<PathBuf>,
    print_blackboard: bool,
    json: bool,
}

fn cmd_run(a: RunArgs) -> Result<ExitCode> {
    let doc = match load(&a.file, a.json) {
        Ok(d) => d,
        Err(c) => return Ok(c),
    };
    let mut factory = Factory::new();
    factory.set_mode(match a.mode {
        RunMode::Compat => srdrone_bt::Mode::Compat,
        RunMode::Strict => srdrone_bt::Mode::Strict,
    });
    let tree = match factory.build(&doc, a.tree.as_deref()) {
        Ok(t) => t,
        Err(e) => return bad_input(a.json, &format!("cannot build the tree: {e}")),
    };
    let mut tree = tree.with_manual_clock(srdrone_bt::ManualClock::new());
    if let Some(path) = &a.trace {
        let f = match std::fs::File::create(path) {
            Ok(f) => f,
            Err(e) => return bad_input(a.json, &format!("cannot create {}: {e}", path.display())),
        };
        tree.add_observer(Box::new(srdrone_bt::JsonLinesWriter::new(
            std::io::BufWriter::new(f),
        )));
    }
    let opts = srdrone_bt::RunOptions {
        mode: match a.tick {
            Tick::ExactlyOnce => srdrone_bt::TickMode::ExactlyOnce,
            Tick::Once => srdrone_bt::TickMode::Once,
            Tick::WhileRunning => srdrone_bt::TickMode::WhileRunning,
        },
        max_ticks: a.max_ticks.max(1),
        period: Duration::from_millis(a.tick_ms),
    };
    let json = a.json;
    let stdout = std::io::stdout();
    let result = tree.run(&opts, |n, s| {
        if !json {
            let _ = writeln!(stdout.lock(), "tick {n}: {s}");
        }
    });
    // Dropping the observers flushes the trace file.
    tree.clear_observers();
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            if json {
                println!("{}", json!({"success": false, "error": e.to_string()}));
            } else {
                println!("error: {e}");
            }
            return Ok(ExitCode::from(1));
        }
    };
    let ok = summary.status == srdrone_bt::NodeStatus::Success;
    if json {
        let mut v = json!({
            "success": ok,
            "status": summary.status.as_str(),
            "ticks": summary.ticks,
            "finished": summary.finished,
            "time_ms": summary.time.as_millis() as u64,
        });
        if a.print_blackboard {
            v["blackboard"] = tree.blackboard_json();
        }
        println!("{v}");
    } else if a.print_blackboard {
        println!("{}", tree.blackboard_json());
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
