//! `srdrone experience`: list, show, export, import and prune the
//! experience base.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use srdrone_refine::experience::{ExperienceBase, PrunePolicy};

/// Arguments of `srdrone experience`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Experience base (SQLite); default in the user's data dir.
    #[arg(long, global = true)]
    pub experience: Option<PathBuf>,
    /// One JSON object on stdout.
    #[arg(long, global = true)]
    pub json: bool,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(clap::Subcommand, Debug)]
enum Cmd {
    /// List experiences (optionally of one run).
    List {
        /// Only this run.
        #[arg(long)]
        run: Option<String>,
    },
    /// Show one experience with its edits and plan snapshot.
    Show {
        /// Experience id.
        id: i64,
    },
    /// Export every experience as JSON lines.
    Export {
        /// Output file (`-` for stdout).
        file: PathBuf,
    },
    /// Import JSON lines written by `export` (all or nothing).
    Import {
        /// Input file.
        file: PathBuf,
    },
    /// Delete experiences.
    Prune {
        /// Delete experiences whose next flight did not improve.
        #[arg(long)]
        unimproved: bool,
        /// Keep at most N experiences per task unit (newest).
        #[arg(long)]
        max_per_unit: Option<usize>,
    },
}

/// Runs `srdrone experience`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let path = args
        .experience
        .clone()
        .unwrap_or_else(ExperienceBase::default_path);
    let mut db =
        ExperienceBase::open(&path).with_context(|| format!("opening {}", path.display()))?;
    match args.cmd {
        Cmd::List { run } => {
            let all = db.list(run.as_deref())?;
            if args.json {
                println!(
                    "{}",
                    serde_json::json!({"success": true, "count": all.len(), "experiences": all})
                );
            } else {
                for e in &all {
                    println!(
                        "{:>5}  {:<8} {:<7} it{} {:<9} {}  — {}",
                        e.id,
                        e.data.task_id.as_deref().unwrap_or("-"),
                        e.data.layer,
                        e.data.iteration,
                        match e.improved {
                            Some(true) => "improved",
                            Some(false) => "no-gain",
                            None => "unknown",
                        },
                        e.data.operation,
                        e.data.rationale
                    );
                }
                println!("{} experiences in {}", all.len(), path.display());
            }
        }
        Cmd::Show { id } => match db.get(id)? {
            Some(e) => {
                if args.json {
                    println!("{}", serde_json::json!({"success": true, "experience": e}));
                } else {
                    println!("{}", serde_json::to_string_pretty(&e)?);
                }
            }
            None => {
                if args.json {
                    println!(
                        "{}",
                        serde_json::json!({"success": false, "error": format!("no experience {id}")})
                    );
                } else {
                    eprintln!("no experience {id} in {}", path.display());
                }
                return Ok(ExitCode::from(1));
            }
        },
        Cmd::Export { file } => {
            let n = if file.as_os_str() == "-" {
                db.export_jsonl(std::io::stdout().lock())?
            } else {
                let f = std::fs::File::create(&file)
                    .with_context(|| format!("creating {}", file.display()))?;
                db.export_jsonl(std::io::BufWriter::new(f))?
            };
            if args.json && file.as_os_str() != "-" {
                println!("{}", serde_json::json!({"success": true, "exported": n}));
            } else if file.as_os_str() != "-" {
                println!("exported {n} experiences to {}", file.display());
            }
        }
        Cmd::Import { file } => {
            let f = std::fs::File::open(&file)
                .with_context(|| format!("opening {}", file.display()))?;
            let n = db
                .import_jsonl(std::io::BufReader::new(f))
                .with_context(|| format!("importing {}", file.display()))?;
            if args.json {
                println!("{}", serde_json::json!({"success": true, "imported": n}));
            } else {
                println!("imported {n} experiences into {}", path.display());
            }
        }
        Cmd::Prune {
            unimproved,
            max_per_unit,
        } => {
            let n = db.prune(&PrunePolicy {
                drop_unimproved: unimproved,
                max_per_unit,
            })?;
            if args.json {
                println!("{}", serde_json::json!({"success": true, "deleted": n}));
            } else {
                println!("deleted {n} experiences");
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
