//! `srdrone bench`: the paper's benchmark — SRDrone, its ablations and the
//! baselines on the test tasks, with a resumable results store and a report.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde_json::json;
use srdrone_bench::{
    failset_table, load_tasks, run_suite, write_report, Method, ReportMeta, SuiteSpec,
};
use srdrone_reason::{Reasoner, SpecContext};

use super::common;

/// Arguments of `srdrone bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Reasoner spec (`offline`, `openai:MODEL`, `replay:FILE`, …; default
    /// `$SRDRONE_LLM` or `offline`).
    #[arg(long)]
    llm: Option<String>,
    /// Methods, comma-separated, or `all`: srdrone, srdrone-no-cmsr,
    /// srdrone-final-state, srdrone-no-hier, chatfly, llm-planner-hlp,
    /// llm-planner, reflect.
    #[arg(long, default_value = "all")]
    methods: String,
    /// Task ids, comma-separated (e.g. `T01,T03`), or `all`.
    #[arg(long, default_value = "all")]
    tasks: String,
    /// Seeds (trials) per task.
    #[arg(long, default_value_t = 10)]
    trials: u32,
    /// First seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Refinements after the first flight.
    #[arg(long, default_value_t = 5)]
    max_refinements: u32,
    /// Output directory (results.jsonl, report.md/html, curves/, paths/).
    #[arg(long, default_value = "bench-out")]
    out: PathBuf,
    /// Task directory.
    #[arg(long, default_value = "tasks")]
    tasks_dir: PathBuf,
    /// Profile directory (falls back to the compiled-in profiles).
    #[arg(long, default_value = "profiles")]
    profiles_dir: PathBuf,
    /// Frozen experience base export (JSON lines); `none` for an empty base.
    #[arg(long, default_value = "data/bench/experience.jsonl")]
    experience: String,
    /// Labelled failure set for the Det/Loc/Exp table (flights missing under
    /// its logs/ are flown again from their seeds); `none` to skip.
    #[arg(long, default_value = "data/failset")]
    failset: PathBuf,
    /// Training pool with gold flat plans (LLM-Planner's kNN examples).
    #[arg(long, default_value = "data/bench/train_pool.jsonl")]
    pool: PathBuf,
    /// Episode worker threads (default: available cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Reasoner calls in flight at most.
    #[arg(long, default_value_t = 4)]
    llm_concurrency: usize,
    /// Skip the per-task flight-path pictures.
    #[arg(long)]
    no_paths: bool,
    /// No progress bars on stderr (they are also off with --json or when
    /// stderr is not a terminal).
    #[arg(long, short)]
    quiet: bool,
    /// Instead of the suite: build the frozen experience base by
    /// self-refinement on the training pool (--train-dir), write gold plans
    /// to <train-dir>/plans/ and export the base to --experience.
    #[arg(long)]
    build_experience: bool,
    /// Training pool directory (disjoint from --tasks-dir).
    #[arg(long, default_value = "tasks/train")]
    train_dir: PathBuf,
    /// World seed of the training runs (kept apart from test seeds).
    #[arg(long, default_value_t = 1000)]
    train_seed: u64,
    /// One JSON object on stdout.
    #[arg(long)]
    json: bool,
}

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

