//! The methods of the benchmark: SRDrone, its ablations and the baselines.
//!
//! Every method runs through the same [`Reasoner`](srdrone_reason::Reasoner),
//! the same simulator executor, node set (the task profile's manifest),
//! instruction, briefing text, seeds and attempt budget (the fairness
//! protocol of `baselines.md` §2).
//!
//! # Adaptations (where each departs from its original)
//!
//! * `srdrone`: the full loop ([`srdrone_refine::run_loop`]) with the
//!   continuous (CMSR) evaluator, hierarchical analysis and the frozen
//!   experience base (retrieve only, never learn during the test run).
//! * `srdrone-no-cmsr`: the same with the raw-stream evaluator (the paper's
//!   "w/o CMSR").
//! * `srdrone-final-state`: the same with the final-state evaluator.
//! * `srdrone-no-hier`: `hierarchical = false` (the paper's "w/o hierarchical
//!   modification": modify from the evaluator's explanation only).
//! * `chatfly` ([`crate::chatfly`]): TypeFly-style static planning in
//!   **MiniSpec** — one call with the ChatFly prompt (its grammar, the skill
//!   catalogue with TypeFly abbreviations made from the profile's manifest,
//!   drone guides and examples), one attempt, no feedback. The program is
//!   parsed strictly, checked against the catalogue (an error = invalid
//!   plan) and run by a native interpreter in which every skill call is one
//!   node of the shared library on the same vehicle
//!   ([`srdrone_drone::SkillSession`]), recorded in the same flight log.
//!   *Departures*: the scene description is the briefing text (the drone is
//!   landed at planning time; TypeFly sends the live detector list);
//!   TypeFly's `query`/`picture`/`delay`/box accessors have no counterpart
//!   in the shared node set. *Offline adaptation*: the offline planner's
//!   tree translated into MiniSpec ([`crate::chatfly::translate`](mod@crate::chatfly::translate)) and run
//!   through the same parser and interpreter.
//! * `llm-planner-hlp` ([`crate::baselines::planner_episode`]): static, one
//!   attempt. With `complete`: LLM-Planner's prompt — allowed actions and
//!   objects, **k = 9 kNN examples** (TF-IDF cosine over instructions, the
//!   stand-in for MiniLM) from the training pool's gold flat plans
//!   (`data/bench/train_pool.jsonl`: the subgoals each training task's gold
//!   plan completed), `Task description` / `Completed plans` (empty) /
//!   `Next Plans:`; the comma-separated subgoals are matched to node names
//!   (edit-distance similarity ≥ 0.6, unmatched ones dropped) and compiled
//!   to one `Sequence`. *Departures*: each block also carries the briefing
//!   as `Scene:` (§2 rule 4); no separate low-level controller (each
//!   subgoal is one node). *Offline adaptation*: one typed plan request with
//!   the frozen base's experiences as the examples.
//! * `llm-planner`: HLP + **in-episode re-planning** on explicit failure
//!   signals — the plan's tree did not return SUCCESS (its failed or halted
//!   node), the drone crashed or the time limit passed; at most 5 re-plans.
//!   It never judges a flight that ended without such a signal, so
//!   plan-level failures go unnoticed (as in the original). The re-plan
//!   starts **from the current state**: its prompt adds the completed
//!   subgoals (successful actions so far), the objects seen so far
//!   (`Visible objects are …`) and the current pose, and the new plan is
//!   flown **continuing the same flight** on the same vehicle (no reset; the
//!   oracle judges the whole continued flight). *Departures*: no per-subgoal
//!   retry; "too many steps" is the session's time limit. *Offline
//!   adaptation*: the re-plan is a typed modification of the current tree
//!   from the failure signal, the pose and the completed subgoals; the
//!   corrected (whole) tree is flown continuing the same flight — its
//!   `TakeOff` flies back to the takeoff point when the drone is airborne.
//! * `reflect` ([`crate::reflect`]): with `complete`, REFLECT's own
//!   prompts — L1 key-frame captions (one per action completion: time,
//!   action, drone state, detections, events), L2 subgoal checks by a
//!   Yes/No verifier over a fixed whitelist of mission-level nodes,
//!   execution analysis at the first failed subgoal, else a success check
//!   and planning analysis, then a correction plan of numbered action
//!   tuples (frequency/presence penalties 0.5/0.3, kept where the backend
//!   supports them) translated to the shared nodes and compiled to a
//!   `Sequence`. The first plan is SRDrone's planner request. *Departure*:
//!   "REFLECT-iter" (`baselines.md` §6.5) — the correction (a full mission
//!   plan) is flown as the next attempt from a reset world, up to the
//!   shared budget, each iteration seeing only the latest failure; the
//!   original corrects once from the final state. *Offline adaptation*:
//!   the refinement loop with the final-state evaluator's evidence as the
//!   key-frame summary and a modification from the explanation only (no
//!   hierarchical analysis, no experience).
//!
//! With the offline reasoner (which answers no free-form `complete`
//! requests) every baseline above runs as its typed-request counterpart and
//! reports label it "offline adaptation". A baseline decides by calling
//! `complete` once: `Unsupported` selects the adaptation.

