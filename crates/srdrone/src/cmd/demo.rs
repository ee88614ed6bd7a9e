//! `srdrone demo`: the README's main job. With the offline reasoner and the
//! simulator, runs the refinement loop on the benchmark tasks, learning into
//! a fresh experience base, and prints a summary table and the report path.
//!
//! Besides the tasks (planned by the reasoner), the demo runs:
//! * the tasks of `tasks/demo/`, whose world differs from the briefing the
//!   way a real mission's does (an obstacle nobody listed), so the first
//!   plan genuinely fails and the loop repairs it from the flight evidence;
//! * a few runs that start from a *flawed plan* (`LoopConfig::initial_plan`,
//!   as `srdrone run --plan FILE`): a correct reference plan broken by one
//!   operator of the failure-set mutation generator
//!   (`srdrone_eval::failset::mutate`), labelled with the mutation.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use srdrone_drone::EnvelopeMode;
use srdrone_eval::failset::MutationOp;
use srdrone_msg::Task;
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
    /// Task files (default: every task under tasks/ and tasks/demo/, plus
    /// the flawed-plan runs).
    #[arg(long, num_args = 1..)]
    pub tasks: Vec<PathBuf>,
    /// Skip the runs that start from a flawed (mutated) plan.
    #[arg(long)]
    pub no_flawed: bool,
    /// Output directory.
    #[arg(long, default_value = "srdrone-out/demo")]
    pub out: PathBuf,
    /// One JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The flawed-plan runs: (task id, reference plan in `tasks/plans/`,
/// mutation operator, which of the operator's sites in pre-order).
const FLAWED: [(&str, &str, MutationOp, usize); 5] = [
    ("T01", "t01-correct.xml", MutationOp::FlipDirection, 1),
    ("T02", "t02-correct.xml", MutationOp::ScaleDistance, 1),
    ("T01", "t01-correct.xml", MutationOp::SwapControl, 0),
    ("T03", "t03-correct.xml", MutationOp::StraightToTarget, 0),
    ("T04", "t04-correct.xml", MutationOp::SwapControl, 1),
];

/// One loop run of the demo.
struct DemoRun {
    task: Task,
    /// `None`: planned by the reasoner; else (label, flawed plan XML).
    flawed: Option<(String, String)>,
    /// Why the first plan should fail (demo tasks), shown in the table.
    note: Option<String>,
    /// Directory name under `--out`.
    dir: String,
}

fn flawed_runs(tasks_dir: &std::path::Path, tasks: &[Task]) -> anyhow::Result<Vec<DemoRun>> {
    let mut out = Vec::new();
    for (id, plan, op, site) in FLAWED {
        let Some(task) = tasks.iter().find(|t| t.id == id) else {
            continue;
        };
        let path = tasks_dir.join("plans").join(plan);
        let xml = std::fs::read_to_string(&path)
            .with_context(|| format!("reading reference plan {}", path.display()))?;
        let doc = srdrone_bt::parse::parse_str(&xml)
            .with_context(|| format!("parsing {}", path.display()))?;
        let muts = srdrone_eval::failset::mutate::mutations(&doc, op);
        let Some(m) = muts.get(site) else {
            anyhow::bail!(
                "{}: the mutation operator {} has {} site(s), the demo asks for #{site}",
                path.display(),
                op.as_str(),
                muts.len()
            );
        };
        out.push(DemoRun {
            task: task.clone(),
            flawed: Some((format!("{}: {}", op.as_str(), m.description), m.xml.clone())),
            note: None,
            dir: format!("{}-flawed-{}-{site}", task.id, op.as_str()),
        });
    }
    Ok(out)
}

