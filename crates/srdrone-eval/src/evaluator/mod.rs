//! The three evaluators, behind one trait. Each builds its own
//! [`JudgeRequest`] for the reasoner's judge role from a flight log:
//!
//! | Evaluator | Evidence |
//! |---|---|
//! | [`Continuous`] (ours) | instruction + briefing + tree + the numbered T_sem lines (CMSR) |
//! | [`FinalState`] (the paper's baseline) | instruction + briefing + tree + the last state and the last observation |
//! | [`RawStream`] (w/o CMSR) | instruction + briefing + tree + the filtered numeric states Π as a table |
//!
//! None of them sees the hidden world or the oracle.

mod continuous;
mod final_state;
mod raw_stream;

use srdrone_msg::{Briefing, FlightLog, Shape};
use srdrone_reason::{Answered, EvaluatorKind, JudgeRequest, Reasoner, Verdict};

use crate::error::EvalError;

pub use continuous::Continuous;
pub use final_state::FinalState;
pub use raw_stream::RawStream;

/// One evaluator: builds the judge input for a flight, and judges it.
pub trait Evaluator: Send + Sync {
    /// Which evaluator this is.
    fn kind(&self) -> EvaluatorKind;

    /// The judge request for `log`.
    fn build(&self, log: &FlightLog) -> JudgeRequest;

    /// Judges `log` with `reasoner`. A failing node that is not a node of
    /// the flown tree is dropped (set to `None`), so Loc counts only real
    /// paths.
    fn evaluate(&self, log: &FlightLog, reasoner: &dyn Reasoner) -> Result<Evaluation, EvalError> {
        let request = self.build(log);
        let Answered { mut value, record } = reasoner
            .judge(&request)
            .map_err(|e| EvalError::Judge(e.to_string()))?;
        if let Some(p) = &value.failing_node {
            if !request.node_paths.is_empty() && !request.node_paths.iter().any(|n| n == p.trim()) {
                value.failing_node = None;
            }
        }
        Ok(Evaluation {
            evidence_tokens: crate::tokens::count(&request.evidence),
            request,
            verdict: value,
            record,
        })
    }
}

/// An evaluator's result.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The request sent.
    pub request: JudgeRequest,
    /// The verdict.
    pub verdict: Verdict,
    /// What the call cost.
    pub record: srdrone_reason::CallRecord,
    /// Tokens of the evidence ([`crate::tokens::count`]).
    pub evidence_tokens: usize,
}

/// The evaluator of a kind.
pub fn evaluator(kind: EvaluatorKind) -> Box<dyn Evaluator> {
    match kind {
        EvaluatorKind::Continuous => Box::new(Continuous::default()),
        EvaluatorKind::FinalState => Box::new(FinalState),
        EvaluatorKind::RawStream => Box::new(RawStream),
    }
}

/// Parses an evaluator name: `continuous`, `final-state`/`final_state`,
/// `raw-stream`/`raw_stream`.
pub fn parse_kind(s: &str) -> Option<EvaluatorKind> {
    match s.trim().to_ascii_lowercase().replace('_', "-").as_str() {
        "continuous" => Some(EvaluatorKind::Continuous),
        "final-state" => Some(EvaluatorKind::FinalState),
        "raw-stream" => Some(EvaluatorKind::RawStream),
        _ => None,
    }
}

/// The CLI name of a kind (`continuous`, `final-state`, `raw-stream`).
pub fn kind_name(k: EvaluatorKind) -> &'static str {
    match k {
        EvaluatorKind::Continuous => "continuous",
        EvaluatorKind::FinalState => "final-state",
        EvaluatorKind::RawStream => "raw-stream",
    }
}

/// The briefing as the planner had it: the text, then the named points
/// and objects.
pub fn briefing_text(b: &Briefing) -> String {
    let mut s = b.text.trim().to_string();
    let points: Vec<String> = b
        .points
        .iter()
        .map(|p| {
            format!(
                "{} at ({:.2}, {:.2}, {:.2})",
                p.name, p.position.x, p.position.y, p.position.z
            )
        })
        .collect();
    if !points.is_empty() {
        s.push_str(&format!("\nPoints: {}.", points.join("; ")));
    }
    let objects: Vec<String> = b
        .objects
        .iter()
        .map(|o| match &o.shape {
            Shape::NoFlyZone {
                polygon,
                z_min,
                z_max,
            } => {
                let v: Vec<String> = polygon
                    .iter()
                    .map(|p| format!("({:.2}, {:.2})", p[0], p[1]))
                    .collect();
                let z = match (z_min, z_max) {
                    (None, None) => String::new(),
                    (a, b) => format!(", z {:?}..{:?}", a, b),
                };
                format!("no-fly zone {} with corners {}{z}", o.id, v.join(", "))
            }
            other => format!(
                "{} {} at {}",
                other.class_name(),
                o.id,
                crate::geom::fmt_nwu(other.center())
            ),
        })
        .collect();
    if !objects.is_empty() {
        s.push_str(&format!("\nObjects: {}.", objects.join("; ")));
    }
    s
}

/// The fields every evaluator fills the same way.
pub(crate) fn base_request(
    kind: EvaluatorKind,
    log: &FlightLog,
    evidence: String,
    evidence_json: Option<serde_json::Value>,
) -> JudgeRequest {
    JudgeRequest {
        evaluator: kind,
        instruction: log.header.instruction.clone().unwrap_or_default(),
        briefing: briefing_text(&log.header.briefing),
        tree_xml: log.header.plan_xml.clone(),
        evidence,
        evidence_json,
        node_paths: crate::paths::node_paths_of_xml(&log.header.plan_xml),
    }
}

#[cfg(test)]
mod tests;
