//! `srdrone demo`: the README's main job. With the offline reasoner and the
//! simulator, runs the refinement loop on the benchmark tasks, learning into
//! a fresh experience base, and prints a summary table and the report path.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use srdrone_drone::EnvelopeMode;
use srdrone_refine::experience::ExperienceBase;
use srdrone_refine::{run_loop, LoopConfig, LoopContext};

use super::common;

/// Arguments of `srdrone demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Reasoner spec (default: offline).
    #[arg(long, default_value = "offline")]
    pub llm: String,
    /// World seed for every task.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Task files (default: every task under tasks/).
    #[arg(long, num_args = 1..)]
    pub tasks: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "srdrone-out/demo")]
    pub out: PathBuf,
    /// One JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `srdrone demo`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let t0 = Instant::now();
    let tasks = if args.tasks.is_empty() {
        let dir = common::tasks_dir()
            .context("no tasks/ directory found; run from the repository or pass --tasks")?;
        srdrone_eval::load_tasks_dir(&dir).with_context(|| format!("loading {}", dir.display()))?
    } else {
        args.tasks
            .iter()
            .map(|p| srdrone_eval::load_task(p).with_context(|| format!("loading {}", p.display())))
            .collect::<anyhow::Result<Vec<_>>>()?
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let db_path = args.out.join("experience.sqlite");
    for suffix in ["", "-wal", "-shm"] {
        let _ = std::fs::remove_file(format!("{}{suffix}", db_path.display()));
    }
    let mut db = ExperienceBase::open(&db_path)?;
    let reasoner = common::reasoner(Some(&args.llm), None)?;
    let embedder = common::embedder(args.json);
    let cfg = LoopConfig::default();
    let mut rows = Vec::new();
    let mut index = String::from("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>srdrone demo</title></head><body><h1>srdrone demo</h1><table border=\"1\" cellpadding=\"4\"><tr><th>task</th><th>instruction</th><th>flights</th><th>first flight</th><th>delivered flight</th><th>stop</th></tr>");
    for task in &tasks {
        let mission = common::mission_of(task)?;
        let mut exec = common::SimExecutor::new(task.clone(), args.seed, EnvelopeMode::Monitor)?;
        let t = task.clone();
        let oracle = move |log: &srdrone_msg::FlightLog| srdrone_eval::oracle::check(&t, log);
        let run_id = format!("demo-{}-s{}", task.id, args.seed);
        let report = run_loop(
            &run_id,
            args.seed,
            &mission,
            &cfg,
            LoopContext {
                reasoner: reasoner.as_ref(),
                executor: &mut exec,
                oracle: Some(&oracle),
                experience: Some(&mut db),
                embedder: embedder
                    .as_ref()
                    .map(|e| e as &dyn srdrone_refine::TextEmbedder),
                on_iteration: None,
            },
        )
        .with_context(|| format!("running task {}", task.id))?;
        let dir = args.out.join(&task.id);
        common::write_run(&dir, &report)?;
        let first = report
            .iterations
            .first()
            .and_then(|i| i.oracle.as_ref())
            .map(|o| o.success);
        let row = serde_json::json!({
            "task": task.id,
            "category": task.category,
            "instruction": task.instruction,
            "flights": report.iterations.len(),
            "first_flight_success": first,
            "success": report.success(),
            "repaired": first == Some(false) && report.success(),
            "stop": report.stop,
            "report": dir.join("report.html").display().to_string(),
        });
        index.push_str(&format!(
            "<tr><td><a href=\"{0}/report.html\">{0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td><td>{4}</td><td>{5:?}</td></tr>",
            task.id,
            task.instruction.replace('<', "&lt;"),
            report.iterations.len(),
            fmt_ok(first),
            fmt_ok(Some(report.success())),
            report.stop
        ));
        rows.push(row);
    }
    index.push_str("</table></body></html>\n");
    let index_path = args.out.join("index.html");
    std::fs::write(&index_path, index)?;
    let ok = rows.iter().filter(|r| r["success"] == true).count();
    let repaired = rows.iter().filter(|r| r["repaired"] == true).count();
    let secs = t0.elapsed().as_secs_f64();
    if args.json {
        println!(
            "{}",
            serde_json::json!({
                "success": ok == rows.len(),
                "tasks": rows,
                "succeeded": ok,
                "repaired": repaired,
                "reasoner": reasoner.info().label,
                "seconds": secs,
                "report": index_path.display().to_string(),
                "experience_base": db_path.display().to_string(),
                "experiences": db.len()?,
            })
        );
    } else {
        println!(
            "srdrone demo — reasoner: {}, seed {}",
            reasoner.info().label,
            args.seed
        );
        println!(
            "{:<5} {:<22} {:>7}  {:<13} {:<13} stop",
            "task", "category", "flights", "first flight", "delivered"
        );
        for r in &rows {
            println!(
                "{:<5} {:<22} {:>7}  {:<13} {:<13} {}",
                r["task"].as_str().unwrap_or(""),
                r["category"].as_str().unwrap_or(""),
                r["flights"],
                fmt_ok(r["first_flight_success"].as_bool()),
                fmt_ok(r["success"].as_bool()),
                r["stop"].as_str().unwrap_or("")
            );
        }
        println!(
            "{ok}/{} tasks succeeded ({repaired} repaired by refinement) in {secs:.1} s; {} experiences in {}",
            rows.len(),
            db.len()?,
            db_path.display()
        );
        println!("report: {}", index_path.display());
    }
    Ok(ExitCode::from(if ok == rows.len() { 0 } else { 1 }))
}

fn fmt_ok(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "success",
        Some(false) => "failure",
        None => "-",
    }
}
