//! The continuous-state evaluator (ours): T_sem of the whole flight.

use srdrone_msg::FlightLog;
use srdrone_reason::{EvaluatorKind, JudgeRequest};

use super::{base_request, Evaluator};
use crate::cmsr::{narrate_with, CmsrParams};
use crate::trace::Trace;

/// Judges from the numbered T_sem lines; the JSON form goes along as
/// `evidence_json` for rule-based reasoners.
#[derive(Debug, Clone, Default)]
pub struct Continuous {
    /// CMSR parameters.
    pub params: CmsrParams,
}

impl Evaluator for Continuous {
    fn kind(&self) -> EvaluatorKind {
        EvaluatorKind::Continuous
    }

    fn build(&self, log: &FlightLog) -> JudgeRequest {
        let sem = narrate_with(&Trace::from_log(log), log, &self.params);
        base_request(
            EvaluatorKind::Continuous,
            log,
            sem.text(),
            Some(sem.to_json()),
        )
    }
}