/// The commit of the checkout this binary was built from (`-dirty` when
/// it has uncommitted changes), for the report.
fn commit() -> Option<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::process::Command::new("git")
        .arg("-C")
        .arg(&dir)
        .args(["describe", "--always", "--dirty", "--abbrev=40"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
}

/// Runs `srdrone bench`.
pub fn run(mut args: Args) -> anyhow::Result<ExitCode> {
    let json_out = args.json;
    // The defaults name the checkout's data; find it from anywhere.
    args.tasks_dir = common::in_checkout(&args.tasks_dir);
    args.profiles_dir = common::in_checkout(&args.profiles_dir);
    args.pool = common::in_checkout(&args.pool);
    if args.failset.as_os_str() != "none" {
        args.failset = common::in_checkout(&args.failset);
    }
    if args.experience != "none" {
        args.experience = common::in_checkout(Path::new(&args.experience))
            .to_string_lossy()
            .into_owned();
    }
    let methods = match Method::parse_list(&args.methods) {
        Ok(m) => m,
        Err(e) => return Ok(bad(e.to_string(), json_out)),
    };
    if args.trials == 0 {
        return Ok(bad("--trials must be at least 1".into(), json_out));
    }
    let ids: Option<Vec<String>> = (args.tasks.trim() != "all").then(|| {
        args.tasks
            .split(',')
            .filter(|s| !s.trim().is_empty())
            .map(|s| s.trim().to_string())
            .collect()
    });
    let profiles = args
        .profiles_dir
        .is_dir()
        .then_some(args.profiles_dir.as_path());
    let tasks = match load_tasks(&args.tasks_dir, ids.as_deref(), profiles) {
        Ok(t) if !t.is_empty() => t,
        Ok(_) => {
            return Ok(bad(
                format!("no task files in {}", args.tasks_dir.display()),
                json_out,
            ))
        }
        Err(e) => {
            return Ok(bad(
                format!(
                    "reading the task files in {}: {e}",
                    args.tasks_dir.display()
                ),
                json_out,
            ))
        }
    };
    // The reasoner; LLM exchanges are recorded beside the results.
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        return Ok(bad(format!("{}: {e}", args.out.display()), json_out));
    }
    let recording = args.out.join("recording.jsonl");
    let ctx = SpecContext {
        offline: Some(Box::new(|| {
            Ok(Box::new(srdrone_offline::OfflineReasoner::new()) as Box<dyn Reasoner>)
        })),
        record: Some(recording.clone()),
        ..SpecContext::default()
    };
    let spec = srdrone_reason::resolve_spec(args.llm.as_deref(), &ctx);
    let reasoner = match srdrone_reason::from_spec(&spec, &ctx) {
        Ok(r) => r,
        Err(e) => return Ok(bad(format!("--llm {spec:?}: {e}"), json_out)),
    };
    let info = reasoner.info();
    if args.build_experience {
        return build(&args, reasoner.as_ref(), profiles);
    }
    let offline = info.kind == srdrone_reason::ReasonerKind::Offline;
    let (experience_path, experience_bytes) = match args.experience.as_str() {
        "none" | "" => (None, None),
        p => match std::fs::read(p) {
            Ok(b) => (Some(PathBuf::from(p)), Some(b)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => (None, None),
            Err(e) => return Ok(bad(format!("--experience {p}: {e}"), json_out)),
        },
    };
    let pool = match srdrone_bench::read_pool(&args.pool) {
        Ok(p) => p,
        Err(e) => return Ok(bad(format!("--pool: {e}"), json_out)),
    };
    let mut suite = SuiteSpec {
        pool,
        methods: methods.clone(),
        trials: args.trials,
        seed0: args.seed,
        max_refinements: args.max_refinements,
        llm_concurrency: args.llm_concurrency,
        ..SuiteSpec::default()
    };
    if let Some(j) = args.jobs {
        suite.jobs = j.max(1);
    }
    let show = !(args.quiet || json_out) && std::io::stderr().is_terminal();
    let bars = show.then(|| Bars::new(&suite, &tasks, &args.out));
    let progress = |done: usize, total: usize, r: &srdrone_bench::EpisodeResult| {
        if let Some(b) = &bars {
            b.step(done, total, r);
        }
    };
    let outcome = match run_suite(
        &suite,
        &tasks,
        reasoner.as_ref(),
        experience_bytes.as_deref(),
        &args.out,
        &progress,
    ) {
        Ok(o) => o,
        Err(e) => return Ok(bad(e.to_string(), json_out)),
    };
    if let Some(b) = &bars {
        b.finish();
    }
    let meta = ReportMeta {
        model: info.label.clone(),
        offline,
        seeds: (args.seed..args.seed + args.trials as u64).collect(),
        methods,
        tasks: tasks.iter().map(|t| t.task.id.clone()).collect(),
        max_refinements: args.max_refinements,
        commit: commit(),
        recording: (!offline && recording.exists()).then_some(recording),
        experience: experience_path,
        command: std::env::args().collect::<Vec<_>>().join(" "),
        wall_s: outcome.wall_s,
        jobs: suite.jobs,
    };
    let failset = if args.failset.as_os_str() == "none" {
        None
    } else {
        // Every test task (labels may name tasks outside --tasks).
        let all = load_tasks(&args.tasks_dir, None, profiles).unwrap_or_default();
        failset_table(Path::new(&args.failset), reasoner.as_ref(), &all).unwrap_or(None)
    };
    let files = match write_report(
        &args.out,
        &outcome.results,
        &tasks,
        &meta,
        failset.as_deref(),
        !args.no_paths,
    ) {
        Ok(f) => f,
        Err(e) => return Ok(bad(e.to_string(), json_out)),
    };
    let sums = srdrone_bench::report::summaries(&outcome.results, &meta);
    let complete = outcome.errors.is_empty() && outcome.reasoner_failed == 0;
    if json_out {
        println!(
            "{}",
            json!({
                "success": complete,
                "model": meta.model,
                "offline": offline,
                "ran": outcome.ran,
                "resumed": outcome.resumed,
                "errors": outcome.errors,
                "reasoner_failed": outcome.reasoner_failed,
                "failset": failset,
                "wall_s": outcome.wall_s,
                "methods": sums,
                "report": files,
            })
        );
    } else {
        println!(
            "{} episodes run, {} resumed from {} in {:.1} s ({} threads, model {})",
            outcome.ran,
            outcome.resumed,
            args.out.join(srdrone_bench::RESULTS_FILE).display(),
            outcome.wall_s,
            suite.jobs,
            meta.model
        );
        for s in &sums {
            let cells: Vec<String> = srdrone_bench::paper::CATEGORIES
                .iter()
                .map(|c| match s.sr.get(*c) {
                    Some(r) if r.n > 0 => format!("{:>5.1}%", r.rate * 100.0),
                    _ => format!("{:>6}", "–"),
                })
                .collect();
            println!(
                "{:<42} {}  all {:>5.1}%",
                srdrone_bench::report::label(s.method, offline),
                cells.join(" "),
                s.overall.rate * 100.0
            );
        }
        for e in &outcome.errors {
            eprintln!("episode error: {e}");
        }
        if outcome.reasoner_failed > 0 {
            eprintln!(
                "{} episodes ended because the reasoner failed; they are kept in the store and \
                 run again by the next invocation with the same --out",
                outcome.reasoner_failed
            );
        }
        println!("report: {}", files.markdown.display());
    }
    Ok(if complete {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn build(
    args: &Args,
    reasoner: &dyn Reasoner,
    profiles: Option<&Path>,
) -> anyhow::Result<ExitCode> {
    let json_out = args.json;
    let train = match load_tasks(&args.train_dir, None, profiles) {
        Ok(t) if !t.is_empty() => t,
        Ok(_) => {
            return Ok(bad(
                format!("no training tasks in {}", args.train_dir.display()),
                json_out,
            ))
        }
        Err(e) => return Ok(bad(e.to_string(), json_out)),
    };
    let export = PathBuf::from(if args.experience == "none" {
        "data/bench/experience.jsonl"
    } else {
        args.experience.as_str()
    });
    let out = match srdrone_bench::build_experience(
        &train,
        reasoner,
        args.train_seed,
        &args.train_dir.join("plans"),
        &export,
    ) {
        Ok(o) => o,
        Err(e) => return Ok(bad(e.to_string(), json_out)),
    };
    if json_out {
        println!("{}", json!({"success": true, "train": out}));
    } else {
        println!(
            "{} training tasks, {} gold plans, {} experiences exported to {}",
            out.tasks,
            out.gold,
            out.experiences,
            out.export.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Progress bars on stderr: one per method and one for the whole run.
struct Bars {
    multi: indicatif::MultiProgress,
    total: indicatif::ProgressBar,
    per_method: Vec<(Method, indicatif::ProgressBar)>,
}

impl Bars {
    fn new(suite: &SuiteSpec, tasks: &[srdrone_bench::BenchTask], out: &Path) -> Bars {
        let style = indicatif::ProgressStyle::with_template(
            "{prefix:>42} [{bar:30}] {pos:>4}/{len:4} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> ");
        let multi =
            indicatif::MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::stderr());
        // Episodes already in the store (resumed) start the bars.
        let stored =
            srdrone_bench::read_store(&out.join(srdrone_bench::RESULTS_FILE)).unwrap_or_default();
        let seeds = suite.seed0..suite.seed0 + suite.trials as u64;
        let per_task = tasks.len() as u64 * suite.trials as u64;
        let mut per_method = Vec::new();
        let mut done_all = 0;
        for &m in &suite.methods {
            let done = stored
                .iter()
                .filter(|r| r.method == m && r.stop != srdrone_bench::REASONER_ERROR)
                .filter(|r| seeds.contains(&r.seed) && tasks.iter().any(|t| t.task.id == r.task))
                .count() as u64;
            done_all += done;
            let b = multi.add(indicatif::ProgressBar::new(per_task));
            b.set_style(style.clone());
            b.set_prefix(m.title());
            b.set_position(done.min(per_task));
            per_method.push((m, b));
        }
        let total = multi.add(indicatif::ProgressBar::new(
            per_task * suite.methods.len() as u64,
        ));
        total.set_style(style);
        total.set_prefix("all episodes");
        total.set_position(done_all);
        Bars {
            multi,
            total,
            per_method,
        }
    }

    fn step(&self, _done: usize, _total: usize, r: &srdrone_bench::EpisodeResult) {
        if let Some((_, b)) = self.per_method.iter().find(|(m, _)| *m == r.method) {
            b.inc(1);
            b.set_message(format!(
                "{} s{} {}",
                r.task,
                r.seed,
                if r.first_success().is_some() {
                    "ok"
                } else {
                    "fail"
                }
            ));
        }
        self.total.inc(1);
    }

    fn finish(&self) {
        for (_, b) in &self.per_method {
            b.finish();
        }
        self.total.finish();
        let _ = self.multi.clear();
    }
}
