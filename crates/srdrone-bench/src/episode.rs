//! One episode: one method on one task with one seed.

use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use srdrone_bt::manifest::Manifest;
use srdrone_drone::{ExecOptions, Profile};
use srdrone_msg::{ActionStatus, FlightLog, Task};
use srdrone_reason::{Layer, Reasoner, RetrievedExperience, UsageTotals};
use srdrone_refine::experience::TaskUnit;
use srdrone_refine::{
    run_loop, ExperienceBase, FlightExecutor, LoopConfig, LoopContext, Mission, RunReport,
};

use crate::error::BenchError;
use crate::method::{Driver, Method};

/// A test or training task, ready to fly.
#[derive(Debug, Clone)]
pub struct BenchTask {
    /// The task file's contents.
    pub task: Task,
    /// The mission the planner sees (instruction, briefing text, manifest).
    pub mission: Mission,
    /// The resolved hardware profile.
    pub profile: Profile,
}

impl BenchTask {
    /// Builds the mission for `task`, resolving its profile (in
    /// `profiles_dir` when given, else the compiled-in profiles).
    pub fn new(task: Task, profiles_dir: Option<&Path>) -> Result<BenchTask, BenchError> {
        let profile = Profile::resolve(&task.profile, profiles_dir).map_err(|source| {
            BenchError::Profile {
                task: task.id.clone(),
                source,
            }
        })?;
        let manifest: Manifest = srdrone_drone::profile_manifest(&profile);
        let mut kinds: Vec<&str> = task
            .briefing
            .objects
            .iter()
            .map(|o| o.shape.class_name())
            .collect();
        kinds.sort();
        kinds.dedup();
        let mission = Mission {
            task_id: Some(task.id.clone()),
            instruction: task.instruction.clone(),
            briefing: srdrone_drone_briefing(&task),
            scene_kind: kinds.join(","),
            profile: task.profile.clone(),
            manifest,
        };
        Ok(BenchTask {
            task,
            mission,
            profile,
        })
    }

    /// Category name as in the paper.
    pub fn category(&self) -> &'static str {
        self.task.category.title()
    }
}

/// The briefing text every method sees (the task file's prose).
fn srdrone_drone_briefing(task: &Task) -> String {
    task.briefing.text.trim().to_string()
}

/// Loads the tasks of `dir` (`*.toml`), keeping only `ids` when given
/// (case-insensitive ids, e.g. `T03`).
pub fn load_tasks(
    dir: &Path,
    ids: Option<&[String]>,
    profiles_dir: Option<&Path>,
) -> Result<Vec<BenchTask>, BenchError> {
    let all = srdrone_eval::load_tasks_dir(dir)?;
    let mut picked = Vec::new();
    match ids {
        None => picked = all,
        Some(ids) => {
            for id in ids {
                match all.iter().find(|t| t.id.eq_ignore_ascii_case(id.trim())) {
                    Some(t) => picked.push(t.clone()),
                    None => {
                        return Err(BenchError::UnknownTask {
                            given: id.clone(),
                            valid: all.iter().map(|t| t.id.clone()).collect(),
                        })
                    }
                }
            }
        }
    }
    picked
        .into_iter()
        .map(|t| BenchTask::new(t, profiles_dir))
        .collect()
}

/// Flies plans of one task with one seed on the simulator (the same world
/// for every iteration of an episode).
pub struct SimExecutor<'a> {
    task: &'a BenchTask,
    opts: ExecOptions,
    /// Flights done (plans that reached the simulator).
    pub flights: u32,
}

/// The executor options of every benchmark flight of `task` with world
/// `seed` (behaviour trees, MiniSpec programs and continued flights alike).
pub fn exec_options(task: &BenchTask, seed: u64) -> ExecOptions {
    ExecOptions {
        seed,
        profile: Some(task.profile.clone()),
        record_transitions: false,
        ..ExecOptions::default()
    }
}

impl<'a> SimExecutor<'a> {
    /// An executor for `task` with world seed `seed`.
    pub fn new(task: &'a BenchTask, seed: u64) -> Self {
        SimExecutor {
            task,
            opts: exec_options(task, seed),
            flights: 0,
        }
    }
}

