//! The self-refinement loop (the paper's pipeline, one typed value between
//! stages):
//!
//! retrieve → plan → validate (repair) → fly → capture (Π) → CMSR → judge →
//! if failed: analyze (α/λ/Π) → modify (⟨layer, OPERATION, RATIONALE⟩ +
//! edits in the strategy space) → apply → fly again, at most
//! [`LoopConfig::max_refinements`] times. Every iteration is stored.
//!
//! The loop never sees the task oracle's ground truth: it stops when the
//! *evaluator* judges the flight a success. The oracle, when given, is only
//! recorded beside each iteration so that SR can be computed honestly.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use srdrone_bt::document::Document;
use srdrone_bt::manifest::Manifest;
use srdrone_bt::{diff, edit, write};
use srdrone_eval::evaluator::{self, Evaluation};
use srdrone_eval::{OracleVerdict, Trace};
use srdrone_msg::{ActionStatus, FlightLog};
use srdrone_reason::{
    modify_with_repair, plan_with_repair, AnalyzeRequest, CallRecord, Diagnosis, EvaluatorKind,
    Flaws, Layer, Modification, ModifyRequest, PlanRequest, Reasoner, RetrievedExperience,
    StrategySpace, UsageTotals, ValidationIssue, Verdict,
};

use crate::experience::{
    ExperienceBase, ExperienceError, IterationRow, NewExperience, RetrievalMode, RunRow, TaskUnit,
};
use crate::validators::{apply_modification, check_plan};

/// What the loop is asked to do.
#[derive(Debug, Clone)]
pub struct Mission {
    /// Task id, when the mission is a benchmark task.
    pub task_id: Option<String>,
    /// The natural-language instruction.
    pub instruction: String,
    /// What the planner may know about the scene, as text.
    pub briefing: String,
    /// A short scene description for grouping experiences (`frame,no_fly_zone`).
    pub scene_kind: String,
    /// Hardware profile name.
    pub profile: String,
    /// The profile's manifest (action space 𝒜, built-ins included).
    pub manifest: Manifest,
}

/// Loop settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LoopConfig {
    /// Refinements after the first flight (default 5, as the paper).
    pub max_refinements: u32,
    /// Which evaluator judges flights.
    pub evaluator: EvaluatorKind,
    /// Hierarchical analysis before modification (false: the ablation
    /// "w/o hierarchical modification", modify from the explanation only).
    pub hierarchical: bool,
    /// Experiences retrieved for planning and modification.
    pub k_experiences: usize,
    /// Repairs after an invalid plan or edit set (default 2).
    pub max_repairs: u32,
    /// Store new experiences in the base.
    pub learn: bool,
    /// Retrieve experiences from the base.
    pub retrieve: bool,
    /// Start from this plan (BehaviorTree.CPP v4 XML) instead of asking
    /// the reasoner to plan: "refine my existing plan". It is validated
    /// against the mission's manifest like a planned tree; an invalid one
    /// ends the run with [`StopReason::NoValidPlan`] and the issues.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_plan: Option<String>,
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            max_refinements: 5,
            evaluator: EvaluatorKind::Continuous,
            hierarchical: true,
            k_experiences: 3,
            max_repairs: srdrone_reason::MAX_REPAIRS,
            learn: true,
            retrieve: true,
            initial_plan: None,
        }
    }
}

/// Flies a plan: the simulator, or any vehicle.
pub trait FlightExecutor {
    /// Flies `plan_xml` (already validated) for iteration `iteration`.
    fn fly(&mut self, plan_xml: &str, iteration: u32) -> Result<FlightLog, String>;
}

/// Checks a flight against ground truth (benchmark only; never shown to the
/// loop's reasoner).
pub trait GroundTruth {
    /// The oracle's verdict.
    fn check(&self, log: &FlightLog) -> OracleVerdict;
}

impl<F: Fn(&FlightLog) -> OracleVerdict> GroundTruth for F {
    fn check(&self, log: &FlightLog) -> OracleVerdict {
        self(log)
    }
}

