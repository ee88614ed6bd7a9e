//! `srdrone eval`: continuous state evaluation.
//!
//! * `narrate FLIGHTLOG` — the action-centric trace through CMSR: numbered
//!   T_sem lines (or their JSON form);
//! * `oracle --task FILE FLIGHTLOG` — the task oracle's verdict;
//! * `judge --evaluator E --llm SPEC FLIGHTLOG` — one evaluator's verdict;
//! * `tokens FLIGHTLOG…` — tokens of T_sem vs filtered states vs raw stream;
//! * `gen-failset --out data/failset` — fly reference plans and their
//!   mutations, label every flight;
//! * `bench --evaluator E --llm SPEC` — Det/Loc/Exp/false alarms on the
//!   labelled failure set.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use serde_json::json;
use srdrone_eval::evaluator::{evaluator, kind_name, parse_kind};
use srdrone_eval::failset::{self, gen, metrics::BenchReport};
use srdrone_eval::{cmsr, oracle, tokens, Trace};
use srdrone_msg::{FlightLog, Task};
use srdrone_reason::{EvaluatorKind, Reasoner, SpecContext};

/// Arguments of `srdrone eval`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand, Debug)]
enum Command {
    /// Print the semantic trajectory T_sem of a flight log.
    Narrate {
        /// Flight log (JSON lines).
        log: PathBuf,
        /// One JSON object on stdout (lines, steps, memory).
        #[arg(long)]
        json: bool,
    },
    /// Check a flight log with its task's oracle (exit 1 when it failed).
    Oracle {
        /// Task file.
        #[arg(long)]
        task: PathBuf,
        /// Flight log.
        log: PathBuf,
        /// One JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Judge one flight with one evaluator (exit 1 when judged failed).
    Judge {
        /// `continuous`, `final-state` or `raw-stream`.
        #[arg(long, default_value = "continuous", value_parser = parse_evaluator)]
        evaluator: EvaluatorKind,
        /// Reasoner spec (`offline`, `openai:MODEL`, `replay:FILE`, …);
        /// default `SRDRONE_LLM`, then `offline`.
        #[arg(long)]
        llm: Option<String>,
        /// Flight log.
        log: PathBuf,
        /// Print the judge request's evidence too.
        #[arg(long)]
        show_input: bool,
        /// One JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Token counts of T_sem, the filtered states and the raw 50 Hz stream.
    Tokens {
        /// Flight logs.
        #[arg(required = true)]
        logs: Vec<PathBuf>,
        /// One JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Generate the labelled plan-level failure set.
    GenFailset {
        /// Output directory (labels.jsonl, logs/).
        #[arg(long, default_value = "data/failset")]
        out: PathBuf,
        /// Task files.
        #[arg(long, default_value = "tasks")]
        tasks: PathBuf,
        /// Reference plans (`tNN-correct*.xml`).
        #[arg(long, default_value = "tasks/plans")]
        plans: PathBuf,
        /// Profile files.
        #[arg(long, default_value = "profiles")]
        profiles_dir: PathBuf,
        /// Seeds per unmodified reference plan.
        #[arg(long, default_value_t = 5)]
        success_seeds: u64,
        /// Seeds per mutation.
        #[arg(long, default_value_t = 2)]
        mutation_seeds: u64,
        /// At most this many failures per task.
        #[arg(long, default_value_t = 24)]
        max_failures_per_task: usize,
        /// Do not write the flight logs (labels only; logs are re-flown
        /// from the seeds when needed).
        #[arg(long)]
        no_logs: bool,
        /// One JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Det / Loc / Exp / false alarms of an evaluator on the failure set.
    Bench {
        /// `continuous`, `final-state` or `raw-stream`.
        #[arg(long, value_parser = parse_evaluator)]
        evaluator: EvaluatorKind,
        /// Reasoner spec; default `SRDRONE_LLM`, then `offline`.
        #[arg(long)]
        llm: Option<String>,
        /// Failure-set directory.
        #[arg(long, default_value = "data/failset")]
        dir: PathBuf,
        /// Task files (to re-fly missing logs).
        #[arg(long, default_value = "tasks")]
        tasks: PathBuf,
        /// Profile files (to re-fly missing logs).
        #[arg(long, default_value = "profiles")]
        profiles_dir: PathBuf,
        /// Only the first N flights.
        #[arg(long)]
        limit: Option<usize>,
        /// One JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
}

fn parse_evaluator(s: &str) -> Result<EvaluatorKind, String> {
    parse_kind(s)
        .ok_or_else(|| format!("unknown evaluator {s:?} (continuous, final-state, raw-stream)"))
}

/// A bad-input failure: printed (as JSON when asked) with exit code 2.
fn bad(msg: String, json: bool) -> ExitCode {
    if json {
        println!(
            "{}",
            json!({"success": false, "error": msg, "kind": "bad_input"})
        );
    } else {
        eprintln!("error: {msg}");
    }
    ExitCode::from(2)
}

fn read_log(path: &Path) -> Result<FlightLog, String> {
    FlightLog::read_file(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn reasoner(spec: Option<&str>) -> anyhow::Result<Box<dyn Reasoner>> {
    let ctx = SpecContext {
        offline: Some(Box::new(|| {
            Ok(Box::new(srdrone_offline::OfflineReasoner::new()) as Box<dyn Reasoner>)
        })),
        ..SpecContext::default()
    };
    let spec = srdrone_reason::resolve_spec(spec, &ctx);
    srdrone_reason::from_spec(&spec, &ctx).with_context(|| format!("reasoner {spec:?}"))
}

fn flyer(profiles_dir: PathBuf) -> impl Fn(&Task, &str, u64) -> Result<FlightLog, String> {
    move |task: &Task, xml: &str, seed: u64| {
        let opts = srdrone_drone::ExecOptions {
            seed,
            profiles_dir: profiles_dir.is_dir().then(|| profiles_dir.clone()),
            ..srdrone_drone::ExecOptions::default()
        };
        srdrone_drone::fly(task, xml, &opts).map_err(|e| e.to_string())
    }
}

/// Runs `srdrone eval`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.command {
        Command::Narrate { log, json } => narrate(&log, json),
        Command::Oracle { task, log, json } => oracle_cmd(&task, &log, json),
        Command::Judge {
            evaluator,
            llm,
            log,
            show_input,
            json,
        } => judge(evaluator, llm.as_deref(), &log, show_input, json),
        Command::Tokens { logs, json } => tokens_cmd(&logs, json),
        Command::GenFailset {
            out,
            tasks,
            plans,
            profiles_dir,
            success_seeds,
            mutation_seeds,
            max_failures_per_task,
            no_logs,
            json,
        } => {
            let opts = gen::GenOptions {
                success_seeds,
                mutation_seeds,
                max_failures_per_task,
                ..gen::GenOptions::default()
            };
            gen_failset(&out, &tasks, &plans, profiles_dir, &opts, no_logs, json)
        }
        Command::Bench {
            evaluator,
            llm,
            dir,
            tasks,
            profiles_dir,
            limit,
            json,
        } => bench(
            evaluator,
            llm.as_deref(),
            &dir,
            &tasks,
            profiles_dir,
            limit,
            json,
        ),
    }
}

fn narrate(path: &Path, json: bool) -> anyhow::Result<ExitCode> {
    let log = match read_log(path) {
        Ok(l) => l,
        Err(e) => return Ok(bad(e, json)),
    };
    let trace = Trace::from_log(&log);
    let sem = cmsr::narrate(&trace, &log);
    if json {
        let mut v = sem.to_json();
        v["success"] = json!(true);
        v["tokens"] = json!(tokens::token_report(&log, &trace, &sem));
        println!("{v}");
    } else {
        print!("{}", sem.text());
    }
    Ok(ExitCode::SUCCESS)
}

fn oracle_cmd(task: &Path, path: &Path, json: bool) -> anyhow::Result<ExitCode> {
    let task = match srdrone_eval::load_task(task) {
        Ok(t) => t,
        Err(e) => return Ok(bad(e.to_string(), json)),
    };
    let log = match read_log(path) {
        Ok(l) => l,
        Err(e) => return Ok(bad(e, json)),
    };
    let v = oracle::check(&task, &log);
    if json {
        println!("{}", serde_json::to_value(&v)?);
    } else {
        println!(
            "{}: {}",
            if v.success { "SUCCESS" } else { "FAILURE" },
            v.reason
        );
        for c in &v.criteria {
            println!(
                "  [{}] {}: {}",
                if c.passed { "pass" } else { "FAIL" },
                c.kind,
                c.reason
            );
        }
    }
    Ok(if v.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn judge(
    kind: EvaluatorKind,
    llm: Option<&str>,
    path: &Path,
    show: bool,
    json: bool,
) -> anyhow::Result<ExitCode> {
    let log = match read_log(path) {
        Ok(l) => l,
        Err(e) => return Ok(bad(e, json)),
    };
    let r = match reasoner(llm) {
        Ok(r) => r,
        Err(e) => return Ok(bad(format!("{e:#}"), json)),
    };
    let e = evaluator(kind).evaluate(&log, r.as_ref())?;
    let v = &e.verdict;
    if json {
        println!(
            "{}",
            json!({
                "success": v.success,
                "evaluator": kind_name(kind),
                "reasoner": r.info().label,
                "verdict": v,
                "evidence_tokens": e.evidence_tokens,
                "call": e.record,
                "evidence": show.then_some(&e.request.evidence),
            })
        );
    } else {
        if show {
            println!("{}", e.request.evidence);
        }
        println!(
            "{} ({} evaluator, {}): {}",
            if v.success { "SUCCESS" } else { "FAILURE" },
            kind_name(kind),
            r.info().label,
            v.explanation
        );
        if let Some(n) = &v.failing_node {
            println!("failing node: {n}");
        }
        if let Some(l) = v.layer {
            println!("layer: {l}");
        }
        println!("confidence: {:.2}", v.confidence);
    }
    Ok(if v.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn tokens_cmd(paths: &[PathBuf], json: bool) -> anyhow::Result<ExitCode> {
    let mut rows = Vec::new();
    for p in paths {
        let log = match read_log(p) {
            Ok(l) => l,
            Err(e) => return Ok(bad(e, json)),
        };
        rows.push((p.display().to_string(), tokens::token_report_for(&log)));
    }
    if json {
        let v: Vec<_> = rows.iter().map(|(p, r)| json!({"log": p, "tokens": r, "t_sem_percent_of_raw": r.t_sem_percent_of_raw()})).collect();
        println!("{}", json!({"success": true, "flights": v}));
    } else {
        println!(
            "{:>8} {:>8} {:>9} {:>9} {:>7}  log",
            "samples", "T_sem", "filtered", "raw", "T_sem%"
        );
        for (p, r) in &rows {
            println!(
                "{:>8} {:>8} {:>9} {:>9} {:>6.2}%  {p}",
                r.samples,
                r.t_sem,
                r.filtered,
                r.raw,
                r.t_sem_percent_of_raw()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn gen_failset(
    out: &Path,
    tasks_dir: &Path,
    plans_dir: &Path,
    profiles_dir: PathBuf,
    opts: &gen::GenOptions,
    no_logs: bool,
    json: bool,
) -> anyhow::Result<ExitCode> {
    let tasks_dir = &super::common::in_checkout(tasks_dir);
    let plans_dir = &super::common::in_checkout(plans_dir);
    let profiles_dir = super::common::in_checkout(&profiles_dir);
    let tasks = match srdrone_eval::load_tasks_dir(tasks_dir) {
        Ok(t) => t,
        Err(e) => return Ok(bad(e.to_string(), json)),
    };
    let plans = match gen::read_ref_plans(plans_dir) {
        Ok(p) if !p.is_empty() => p,
        Ok(_) => {
            return Ok(bad(
                format!(
                    "no reference plans tNN-correct*.xml in {}",
                    plans_dir.display()
                ),
                json,
            ))
        }
        Err(e) => return Ok(bad(e.to_string(), json)),
    };
    let fly = flyer(profiles_dir);
    let mut labels = Vec::new();
    let summary = gen::generate(&tasks, &plans, &fly, opts, &mut |label, log| {
        if !no_logs {
            gen::write_log(out, label, log)?;
        }
        labels.push(label.clone());
        Ok(())
    })?;
    failset::write_labels(out, &labels)?;
    let ok = summary.failures >= 150 && summary.successes >= 50;
    if json {
        println!("{}", json!({"success": ok, "out": out, "summary": summary}));
    } else {
        println!(
            "{} flights: {} failures, {} successes ({} mutations passed the oracle, {} reference flights failed, {} errors) -> {}",
            labels.len(),
            summary.failures,
            summary.successes,
            summary.mutations_passed,
            summary.references_failed,
            summary.errors.len(),
            out.join(failset::LABELS_FILE).display()
        );
        for e in summary.errors.iter().take(10) {
            eprintln!("  {e}");
        }
        if !ok {
            eprintln!("warning: fewer than 150 failures or 50 successes");
        }
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn bench(
    kind: EvaluatorKind,
    llm: Option<&str>,
    dir: &Path,
    tasks_dir: &Path,
    profiles_dir: PathBuf,
    limit: Option<usize>,
    json: bool,
) -> anyhow::Result<ExitCode> {
    // The defaults name the checkout's data; find it from anywhere.
    let dir = &super::common::in_checkout(dir);
    let tasks_dir = &super::common::in_checkout(tasks_dir);
    let profiles_dir = super::common::in_checkout(&profiles_dir);
    let labels = match failset::read_labels(dir) {
        Ok(l) => l,
        Err(e) => return Ok(bad(e.to_string(), json)),
    };
    let tasks = match srdrone_eval::load_tasks_dir(tasks_dir) {
        Ok(t) => t,
        Err(e) => return Ok(bad(e.to_string(), json)),
    };
    let r = match reasoner(llm) {
        Ok(r) => r,
        Err(e) => return Ok(bad(format!("{e:#}"), json)),
    };
    let fly = flyer(profiles_dir);
    let ev = evaluator(kind);
    let mut report = BenchReport {
        evaluator: kind_name(kind).to_string(),
        reasoner: r.info().label,
        ..BenchReport::default()
    };
    let mut tokens_sum = 0usize;
    let mut judged = 0usize;
    for label in labels.iter().take(limit.unwrap_or(usize::MAX)) {
        let Some(task) = tasks.iter().find(|t| t.id == label.task) else {
            return Ok(bad(
                format!("{}: unknown task {}", label.flight_id, label.task),
                json,
            ));
        };
        let log = match gen::ensure_log(dir, label, task, &fly) {
            Ok(l) => l,
            Err(e) => return Ok(bad(e.to_string(), json)),
        };
        // T_sem must report every critical event and stay small.
        let trace = Trace::from_log(&log);
        let sem = cmsr::narrate(&trace, &log);
        report.critical_events += srdrone_eval::critical::critical_events(&log).len();
        report.critical_missing += srdrone_eval::critical::missing_events(&log, &sem).len();
        let pct = tokens::token_report(&log, &trace, &sem).t_sem_percent_of_raw();
        report.max_t_sem_percent = report.max_t_sem_percent.max(pct);
        match ev.evaluate(&log, r.as_ref()) {
            Ok(e) => {
                tokens_sum += e.evidence_tokens;
                judged += 1;
                report.llm_tokens += e.record.prompt_tokens + e.record.completion_tokens;
                report.add(label, failset::score(label, &e.verdict));
            }
            Err(e) => report.errors.push((label.flight_id.clone(), e.to_string())),
        }
    }
    report.mean_evidence_tokens = if judged == 0 {
        0.0
    } else {
        tokens_sum as f64 / judged as f64
    };
    let ok = report.errors.is_empty() && judged > 0 && report.critical_missing == 0;
    if json {
        let mut v = serde_json::to_value(&report)?;
        v["success"] = json!(ok);
        v["det"] = json!(report.total.det());
        v["loc"] = json!(report.total.loc());
        v["exp"] = json!(report.total.exp());
        v["false_alarm"] = json!(report.total.false_alarm());
        println!("{v}");
    } else {
        print!("{}", report.table());
        for (id, e) in report.errors.iter().take(10) {
            eprintln!("  {id}: {e}");
        }
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