use serde::{Deserialize, Serialize};
use srdrone_reason::EvaluatorKind;

use crate::error::BenchError;

/// A benchmark method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The full SRDrone loop.
    Srdrone,
    /// Ablation: raw-stream evaluator (w/o CMSR).
    SrdroneNoCmsr,
    /// Ablation: final-state evaluator.
    SrdroneFinalState,
    /// Ablation: w/o hierarchical modification.
    SrdroneNoHier,
    /// ChatFly (TypeFly): static planning, one attempt.
    Chatfly,
    /// LLM-Planner-HLP: kNN examples, static.
    LlmPlannerHlp,
    /// LLM-Planner: kNN examples, re-planning on explicit failures.
    LlmPlanner,
    /// REFLECT: failure explanation and correction plan.
    Reflect,
}

/// How a method drives the reasoner and the executor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Driver {
    /// [`srdrone_refine::run_loop`] with these settings.
    Loop {
        /// Evaluator.
        evaluator: EvaluatorKind,
        /// Hierarchical analysis.
        hierarchical: bool,
        /// Retrieve from the frozen experience base.
        retrieve: bool,
    },
    /// One MiniSpec program, interpreted once (ChatFly).
    MiniSpec,
    /// Plan once and fly once.
    Static {
        /// Retrieve kNN examples from the frozen base.
        retrieve: bool,
    },
    /// Re-plan on explicit failure signals only.
    ReplanOnFailure,
}

impl Method {
    /// Every method, in report order.
    pub const ALL: [Method; 8] = [
        Method::Srdrone,
        Method::SrdroneNoCmsr,
        Method::SrdroneFinalState,
        Method::SrdroneNoHier,
        Method::Chatfly,
        Method::LlmPlannerHlp,
        Method::LlmPlanner,
        Method::Reflect,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Srdrone => "srdrone",
            Method::SrdroneNoCmsr => "srdrone-no-cmsr",
            Method::SrdroneFinalState => "srdrone-final-state",
            Method::SrdroneNoHier => "srdrone-no-hier",
            Method::Chatfly => "chatfly",
            Method::LlmPlannerHlp => "llm-planner-hlp",
            Method::LlmPlanner => "llm-planner",
            Method::Reflect => "reflect",
        }
    }

    /// The name in reports (the paper's spelling).
    pub fn title(self) -> &'static str {
        match self {
            Method::Srdrone => "SRDrone",
            Method::SrdroneNoCmsr => "SRDrone w/o CMSR",
            Method::SrdroneFinalState => "SRDrone, final-state judge",
            Method::SrdroneNoHier => "SRDrone w/o hierarchical modification",
            Method::Chatfly => "ChatFly",
            Method::LlmPlannerHlp => "LLM-Planner-HLP",
            Method::LlmPlanner => "LLM-Planner",
            Method::Reflect => "REFLECT",
        }
    }

    /// True for the baselines (run as typed-request adaptations).
    pub fn is_baseline(self) -> bool {
        matches!(
            self,
            Method::Chatfly | Method::LlmPlannerHlp | Method::LlmPlanner | Method::Reflect
        )
    }

    /// How the method runs.
    pub fn driver(self) -> Driver {
        let lp = |evaluator, hierarchical, retrieve| Driver::Loop {
            evaluator,
            hierarchical,
            retrieve,
        };
        match self {
            Method::Srdrone => lp(EvaluatorKind::Continuous, true, true),
            Method::SrdroneNoCmsr => lp(EvaluatorKind::RawStream, true, true),
            Method::SrdroneFinalState => lp(EvaluatorKind::FinalState, true, true),
            Method::SrdroneNoHier => lp(EvaluatorKind::Continuous, false, true),
            Method::Reflect => lp(EvaluatorKind::FinalState, false, false),
            Method::Chatfly => Driver::MiniSpec,
            Method::LlmPlannerHlp => Driver::Static { retrieve: true },
            Method::LlmPlanner => Driver::ReplanOnFailure,
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Result<Method, BenchError> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s.trim())
            .ok_or_else(|| BenchError::UnknownMethod {
                given: s.to_string(),
                valid: Method::ALL.iter().map(|m| m.name()).collect(),
            })
    }

    /// Parses a comma-separated list (`all` for every method).
    pub fn parse_list(s: &str) -> Result<Vec<Method>, BenchError> {
        if s.trim() == "all" {
            return Ok(Method::ALL.to_vec());
        }
        let mut v = Vec::new();
        for part in s.split(',').filter(|p| !p.trim().is_empty()) {
            let m = Method::parse(part)?;
            if !v.contains(&m) {
                v.push(m);
            }
        }
        if v.is_empty() {
            return Err(BenchError::UnknownMethod {
                given: s.to_string(),
                valid: Method::ALL.iter().map(|m| m.name()).collect(),
            });
        }
        Ok(v)
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
