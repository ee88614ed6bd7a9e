//! Running a suite: episodes in parallel threads, a bounded number of
//! reasoner calls in flight, results appended to a JSON-lines store so that
//! an interrupted run resumes where it stopped.

use std::collections::HashSet;
use std::fs::OpenOptions;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Instant;

use srdrone_reason::{
    AnalyzeRequest, Answered, CompleteRequest, Completion, Flaws, JudgeRequest, Modification,
    ModifyRequest, PlanReply, PlanRequest, Reasoner, ReasonerError, ReasonerInfo, Verdict,
};

use crate::episode::{episode_key, run_episode, BenchTask, EpisodeEnv, EpisodeResult};
use crate::error::BenchError;
use crate::method::Method;

/// The `stop` of an episode that the reasoner's failure ended.
pub const REASONER_ERROR: &str = "reasoner_error";

/// File name of the results store inside the output directory.
pub const RESULTS_FILE: &str = "results.jsonl";

/// A reasoner wrapper allowing at most `limit` calls at once (the LLM
/// concurrency bound; episodes themselves run on more threads).
pub struct Bounded<'a> {
    inner: &'a dyn Reasoner,
    limit: usize,
    busy: Mutex<usize>,
    freed: Condvar,
}

impl<'a> Bounded<'a> {
    /// Wraps `inner` with at most `limit` (≥ 1) calls in flight.
    pub fn new(inner: &'a dyn Reasoner, limit: usize) -> Self {
        Bounded {
            inner,
            limit: limit.max(1),
            busy: Mutex::new(0),
            freed: Condvar::new(),
        }
    }

    fn with<T>(&self, f: impl FnOnce() -> T) -> T {
        {
            let mut n = self.busy.lock().unwrap_or_else(|p| p.into_inner());
            while *n >= self.limit {
                n = self.freed.wait(n).unwrap_or_else(|p| p.into_inner());
            }
            *n += 1;
        }
        let out = f();
        let mut n = self.busy.lock().unwrap_or_else(|p| p.into_inner());
        *n -= 1;
        self.freed.notify_one();
        out
    }
}

impl Reasoner for Bounded<'_> {
    fn info(&self) -> ReasonerInfo {
        self.inner.info()
    }
    fn plan(&self, req: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
        self.with(|| self.inner.plan(req))
    }
    fn judge(&self, req: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
        self.with(|| self.inner.judge(req))
    }
    fn analyze(&self, req: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
        self.with(|| self.inner.analyze(req))
    }
    fn modify(&self, req: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
        self.with(|| self.inner.modify(req))
    }
    fn complete(&self, req: &CompleteRequest) -> Result<Answered<Completion>, ReasonerError> {
        self.with(|| self.inner.complete(req))
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct SuiteSpec {
    /// Methods, in report order.
    pub methods: Vec<Method>,
    /// Seeds (trials) per task: `seed0 .. seed0 + trials`.
    pub trials: u32,
    /// First seed.
    pub seed0: u64,
    /// Refinements after the first flight (paper: 5).
    pub max_refinements: u32,
    /// k of the kNN retrieval.
    pub k: usize,
    /// Worker threads for episodes.
    pub jobs: usize,
    /// Reasoner calls in flight at most.
    pub llm_concurrency: usize,
    /// The training pool with gold flat plans (LLM-Planner's kNN examples;
    /// `data/bench/train_pool.jsonl`).
    pub pool: Vec<crate::flat::PoolEntry>,
}

impl Default for SuiteSpec {
    fn default() -> Self {
        SuiteSpec {
            methods: Method::ALL.to_vec(),
            trials: 10,
            seed0: 0,
            max_refinements: 5,
            k: 3,
            jobs: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(2),
            llm_concurrency: 4,
            pool: Vec::new(),
        }
    }
}

/// What a suite run did.
#[derive(Debug, Clone)]
pub struct SuiteOutcome {
    /// Every result in the store (old and new), in store order.
    pub results: Vec<EpisodeResult>,
    /// Episodes run now.
    pub ran: usize,
    /// Episodes skipped because the store had them (resume).
    pub resumed: usize,
    /// Episodes that hit a setup error (not stored; rerun continues).
    pub errors: Vec<String>,
    /// Episodes (in the store) that ended because the reasoner failed
    /// (provider down, …): kept, and run again by the next invocation.
    pub reasoner_failed: usize,
    /// Wall time of this invocation, s.
    pub wall_s: f64,
}

/// Reads every result of a store (missing file: none). A torn last line
/// (an interrupted write) is ignored; any other bad line is an error.
pub fn read_store(path: &Path) -> Result<Vec<EpisodeResult>, BenchError> {
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(BenchError::io(path, e)),
    };
    let lines: Vec<String> = std::io::BufReader::new(f)
        .lines()
        .collect::<Result<_, _>>()
        .map_err(|e| BenchError::io(path, e))?;
    let n = lines.len();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<EpisodeResult>(line) {
            Ok(r) => out.push(r),
            Err(_) if i + 1 == n => {} // torn tail of an interrupted run
            Err(e) => {
                return Err(BenchError::Store {
                    path: path.to_path_buf(),
                    line: i + 1,
                    message: e.to_string(),
                })
            }
        }
    }
    Ok(out)
}