/// Embeds retrieval text (the experience base's kNN).
pub trait TextEmbedder {
    /// Model id stored beside the vectors.
    fn model_id(&self) -> String;
    /// One embedding.
    fn embed(&self, text: &str) -> Result<Vec<f32>, String>;
}

/// One iteration of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IterationReport {
    /// 0 for the first plan, then 1, 2, … per refinement.
    pub iteration: u32,
    /// The plan flown (canonical XML).
    pub plan_xml: String,
    /// Structural diff from the previous plan (empty for iteration 0).
    pub diff: Vec<String>,
    /// The numbered T_sem (or the evaluator's evidence for ablations).
    pub evidence: String,
    /// Tokens of the evidence.
    pub evidence_tokens: usize,
    /// The evaluator's verdict.
    pub verdict: Verdict,
    /// Ground truth, when the loop was given an oracle.
    pub oracle: Option<OracleVerdict>,
    /// Flaws from the hierarchical analysis (when the run went on).
    pub flaws: Option<Flaws>,
    /// The modification that produced the next plan (when the run went on).
    pub modification: Option<Modification>,
    /// Ids of the experiences stored from this iteration.
    pub experience_ids: Vec<i64>,
    /// Plans or edit sets rejected by validation on the way (repair loop).
    pub rejected: Vec<Vec<ValidationIssue>>,
    /// Simulated flight time, s.
    pub flight_s: f64,
    /// The flight log (kept in memory; `srdrone run` writes it to disk).
    #[serde(skip)]
    pub log: Option<FlightLog>,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The evaluator judged the last flight a success.
    JudgedSuccess,
    /// The refinement budget was used up.
    Budget,
    /// The reasoner gave no valid plan.
    NoValidPlan,
    /// The reasoner gave no valid modification.
    NoValidModification,
    /// The reasoner failed (network, provider) — what was done is kept.
    ReasonerError,
    /// The flight could not be run.
    FlightError,
}

/// A whole run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunReport {
    /// Run id.
    pub run_id: String,
    /// Task id.
    pub task_id: Option<String>,
    /// Instruction.
    pub instruction: String,
    /// Reasoner label (e.g. `offline (rule-based)`).
    pub reasoner: String,
    /// Iterations in order.
    pub iterations: Vec<IterationReport>,
    /// Why the run stopped.
    pub stop: StopReason,
    /// Details of the stop (an error message, …).
    pub stop_detail: String,
    /// How retrieval was scored (when experiences were retrieved).
    pub retrieval: Option<RetrievalMode>,
    /// Experiences retrieved for the first plan.
    pub retrieved: Vec<RetrievedExperience>,
    /// Every reasoner call.
    pub calls: Vec<CallRecord>,
    /// Loop overhead excluding the reasoner's own time and flights, ms.
    pub overhead_ms: f64,
    /// Invalid plans produced (rejected attempts) over the run.
    pub invalid_plans: u32,
    /// The first plan was given by the caller ([`LoopConfig::initial_plan`]),
    /// not planned by the reasoner.
    #[serde(default)]
    pub from_given_plan: bool,
}

impl RunReport {
    /// The oracle verdict of the flight the run delivered (its last), if known.
    pub fn final_oracle(&self) -> Option<&OracleVerdict> {
        self.iterations.last().and_then(|i| i.oracle.as_ref())
    }
    /// Ground-truth success of the delivered (last) flight.
    pub fn success(&self) -> bool {
        self.final_oracle().map(|o| o.success).unwrap_or(false)
    }
    /// The first iteration whose flight passed the oracle, if any.
    pub fn first_oracle_success(&self) -> Option<u32> {
        self.iterations
            .iter()
            .find(|i| i.oracle.as_ref().is_some_and(|o| o.success))
            .map(|i| i.iteration)
    }
    /// Totals of all reasoner calls.
    pub fn usage(&self) -> UsageTotals {
        UsageTotals::of(self.calls.iter())
    }
}

/// Errors that end a run before it produced anything.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoopError {
    /// The experience base failed.
    #[error(transparent)]
    Experience(#[from] ExperienceError),
}