/// Runs `srdrone demo`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let t0 = Instant::now();
    let mut runs: Vec<DemoRun> = Vec::new();
    if args.tasks.is_empty() {
        let dir = common::tasks_dir()
            .context("no tasks/ directory found; run from the repository or pass --tasks")?;
        let tasks = srdrone_eval::load_tasks_dir(&dir)
            .with_context(|| format!("loading {}", dir.display()))?;
        for t in &tasks {
            runs.push(DemoRun {
                task: t.clone(),
                flawed: None,
                note: None,
                dir: t.id.clone(),
            });
        }
        let demo_dir = dir.join("demo");
        if demo_dir.is_dir() {
            for t in srdrone_eval::load_tasks_dir(&demo_dir)
                .with_context(|| format!("loading {}", demo_dir.display()))?
            {
                runs.push(DemoRun {
                    note: Some(t.title.clone()),
                    dir: t.id.clone(),
                    task: t,
                    flawed: None,
                });
            }
        }
        if !args.no_flawed {
            runs.extend(flawed_runs(&dir, &tasks)?);
        }
    } else {
        for p in &args.tasks {
            let t =
                srdrone_eval::load_task(p).with_context(|| format!("loading {}", p.display()))?;
            runs.push(DemoRun {
                dir: t.id.clone(),
                task: t,
                flawed: None,
                note: None,
            });
        }
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let db_path = args.out.join("experience.sqlite");
    for suffix in ["", "-wal", "-shm"] {
        let _ = std::fs::remove_file(format!("{}{suffix}", db_path.display()));
    }
    let mut db = ExperienceBase::open(&db_path)?;
    let reasoner = common::reasoner(Some(&args.llm), None)?;
    let embedder = common::embedder(args.json);
    let mut rows = Vec::new();
    let mut index = String::from("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>srdrone demo</title></head><body><h1>srdrone demo</h1><table border=\"1\" cellpadding=\"4\"><tr><th>run</th><th>instruction</th><th>start</th><th>flights</th><th>first flight</th><th>delivered flight</th><th>stop</th></tr>");
    for r in &runs {
        let task = &r.task;
        let mission = common::mission_of(task)?;
        let mut exec = common::SimExecutor::new(task.clone(), args.seed, EnvelopeMode::Monitor)?;
        let t = task.clone();
        let oracle = move |log: &srdrone_msg::FlightLog| srdrone_eval::oracle::check(&t, log);
        let run_id = format!("demo-{}-s{}", r.dir, args.seed);
        let cfg = LoopConfig {
            initial_plan: r.flawed.as_ref().map(|(_, xml)| xml.clone()),
            ..LoopConfig::default()
        };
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
        .with_context(|| format!("running {}", r.dir))?;
        let dir = args.out.join(&r.dir);
        common::write_run(&dir, &report)?;
        let first = report
            .iterations
            .first()
            .and_then(|i| i.oracle.as_ref())
            .map(|o| o.success);
        let start = match (&r.flawed, &r.note) {
            (Some((label, _)), _) => format!("started from a flawed plan (mutation: {label})"),
            (None, Some(note)) => format!("planned; world differs from the briefing: {note}"),
            (None, None) => "planned".to_string(),
        };
        let row = serde_json::json!({
            "task": task.id,
            "run": r.dir,
            "category": task.category,
            "instruction": task.instruction,
            "start": start,
            "mutation": r.flawed.as_ref().map(|(l, _)| l.clone()),
            "flights": report.iterations.len(),
            "first_flight_success": first,
            "success": report.success(),
            "repaired": first == Some(false) && report.success(),
            "stop": report.stop,
            "report": dir.join("report.html").display().to_string(),
        });
        index.push_str(&format!(
            "<tr><td><a href=\"{0}/report.html\">{0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td><td>{4}</td><td>{5}</td><td>{6:?}</td></tr>",
            r.dir,
            task.instruction.replace('<', "&lt;"),
            start.replace('<', "&lt;"),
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
    let first_failed = rows
        .iter()
        .filter(|r| r["first_flight_success"] == false)
        .count();
    let secs = t0.elapsed().as_secs_f64();
    if args.json {
        println!(
            "{}",
            serde_json::json!({
                "success": ok == rows.len(),
                "tasks": rows,
                "succeeded": ok,
                "first_flight_failed": first_failed,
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
            "{:<32} {:<20} {:>7}  {:<13} {:<13} stop",
            "run", "category", "flights", "first flight", "delivered"
        );
        for r in &rows {
            println!(
                "{:<32} {:<20} {:>7}  {:<13} {:<13} {}",
                r["run"].as_str().unwrap_or(""),
                r["category"].as_str().unwrap_or(""),
                r["flights"],
                fmt_ok(r["first_flight_success"].as_bool()),
                fmt_ok(r["success"].as_bool()),
                r["stop"].as_str().unwrap_or("")
            );
            let start = r["start"].as_str().unwrap_or("");
            if start != "planned" {
                println!("  └ {start}");
            }
        }
        println!(
            "{ok}/{} runs succeeded; {first_failed} first flight(s) failed, {repaired} repaired by refinement; {secs:.1} s; {} experiences in {}",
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
