//! The loop's own overhead per iteration, excluding the reasoner's time and
//! the flights: task T01 started from a flawed plan (right instead of left,
//! `tasks/plans/t01-flaw-wrong-direction.xml`), the offline reasoner, the
//! simulator executor and a SQLite experience base in a temporary
//! directory. Each sample runs the whole loop (fly → CMSR → judge →
//! analyse → modify → validate → store → fly again) and reports
//! (wall time − time inside the reasoner − time inside the simulator) /
//! iterations. Target: ≤ 50 ms per iteration.
//!
//! `cargo bench -p srdrone-refine --bench loop`

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_msg::{FlightLog, Task};
use srdrone_offline::OfflineReasoner;
use srdrone_reason::{
    AnalyzeRequest, Answered, Flaws, JudgeRequest, Modification, ModifyRequest, PlanReply,
    PlanRequest, Reasoner, ReasonerError, ReasonerInfo, Verdict,
};
use srdrone_refine::{run_loop, ExperienceBase, FlightExecutor, LoopConfig, LoopContext, Mission};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Counts the nanoseconds spent inside the wrapped reasoner.
struct Timed {
    inner: OfflineReasoner,
    nanos: AtomicU64,
}

impl Timed {
    fn time<T>(&self, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let v = f();
        self.nanos
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        v
    }
}

impl Reasoner for Timed {
    fn info(&self) -> ReasonerInfo {
        self.inner.info()
    }
    fn plan(&self, r: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
        self.time(|| self.inner.plan(r))
    }
    fn judge(&self, r: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
        self.time(|| self.inner.judge(r))
    }
    fn analyze(&self, r: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
        self.time(|| self.inner.analyze(r))
    }
    fn modify(&self, r: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
        self.time(|| self.inner.modify(r))
    }
}

/// The simulator, timed.
struct Sim {
    task: Task,
    opts: srdrone_drone::ExecOptions,
    nanos: u64,
}

impl FlightExecutor for Sim {
    fn fly(&mut self, plan_xml: &str, _iteration: u32) -> Result<FlightLog, String> {
        let t = Instant::now();
        let r = srdrone_drone::fly(&self.task, plan_xml, &self.opts).map_err(|e| e.to_string());
        self.nanos += t.elapsed().as_nanos() as u64;
        r
    }
}

fn mission(task: &Task, profile: &srdrone_drone::Profile) -> Mission {
    Mission {
        task_id: Some(task.id.clone()),
        instruction: task.instruction.clone(),
        briefing: task.briefing.text.trim().to_string(),
        scene_kind: String::new(),
        profile: task.profile.clone(),
        manifest: srdrone_drone::profile_manifest(profile),
    }
}

fn loop_overhead(c: &mut Criterion) {
    let task = srdrone_eval::load_task(root().join("tasks/t01-forward-then-left.toml")).unwrap();
    let plan =
        std::fs::read_to_string(root().join("tasks/plans/t01-flaw-wrong-direction.xml")).unwrap();
    let profile =
        srdrone_drone::Profile::resolve(&task.profile, Some(&root().join("profiles"))).unwrap();
    let m = mission(&task, &profile);
    let dir = tempfile::tempdir().unwrap();
    let mut db = ExperienceBase::open(&dir.path().join("experience.sqlite")).unwrap();
    let cfg = LoopConfig {
        initial_plan: Some(plan),
        ..LoopConfig::default()
    };
    let oracle = |log: &FlightLog| srdrone_eval::oracle::check(&task, log);
    let mut run = 0u64;
    let mut once = |db: &mut ExperienceBase| -> (Duration, usize, bool) {
        run += 1;
        let reasoner = Timed {
            inner: OfflineReasoner::new(),
            nanos: AtomicU64::new(0),
        };
        let mut sim = Sim {
            task: task.clone(),
            opts: srdrone_drone::ExecOptions {
                seed: 1,
                profile: Some(profile.clone()),
                ..Default::default()
            },
            nanos: 0,
        };
        let t = Instant::now();
        let report = run_loop(
            &format!("bench-{run}"),
            1,
            &m,
            &cfg,
            LoopContext {
                reasoner: &reasoner,
                executor: &mut sim,
                oracle: Some(&oracle),
                experience: Some(db),
                embedder: None,
                on_iteration: None,
            },
        )
        .unwrap();
        let wall = t.elapsed().as_nanos() as u64;
        let own = wall
            .saturating_sub(reasoner.nanos.load(Ordering::Relaxed))
            .saturating_sub(sim.nanos);
        let n = report.iterations.len().max(1);
        (Duration::from_nanos(own / n as u64), n, report.success())
    };
    let (_, n, ok) = once(&mut db);
    assert!(
        n >= 2 && ok,
        "the bench run refines once and succeeds ({n} flights, success {ok})"
    );
    let mut g = c.benchmark_group("loop");
    g.sample_size(20);
    g.measurement_time(Duration::from_secs(3));
    g.bench_function("overhead_per_iteration_t01_flawed_sqlite", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                total += once(&mut db).0;
            }
            total
        })
    });
    g.finish();
}

criterion_group!(benches, loop_overhead);
criterion_main!(benches);