/// Everything the loop uses.
pub struct LoopContext<'a> {
    /// The reasoner for every role.
    pub reasoner: &'a dyn Reasoner,
    /// Flies plans.
    pub executor: &'a mut dyn FlightExecutor,
    /// Ground truth (benchmark), if any.
    pub oracle: Option<&'a dyn GroundTruth>,
    /// The experience base, if any.
    pub experience: Option<&'a mut ExperienceBase>,
    /// The embedding model for retrieval, if provisioned.
    pub embedder: Option<&'a dyn TextEmbedder>,
    /// Called after each iteration (progress printing).
    pub on_iteration: Option<&'a mut dyn FnMut(&IterationReport)>,
}

/// Runs the loop for `mission` with id `run_id`.
pub fn run_loop(
    run_id: &str,
    seed: u64,
    mission: &Mission,
    cfg: &LoopConfig,
    mut ctx: LoopContext<'_>,
) -> Result<RunReport, LoopError> {
    let t_all = Instant::now();
    let mut reasoner_ms = 0.0f64;
    let mut flight_ms = 0.0f64;
    let unit = TaskUnit {
        instruction: mission.instruction.clone(),
        scene_kind: mission.scene_kind.clone(),
        profile: mission.profile.clone(),
    };
    // Time inside the reasoner only (not the evidence building or the
    // validators around its calls): the loop's own overhead is the rest.
    let timed = Timed {
        inner: ctx.reasoner,
        nanos: AtomicU64::new(0),
    };
    let label = ctx.reasoner.info().label;
    let mut report = RunReport {
        run_id: run_id.to_string(),
        task_id: mission.task_id.clone(),
        instruction: mission.instruction.clone(),
        reasoner: label.clone(),
        iterations: Vec::new(),
        stop: StopReason::Budget,
        stop_detail: String::new(),
        retrieval: None,
        retrieved: Vec::new(),
        calls: Vec::new(),
        overhead_ms: 0.0,
        invalid_plans: 0,
        from_given_plan: cfg.initial_plan.is_some(),
    };
    if let Some(db) = ctx.experience.as_deref_mut() {
        db.begin_run(&RunRow {
            run_id: run_id.to_string(),
            task_id: mission.task_id.clone(),
            instruction: mission.instruction.clone(),
            reasoner: label.clone(),
            seed,
            status: "running".into(),
            summary: None,
        })?;
    }

    // Retrieve.
    if cfg.retrieve {
        if let Some(db) = ctx.experience.as_deref_mut() {
            let query_vec = ctx.embedder.and_then(|e| {
                e.embed(&unit.retrieval_text())
                    .ok()
                    .map(|v| (e.model_id(), v))
            });
            let (mode, hits) = db.retrieve(
                &unit,
                query_vec.as_ref().map(|(m, v)| (m.as_str(), v.as_slice())),
                cfg.k_experiences,
            )?;
            report.retrieval = Some(mode);
            report.retrieved = hits
                .into_iter()
                .map(|h| RetrievedExperience {
                    task: h.experience.data.unit.instruction.clone(),
                    layer: Layer::parse(&h.experience.data.layer).unwrap_or(Layer::Action),
                    operation: h.experience.data.operation.clone(),
                    rationale: h.experience.data.rationale.clone(),
                    snapshot: None,
                    similarity: Some(h.score),
                })
                .collect();
        }
    }

    // Plan (or take the caller's plan).
    let manifest = &mission.manifest;
    let (mut doc, mut rejected) = if let Some(given) = &cfg.initial_plan {
        match check_plan(given, manifest) {
            Ok(doc) => (doc, Vec::new()),
            Err(issues) => {
                report.invalid_plans += 1;
                let detail = format!(
                    "the given initial plan is invalid: {}",
                    issues
                        .iter()
                        .map(|i| match &i.path {
                            Some(p) => format!("{} at {p}: {}", i.code, i.message),
                            None => format!("{}: {}", i.code, i.message),
                        })
                        .collect::<Vec<_>>()
                        .join("; ")
                );
                return finish(
                    report,
                    ctx,
                    StopReason::NoValidPlan,
                    detail,
                    t_all,
                    reasoner_ms,
                    flight_ms,
                );
            }
        }
    } else {
        // Plan.
        let plan_req = PlanRequest {
            instruction: mission.instruction.clone(),
            briefing: mission.briefing.clone(),
            manifest: mission.manifest.clone(),
            experiences: report.retrieved.clone(),
            profile: mission.profile.clone(),
            notes: String::new(),
            previous: vec![],
        };
        let validator = |xml: &str| check_plan(xml, manifest).map(|_| ());
        let planned = plan_with_repair(&timed, &plan_req, &validator, cfg.max_repairs);
        reasoner_ms += timed.take_ms();
        match planned {
            Ok(p) => {
                report.calls.extend(p.records);
                report.invalid_plans += p.rejected.len() as u32;
                match check_plan(&p.value.xml, manifest) {
                    Ok(doc) => (doc, p.rejected),
                    Err(issues) => {
                        return finish(
                            report,
                            ctx,
                            StopReason::NoValidPlan,
                            format!("{issues:?}"),
                            t_all,
                            reasoner_ms,
                            flight_ms,
                        );
                    }
                }
            }
            Err(e) => {
                let stop = if matches!(e.error, srdrone_reason::ReasonerError::InvalidPlan { .. }) {
                    report.invalid_plans += e.records.len() as u32;
                    StopReason::NoValidPlan
                } else {
                    StopReason::ReasonerError
                };
                report.calls.extend(e.records);
                return finish(
                    report,
                    ctx,
                    stop,
                    e.error.to_string(),
                    t_all,
                    reasoner_ms,
                    flight_ms,
                );
            }
        }
    };
    let mut prev_doc: Option<Document> = None;
    let mut prev_progress: Option<(bool, usize)> = None;
    let mut pending_ids: Vec<i64> = Vec::new();
    let evaluator = evaluator::evaluator(cfg.evaluator);

    for iteration in 0..=cfg.max_refinements {
        let plan_xml = write::format(&doc);
        let t = Instant::now();
        let flown = ctx.executor.fly(&plan_xml, iteration);
        flight_ms += t.elapsed().as_secs_f64() * 1e3;
        let log = match flown {
            Ok(l) => l,
            Err(e) => {
                return finish(
                    report,
                    ctx,
                    StopReason::FlightError,
                    e,
                    t_all,
                    reasoner_ms,
                    flight_ms,
                )
            }
        };
        let judged = evaluator.evaluate(&log, &timed);
        reasoner_ms += timed.take_ms();
        let Evaluation {
            request,
            verdict,
            record,
            evidence_tokens,
        } = match judged {
            Ok(ev) => ev,
            Err(e) => {
                return finish(
                    report,
                    ctx,
                    StopReason::ReasonerError,
                    e.to_string(),
                    t_all,
                    reasoner_ms,
                    flight_ms,
                )
            }
        };
        report.calls.push(record);
        let oracle = ctx.oracle.map(|o| o.check(&log));
        let progress = progress_of(&log, verdict.success);
        // Validate the experiences that produced this plan.
        if !pending_ids.is_empty() {
            let improved = match prev_progress {
                Some(p) => progress > p,
                None => verdict.success,
            };
            if let Some(db) = ctx.experience.as_deref_mut() {
                db.mark_improved(&pending_ids, improved)?;
            }
            pending_ids.clear();
        }
        prev_progress = Some(progress);
        let diff_lines = match &prev_doc {
            Some(p) => diff::diff(p, &doc)
                .changes
                .iter()
                .map(|c| c.to_string())
                .collect(),
            None => Vec::new(),
        };
        let flight_s = log
            .telemetry
            .last()
            .map(|s| s.t_us as f64 / 1e6)
            .unwrap_or(0.0);
        let mut it = IterationReport {
            iteration,
            plan_xml: plan_xml.clone(),
            diff: diff_lines,
            evidence: request.evidence.clone(),
            evidence_tokens,
            verdict: verdict.clone(),
            oracle,
            flaws: None,
            modification: None,
            experience_ids: Vec::new(),
            rejected: std::mem::take(&mut rejected),
            flight_s,
            log: Some(log),
        };
        if let Some(db) = ctx.experience.as_deref_mut() {
            db.record_iteration(&IterationRow {
                run_id: run_id.to_string(),
                iteration,
                plan_xml: plan_xml.clone(),
                verdict: serde_json::to_value(&verdict).unwrap_or_default(),
                oracle: it
                    .oracle
                    .as_ref()
                    .and_then(|o| serde_json::to_value(o).ok()),
            })?;
        }
        if verdict.success {
            push_iteration(&mut report, &mut ctx, it);
            return finish(
                report,
                ctx,
                StopReason::JudgedSuccess,
                String::new(),
                t_all,
                reasoner_ms,
                flight_ms,
            );
        }
        if iteration == cfg.max_refinements {
            push_iteration(&mut report, &mut ctx, it);
            break;
        }

        // Hierarchical analysis.
        let node_paths = edit::node_paths(&doc);
        let diagnosis = if cfg.hierarchical {
            let analyzed = timed.analyze(&AnalyzeRequest {
                instruction: mission.instruction.clone(),
                briefing: mission.briefing.clone(),
                tree_xml: plan_xml.clone(),
                verdict: verdict.clone(),
                evidence: request.evidence.clone(),
                node_paths: node_paths.clone(),
            });
            reasoner_ms += timed.take_ms();
            match analyzed {
                Ok(a) => {
                    report.calls.push(a.record);
                    it.flaws = Some(a.value.clone());
                    Diagnosis::Hierarchical {
                        flaws: a.value,
                        verdict: verdict.clone(),
                    }
                }
                Err(e) => {
                    push_iteration(&mut report, &mut ctx, it);
                    return finish(
                        report,
                        ctx,
                        StopReason::ReasonerError,
                        e.to_string(),
                        t_all,
                        reasoner_ms,
                        flight_ms,
                    );
                }
            }
        } else {
            Diagnosis::ExplanationOnly {
                explanation: verdict.explanation.clone(),
            }
        };

        // Node-level modification in the strategy space.
        let strategy = StrategySpace::full(mission.manifest.clone());
        let mreq = ModifyRequest {
            instruction: mission.instruction.clone(),
            tree_xml: plan_xml.clone(),
            diagnosis,
            strategy: strategy.clone(),
            experiences: report.retrieved.clone(),
            node_paths,
            previous: vec![],
        };
        let cur = doc.clone();
        let allowed = strategy.allowed_operations.clone();
        let mvalidator =
            |m: &Modification| apply_modification(&cur, m, manifest, &allowed).map(|_| ());
        let modified = modify_with_repair(&timed, &mreq, &mvalidator, cfg.max_repairs);
        reasoner_ms += timed.take_ms();
        let m = match modified {
            Ok(m) => {
                report.calls.extend(m.records);
                rejected = m.rejected;
                m.value
            }
            Err(e) => {
                report.calls.extend(e.records);
                push_iteration(&mut report, &mut ctx, it);
                return finish(
                    report,
                    ctx,
                    StopReason::NoValidModification,
                    e.error.to_string(),
                    t_all,
                    reasoner_ms,
                    flight_ms,
                );
            }
        };
        let next = match apply_modification(&doc, &m, manifest, &strategy.allowed_operations) {
            Ok(d) => d,
            Err(issues) => {
                push_iteration(&mut report, &mut ctx, it);
                return finish(
                    report,
                    ctx,
                    StopReason::NoValidModification,
                    format!("{issues:?}"),
                    t_all,
                    reasoner_ms,
                    flight_ms,
                );
            }
        };
        // Store the structured experiences of this iteration.
        if cfg.learn {
            if let Some(db) = ctx.experience.as_deref_mut() {
                let emb = ctx.embedder.and_then(|e| {
                    e.embed(&unit.retrieval_text())
                        .ok()
                        .map(|v| (e.model_id(), v))
                });
                for x in &m.experiences {
                    let id = db.insert(
                        &NewExperience {
                            run_id: run_id.to_string(),
                            task_id: mission.task_id.clone(),
                            unit: unit.clone(),
                            iteration,
                            layer: x.layer.as_str().to_string(),
                            operation: x.operation.clone(),
                            rationale: x.rationale.clone(),
                            edits: x.edits.clone(),
                            plan_snapshot: plan_xml.clone(),
                            verdict: serde_json::to_value(&verdict).unwrap_or_default(),
                        },
                        emb.as_ref().map(|(m, v)| (m.as_str(), v.as_slice())),
                    )?;
                    it.experience_ids.push(id);
                }
                pending_ids = it.experience_ids.clone();
            }
        }
        it.modification = Some(m);
        push_iteration(&mut report, &mut ctx, it);
        prev_doc = Some(std::mem::replace(&mut doc, next));
    }
    finish(
        report,
        ctx,
        StopReason::Budget,
        String::new(),
        t_all,
        reasoner_ms,
        flight_ms,
    )
}

