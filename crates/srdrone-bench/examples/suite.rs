//! Runs the offline suite (or builds the frozen experience base) without
//! the whole CLI: the timed run documented in the README.
//!
//! ```text
//! cargo run --release -p srdrone-bench --example suite -- [--build | --build-pool] [--out DIR] [--trials N] [--jobs N]
//! ```

use std::path::{Path, PathBuf};

use srdrone_reason::{
    AnalyzeRequest, Answered, CompleteRequest, Completion, Flaws, JudgeRequest, Modification,
    ModifyRequest, PlanReply, PlanRequest, Reasoner, ReasonerError, ReasonerInfo, Verdict,
};
use std::time::Instant;

use srdrone_bench::{
    build_experience, build_pool, load_tasks, read_pool, run_suite, write_report, Method,
    ReportMeta, SuiteSpec,
};

/// A local stand-in for a provider: the offline reasoner behind a fixed
/// latency per call (to measure the harness's overhead on an LLM run).
struct Sleepy {
    inner: srdrone_offline::OfflineReasoner,
    latency: std::time::Duration,
    calls: std::sync::atomic::AtomicU64,
}

impl Sleepy {
    fn wait(&self) {
        self.calls.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        std::thread::sleep(self.latency);
    }
}

impl Reasoner for Sleepy {
    fn info(&self) -> ReasonerInfo {
        self.inner.info()
    }
    fn plan(&self, r: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
        self.wait();
        self.inner.plan(r)
    }
    fn judge(&self, r: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
        self.wait();
        self.inner.judge(r)
    }
    fn analyze(&self, r: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
        self.wait();
        self.inner.analyze(r)
    }
    fn modify(&self, r: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
        self.wait();
        self.inner.modify(r)
    }
    fn complete(&self, r: &CompleteRequest) -> Result<Answered<Completion>, ReasonerError> {
        self.wait();
        self.inner.complete(r)
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("bench-out");
    let mut trials = 10u32;
    let mut jobs = 2usize;
    let mut build = false;
    let mut build_pool_only = false;
    let mut paths = true;
    let mut latency_ms: Option<u64> = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().map(PathBuf::from).unwrap_or(out),
            "--trials" => trials = args.next().and_then(|s| s.parse().ok()).unwrap_or(trials),
            "--jobs" => jobs = args.next().and_then(|s| s.parse().ok()).unwrap_or(jobs),
            "--build" => build = true,
            "--build-pool" => build_pool_only = true,
            "--no-paths" => paths = false,
            "--latency-ms" => latency_ms = args.next().and_then(|s| s.parse().ok()),
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let profiles = root.join("profiles");
    let reasoner = srdrone_offline::OfflineReasoner::new();
    let export = root.join("data/bench/experience.jsonl");
    if build_pool_only {
        let train = load_tasks(&root.join("tasks/train"), None, Some(&profiles)).expect("train");
        let pool = build_pool(
            &train,
            1000,
            &root.join("tasks/train/plans"),
            &root.join("data/bench/train_pool.jsonl"),
        )
        .expect("pool");
        println!("{} training tasks with gold flat plans", pool.len());
        return;
    }
    if build {
        let train = load_tasks(&root.join("tasks/train"), None, Some(&profiles)).expect("train");
        let t = Instant::now();
        let o = build_experience(
            &train,
            &reasoner,
            1000,
            &root.join("tasks/train/plans"),
            &export,
        )
        .expect("build");
        println!(
            "{} training tasks, {} gold plans, {} experiences -> {} in {:.1} s",
            o.tasks,
            o.gold,
            o.experiences,
            o.export.display(),
            t.elapsed().as_secs_f64()
        );
        return;
    }
    let tasks = load_tasks(&root.join("tasks"), None, Some(&profiles)).expect("tasks");
    if let Some(ms) = latency_ms {
        // Harness overhead on top of a provider: one worker, one call in
        // flight, so the provider's share is exactly calls × latency.
        let sleepy = Sleepy {
            inner: srdrone_offline::OfflineReasoner::new(),
            latency: std::time::Duration::from_millis(ms),
            calls: Default::default(),
        };
        let spec = SuiteSpec {
            trials,
            jobs: 1,
            llm_concurrency: 1,
            pool: read_pool(&root.join("data/bench/train_pool.jsonl")).expect("pool"),
            ..SuiteSpec::default()
        };
        let exp = std::fs::read(&export).ok();
        let t = Instant::now();
        let o =
            run_suite(&spec, &tasks, &sleepy, exp.as_deref(), &out, &|_, _, _| {}).expect("suite");
        let wall = t.elapsed().as_secs_f64();
        let calls = sleepy.calls.load(std::sync::atomic::Ordering::SeqCst);
        let provider = calls as f64 * ms as f64 / 1e3;
        println!(
            "{} episodes, {calls} reasoner calls x {ms} ms = {provider:.2} s provider time; wall {wall:.2} s; harness overhead {:.2} % ({:.2} ms per call)",
            o.ran,
            (wall - provider) / provider * 100.0,
            (wall - provider) / calls.max(1) as f64 * 1e3
        );
        return;
    }
    let exp = std::fs::read(&export).ok();
    let pool = read_pool(&root.join("data/bench/train_pool.jsonl")).expect("pool");
    let spec = SuiteSpec {
        trials,
        jobs,
        pool,
        ..SuiteSpec::default()
    };
    let t = Instant::now();
    let o = run_suite(
        &spec,
        &tasks,
        &reasoner,
        exp.as_deref(),
        &out,
        &|_, _, _| {},
    )
    .expect("suite");
    let suite_s = t.elapsed().as_secs_f64();
    let meta = ReportMeta {
        model: srdrone_offline::MODEL_NAME.into(),
        offline: true,
        seeds: (0..trials as u64).collect(),
        methods: Method::ALL.to_vec(),
        tasks: tasks.iter().map(|t| t.task.id.clone()).collect(),
        max_refinements: spec.max_refinements,
        commit: None,
        recording: None,
        experience: exp.as_ref().map(|_| export.clone()),
        command: std::env::args().collect::<Vec<_>>().join(" "),
        wall_s: suite_s,
        jobs,
    };
    let files = write_report(&out, &o.results, &tasks, &meta, None, paths).expect("report");
    println!(
        "{} episodes run ({} resumed) in {suite_s:.1} s on {jobs} threads; report {}",
        o.ran,
        o.resumed,
        files.markdown.display()
    );
    for s in srdrone_bench::report::summaries(&o.results, &meta) {
        let cells: Vec<String> =
            s.sr.values()
                .map(|r| format!("{:.1}", r.rate * 100.0))
                .collect();
        println!(
            "{:<45} {:?} all {:.1}",
            srdrone_bench::report::label(s.method, true),
            cells,
            s.overall.rate * 100.0
        );
    }
    for e in &o.errors {
        eprintln!("error: {e}");
    }
}