impl FlightExecutor for SimExecutor<'_> {
    fn fly(&mut self, plan_xml: &str, _iteration: u32) -> Result<FlightLog, String> {
        self.flights += 1;
        srdrone_drone::fly(&self.task.task, plan_xml, &self.opts).map_err(|e| e.to_string())
    }
}

/// Flies `plan_xml` for `task` with `seed` (the same executor as episodes;
/// used to re-create flight logs for pictures).
pub fn fly_plan(task: &BenchTask, seed: u64, plan_xml: &str) -> Result<FlightLog, String> {
    SimExecutor::new(task, seed).fly(plan_xml, 0)
}

/// One flight of an episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightSummary {
    /// 0 for the first plan, then one per refinement / re-plan.
    pub iteration: u32,
    /// Ground truth: the task oracle passed.
    pub oracle_success: bool,
    /// The oracle's reason.
    pub oracle_reason: String,
    /// The method's own judgement (`None` for methods that do not judge).
    pub judged_success: Option<bool>,
    /// The method's explanation (evaluator verdict or failure signal).
    pub explanation: String,
    /// Simulated flight time, s.
    pub flight_s: f64,
}

/// The result of one episode: one line of the results store.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeResult {
    /// Method name.
    pub method: Method,
    /// Task id.
    pub task: String,
    /// Category (paper's name).
    pub category: String,
    /// World seed.
    pub seed: u64,
    /// Reasoner label.
    pub reasoner: String,
    /// True when the reasoner is the offline one (baselines are then
    /// "offline adaptations").
    pub offline: bool,
    /// Flights in order.
    pub flights: Vec<FlightSummary>,
    /// Why the episode stopped.
    pub stop: String,
    /// Stop details (errors).
    pub stop_detail: String,
    /// Plans or edit sets rejected by validation (invalid plans).
    pub invalid_plans: u32,
    /// True when no plan ever flew because none was valid.
    pub no_valid_plan: bool,
    /// Reasoner usage.
    pub usage: UsageTotals,
    /// Wall time of the episode, ms.
    pub wall_ms: f64,
    /// The last plan flown (canonical XML), to re-fly for pictures.
    pub last_plan: String,
    /// The evaluator's evidence of the last flight (T_sem for `srdrone`),
    /// kept for failure examples (at most 6 000 characters).
    pub last_evidence: String,
    /// ChatFly: the MiniSpec program flown (empty for other methods).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub program: String,
    /// LLM-Planner(-HLP): the plans flown one after another in the
    /// episode's one continued flight (re-plans continue from the current
    /// state), in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<String>,
}

impl EpisodeResult {
    /// Store key: `method/task/seed`.
    pub fn key(&self) -> String {
        episode_key(self.method, &self.task, self.seed)
    }
    /// First flight (0-based iteration) that passed the oracle.
    pub fn first_success(&self) -> Option<u32> {
        self.flights
            .iter()
            .find(|f| f.oracle_success)
            .map(|f| f.iteration)
    }
    /// Success within `k` flights (the paper's SR counts an episode once, at
    /// the first iteration it succeeds).
    pub fn success_within(&self, k: u32) -> bool {
        self.first_success().is_some_and(|i| i < k)
    }
    /// Whether the flight the method delivered (its last) passed.
    pub fn delivered_success(&self) -> bool {
        self.flights.last().is_some_and(|f| f.oracle_success)
    }
}

/// The store key of an episode.
pub fn episode_key(method: Method, task: &str, seed: u64) -> String {
    format!("{method}/{task}/{seed}")
}

/// What episodes share.
pub struct EpisodeEnv<'a> {
    /// The reasoner (bounded in concurrency by the caller).
    pub reasoner: &'a dyn Reasoner,
    /// The frozen experience base export (JSON lines), if any.
    pub experience_jsonl: Option<&'a [u8]>,
    /// Refinements after the first flight (paper: 5).
    pub max_refinements: u32,
    /// Experiences retrieved (k of kNN).
    pub k: usize,
    /// The training pool with gold flat plans (LLM-Planner's examples).
    pub pool: &'a [crate::flat::PoolEntry],
}

const EVIDENCE_KEEP: usize = 6000;