/// A reasoner that adds the time spent in its calls to a counter.
struct Timed<'a> {
    inner: &'a dyn Reasoner,
    nanos: AtomicU64,
}

impl Timed<'_> {
    fn time<T>(&self, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let v = f();
        self.nanos
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        v
    }
    /// Milliseconds spent in the reasoner since the last call.
    fn take_ms(&self) -> f64 {
        self.nanos.swap(0, Ordering::Relaxed) as f64 / 1e6
    }
}

impl Reasoner for Timed<'_> {
    fn info(&self) -> srdrone_reason::ReasonerInfo {
        self.inner.info()
    }
    fn plan(
        &self,
        req: &PlanRequest,
    ) -> Result<srdrone_reason::Answered<srdrone_reason::PlanReply>, srdrone_reason::ReasonerError>
    {
        self.time(|| self.inner.plan(req))
    }
    fn judge(
        &self,
        req: &srdrone_reason::JudgeRequest,
    ) -> Result<srdrone_reason::Answered<Verdict>, srdrone_reason::ReasonerError> {
        self.time(|| self.inner.judge(req))
    }
    fn analyze(
        &self,
        req: &AnalyzeRequest,
    ) -> Result<srdrone_reason::Answered<Flaws>, srdrone_reason::ReasonerError> {
        self.time(|| self.inner.analyze(req))
    }
    fn modify(
        &self,
        req: &ModifyRequest,
    ) -> Result<srdrone_reason::Answered<Modification>, srdrone_reason::ReasonerError> {
        self.time(|| self.inner.modify(req))
    }
    fn complete(
        &self,
        req: &srdrone_reason::CompleteRequest,
    ) -> Result<srdrone_reason::Answered<srdrone_reason::Completion>, srdrone_reason::ReasonerError>
    {
        self.time(|| self.inner.complete(req))
    }
}