/// Runs every (method, task, seed) episode not yet in `out/results.jsonl`,
/// appending each result as it finishes. Episodes stored with
/// `stop = reasoner_error` (the provider failed mid-run) are run again. `progress` is called after each
/// episode with (done, total, result).
pub fn run_suite(
    spec: &SuiteSpec,
    tasks: &[BenchTask],
    reasoner: &dyn Reasoner,
    experience_jsonl: Option<&[u8]>,
    out: &Path,
    progress: &(dyn Fn(usize, usize, &EpisodeResult) + Sync),
) -> Result<SuiteOutcome, BenchError> {
    let t0 = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| BenchError::io(out, e))?;
    let store: PathBuf = out.join(RESULTS_FILE);
    let mut existing = read_store(&store)?;
    // Episodes a failing provider ended are run again: drop them (they are
    // replaced by the rerun's results).
    existing.retain(|r| r.stop != REASONER_ERROR);
    // Rewrite the store without a torn tail before appending.
    if store.exists() {
        let mut text = String::new();
        for r in &existing {
            text.push_str(&serde_json::to_string(r).unwrap_or_default());
            text.push('\n');
        }
        std::fs::write(&store, text).map_err(|e| BenchError::io(&store, e))?;
    }
    let done: HashSet<String> = existing.iter().map(|r| r.key()).collect();
    let mut todo: Vec<(Method, usize, u64)> = Vec::new();
    let mut resumed = 0;
    for &m in &spec.methods {
        for (ti, t) in tasks.iter().enumerate() {
            for s in 0..spec.trials as u64 {
                let seed = spec.seed0 + s;
                if done.contains(&episode_key(m, &t.task.id, seed)) {
                    resumed += 1;
                } else {
                    todo.push((m, ti, seed));
                }
            }
        }
    }
    let total = todo.len();
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&store)
        .map_err(|e| BenchError::io(&store, e))?;
    let file = Mutex::new(file);
    let bounded = Bounded::new(reasoner, spec.llm_concurrency);
    let env = EpisodeEnv {
        reasoner: &bounded,
        experience_jsonl,
        max_refinements: spec.max_refinements,
        k: spec.k,
        pool: &spec.pool,
    };
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let fresh: Mutex<Vec<EpisodeResult>> = Mutex::new(Vec::new());
    let errors: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let io_error: Mutex<Option<BenchError>> = Mutex::new(None);
    let jobs = spec.jobs.clamp(1, total.max(1));
    std::thread::scope(|sc| {
        for _ in 0..jobs {
            sc.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&(m, ti, seed)) = todo.get(i) else {
                    break;
                };
                if io_error.lock().map(|e| e.is_some()).unwrap_or(true) {
                    break;
                }
                match run_episode(m, &tasks[ti], seed, &env) {
                    Ok(r) => {
                        let line = serde_json::to_string(&r).unwrap_or_default();
                        {
                            let mut f = file.lock().unwrap_or_else(|p| p.into_inner());
                            if let Err(e) = writeln!(f, "{line}").and_then(|_| f.flush()) {
                                *io_error.lock().unwrap_or_else(|p| p.into_inner()) =
                                    Some(BenchError::io(&store, e));
                            }
                        }
                        let n = finished.fetch_add(1, Ordering::SeqCst) + 1;
                        progress(n, total, &r);
                        fresh.lock().unwrap_or_else(|p| p.into_inner()).push(r);
                    }
                    Err(e) => errors
                        .lock()
                        .unwrap_or_else(|p| p.into_inner())
                        .push(format!("{}: {e}", episode_key(m, &tasks[ti].task.id, seed))),
                }
            });
        }
    });
    if let Some(e) = io_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let fresh = fresh.into_inner().unwrap_or_else(|p| p.into_inner());
    let ran = fresh.len();
    existing.extend(fresh);
    let reasoner_failed = existing.iter().filter(|r| r.stop == REASONER_ERROR).count();
    Ok(SuiteOutcome {
        results: existing,
        ran,
        resumed,
        reasoner_failed,
        errors: errors.into_inner().unwrap_or_else(|p| p.into_inner()),
        wall_s: t0.elapsed().as_secs_f64(),
    })
}