fn truncate(s: &str, n: usize) -> String {
    if s.len() <= n {
        return s.to_string();
    }
    let mut end = n;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}\n… ({} more bytes)", &s[..end], s.len() - end)
}

/// The frozen base for one episode (an in-memory copy: episodes never see
/// each other's experiences, and the shipped file never changes).
fn frozen_base(jsonl: Option<&[u8]>) -> Result<Option<ExperienceBase>, BenchError> {
    let Some(bytes) = jsonl else { return Ok(None) };
    let mut db = ExperienceBase::open_in_memory()?;
    db.import_jsonl(std::io::BufReader::new(bytes))?;
    Ok(Some(db))
}

/// Runs one episode. Reasoner failures end the episode (kept as a result
/// with `stop = reasoner_error`); only setup failures are errors.
pub fn run_episode(
    method: Method,
    task: &BenchTask,
    seed: u64,
    env: &EpisodeEnv<'_>,
) -> Result<EpisodeResult, BenchError> {
    let t0 = Instant::now();
    let info = env.reasoner.info();
    let offline = info.kind == srdrone_reason::ReasonerKind::Offline;
    let oracle = |log: &FlightLog| srdrone_eval::oracle::check(&task.task, log);
    let mut exec = SimExecutor::new(task, seed);
    let mut result = EpisodeResult {
        method,
        task: task.task.id.clone(),
        category: task.category().to_string(),
        seed,
        reasoner: info.label.clone(),
        offline,
        flights: Vec::new(),
        stop: String::new(),
        stop_detail: String::new(),
        invalid_plans: 0,
        no_valid_plan: false,
        usage: UsageTotals::default(),
        wall_ms: 0.0,
        last_plan: String::new(),
        last_evidence: String::new(),
        program: String::new(),
        segments: Vec::new(),
    };
    let own_prompts = info.kind != srdrone_reason::ReasonerKind::Offline;
    if method == Method::Reflect && own_prompts {
        // REFLECT's own prompts: first plan from SRDrone's planner request.
        let mut calls = Vec::new();
        let xml = crate::baselines::typed_plan(&mut result, task, env, vec![], 2, &mut calls);
        match xml {
            Some(xml) => {
                crate::reflect::reflect_episode(&mut result, task, seed, env, &oracle, xml, calls)?
            }
            None => result.usage = UsageTotals::of(calls.iter()),
        }
        result.wall_ms = t0.elapsed().as_secs_f64() * 1e3;
        return Ok(result);
    }
    match method.driver() {
        Driver::Loop {
            evaluator,
            hierarchical,
            retrieve,
        } => {
            let mut db = if retrieve {
                frozen_base(env.experience_jsonl)?
            } else {
                None
            };
            let cfg = LoopConfig {
                max_refinements: env.max_refinements,
                evaluator,
                hierarchical,
                k_experiences: env.k,
                learn: false,
                retrieve,
                ..LoopConfig::default()
            };
            let run_id = episode_key(method, &task.task.id, seed);
            let report = run_loop(
                &run_id,
                seed,
                &task.mission,
                &cfg,
                LoopContext {
                    reasoner: env.reasoner,
                    executor: &mut exec,
                    oracle: Some(&oracle),
                    experience: db.as_mut(),
                    embedder: None,
                    on_iteration: None,
                },
            )?;
            fill_from_report(&mut result, &report);
        }
        Driver::MiniSpec => {
            crate::baselines::chatfly_episode(&mut result, task, seed, env, &oracle)?;
        }
        Driver::Static { retrieve } => {
            let exps = if retrieve {
                retrieve_examples(env, task)?
            } else {
                Vec::new()
            };
            crate::baselines::planner_episode(&mut result, task, seed, env, &oracle, exps, 0)?;
        }
        Driver::ReplanOnFailure => {
            let exps = retrieve_examples(env, task)?;
            crate::baselines::planner_episode(
                &mut result,
                task,
                seed,
                env,
                &oracle,
                exps,
                env.max_refinements,
            )?;
        }
    }
    result.wall_ms = t0.elapsed().as_secs_f64() * 1e3;
    Ok(result)
}