fn push_iteration(report: &mut RunReport, ctx: &mut LoopContext<'_>, it: IterationReport) {
    if let Some(cb) = ctx.on_iteration.as_deref_mut() {
        cb(&it);
    }
    report.iterations.push(it);
}

/// Progress of a flight for "did the next flight improve": judged success
/// first, then the number of actions that succeeded before the first failure.
fn progress_of(log: &FlightLog, judged_success: bool) -> (bool, usize) {
    let trace = Trace::from_log(log);
    let ok = trace
        .steps
        .iter()
        .take_while(|s| s.status == ActionStatus::Success)
        .count();
    (judged_success, ok)
}

fn finish(
    mut report: RunReport,
    ctx: LoopContext<'_>,
    stop: StopReason,
    detail: String,
    t_all: Instant,
    reasoner_ms: f64,
    flight_ms: f64,
) -> Result<RunReport, LoopError> {
    report.stop = stop;
    report.stop_detail = detail;
    report.overhead_ms = (t_all.elapsed().as_secs_f64() * 1e3 - reasoner_ms - flight_ms).max(0.0);
    if let Some(db) = ctx.experience {
        let status = match (stop, report.final_oracle()) {
            (_, Some(o)) if o.success => "success",
            (StopReason::JudgedSuccess, None) => "judged_success",
            (StopReason::ReasonerError | StopReason::FlightError, _) => "error",
            _ => "failure",
        };
        db.finish_run(
            &report.run_id,
            status,
            &serde_json::json!({
                "stop": stop,
                "detail": report.stop_detail,
                "iterations": report.iterations.len(),
                "oracle_success": report.final_oracle().map(|o| o.success),
            }),
        )?;
    }
    Ok(report)
}
