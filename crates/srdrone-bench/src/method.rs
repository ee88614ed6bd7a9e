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
//! * `chatfly`: static planning, **one attempt**, no experience, no
//!   feedback. *Departure*: the MiniSpec program representation and its
//!   interpreter are not implemented yet; the plan is the reasoner's
//!   behaviour tree. With the offline reasoner this is labelled
//!   "offline adaptation" (the offline planner's tree, flown once).
//! * `llm-planner-hlp`: static planning, one attempt, with kNN in-context
//!   examples from the training pool (the frozen experience base, built on
//!   training tasks only, as retrieved experiences). *Departure*: the flat
//!   subgoal list is the reasoner's tree (no separate low-level controller).
//! * `llm-planner`: HLP + re-planning on **explicit** failure signals only
//!   (a node returned FAILURE, was halted, the tree failed, the drone
//!   crashed or the time limit passed). It never judges a flight that ended
//!   without such a signal, so plan-level failures go unnoticed (as in the
//!   original). *Departure*: re-planning edits the whole tree from the
//!   failure message (a modification without hierarchical analysis) and the
//!   new tree is flown from the start, not from the current state.
//! * `reflect`: REFLECT's failure explanation from key frames and a
//!   correction plan, through the same planner as SRDrone (as the paper
//!   does). *Departure*: the key-frame summary is the final-state evaluator's
//!   evidence (last state and last observation) and the correction is a
//!   modification from the explanation only (no hierarchical analysis, no
//!   experience).
//!
//! With the offline reasoner (which answers no free-form `complete`
//! requests) every baseline above runs as its typed-request counterpart and
//! reports label it "offline adaptation".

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