fn fill_from_report(result: &mut EpisodeResult, r: &RunReport) {
    result.flights = r
        .iterations
        .iter()
        .map(|it| FlightSummary {
            iteration: it.iteration,
            oracle_success: it.oracle.as_ref().is_some_and(|o| o.success),
            oracle_reason: it
                .oracle
                .as_ref()
                .map(|o| o.reason.clone())
                .unwrap_or_default(),
            judged_success: Some(it.verdict.success),
            explanation: it.verdict.explanation.clone(),
            flight_s: it.flight_s,
        })
        .collect();
    result.stop = serde_json::to_value(r.stop)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    result.stop_detail = r.stop_detail.clone();
    result.invalid_plans = r.invalid_plans;
    result.no_valid_plan = r.iterations.is_empty();
    result.usage = r.usage();
    if let Some(last) = r.iterations.last() {
        result.last_plan = last.plan_xml.clone();
        result.last_evidence = truncate(&last.evidence, EVIDENCE_KEEP);
    }
}

/// kNN examples from the frozen base (training tasks only).
fn retrieve_examples(
    env: &EpisodeEnv<'_>,
    task: &BenchTask,
) -> Result<Vec<RetrievedExperience>, BenchError> {
    let Some(mut db) = frozen_base(env.experience_jsonl)? else {
        return Ok(Vec::new());
    };
    let unit = TaskUnit {
        instruction: task.mission.instruction.clone(),
        scene_kind: task.mission.scene_kind.clone(),
        profile: task.mission.profile.clone(),
    };
    let (_, hits) = db.retrieve(&unit, None, env.k)?;
    Ok(hits
        .into_iter()
        .map(|h| RetrievedExperience {
            task: h.experience.data.unit.instruction.clone(),
            layer: Layer::parse(&h.experience.data.layer).unwrap_or(Layer::Action),
            operation: h.experience.data.operation.clone(),
            rationale: h.experience.data.rationale.clone(),
            snapshot: None,
            similarity: Some(h.score),
        })
        .collect())
}

/// An explicit failure signal of a flight (what LLM-Planner re-plans on):
/// a failed or halted action, a failed tree, a crash or the time limit.
pub fn explicit_failure(log: &FlightLog) -> Option<String> {
    if let Some(a) = log
        .actions
        .iter()
        .find(|a| a.status != ActionStatus::Success)
    {
        let why = a
            .failure
            .as_ref()
            .and_then(|f| serde_json::to_string(f).ok())
            .unwrap_or_else(|| "no reason given".into());
        let st = if a.status == ActionStatus::Failure {
            "failed"
        } else {
            "was halted"
        };
        return Some(format!(
            "action {} ({}) {st} at t={:.1}s: {why}",
            a.node_id,
            a.path,
            a.t_end_us as f64 / 1e6
        ));
    }
    match &log.end {
        Some(e) if e.crashed => Some(format!("the drone crashed: {}", e.reason)),
        Some(e) if e.tree_status != "SUCCESS" => Some(format!(
            "the plan ended with {} ({})",
            e.tree_status, e.reason
        )),
        Some(_) => None,
        None => Some("the flight log has no end record".into()),
    }
}

/// Re-flies the last flight of an episode the way its method flew it
/// (MiniSpec through the interpreter, continued plans in one session, a
/// tree through the executor), for pictures.
pub fn refly(task: &BenchTask, r: &EpisodeResult) -> Result<FlightLog, String> {
    if !r.program.is_empty() {
        let cat = crate::chatfly::Catalogue::from_manifest(&task.mission.manifest);
        return crate::chatfly::fly_program(&r.program, task, r.seed, &cat)
            .map(|f| f.log)
            .map_err(|e| e.to_string());
    }
    if r.segments.len() > 1 {
        let mut s = srdrone_drone::SkillSession::sim(
            &task.task,
            &exec_options(task, r.seed),
            &r.segments[0],
        )
        .map_err(|e| e.to_string())?;
        for x in &r.segments {
            if s.stopped().is_some() {
                break;
            }
            s.run_tree(x).map_err(|e| e.to_string())?;
        }
        return Ok(s.finish_with(srdrone_bt::NodeStatus::Success, "episode finished"));
    }
    if r.last_plan.is_empty() {
        return Err("no plan flew".into());
    }
    fly_plan(task, r.seed, &r.last_plan)
}
