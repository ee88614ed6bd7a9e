//! The raw-stream evaluator (w/o CMSR): the filtered numeric states Π as
//! a table, without semantics.

use srdrone_msg::FlightLog;
use srdrone_reason::{EvaluatorKind, JudgeRequest};

use super::{base_request, Evaluator};
use crate::trace::Trace;

/// Judges from the action-centric states as a CSV table
/// (`i,t_s,node,status,x,y,z,yaw_deg,observations`).
#[derive(Debug, Clone, Copy, Default)]
pub struct RawStream;

impl Evaluator for RawStream {
    fn kind(&self) -> EvaluatorKind {
        EvaluatorKind::RawStream
    }

    fn build(&self, log: &FlightLog) -> JudgeRequest {
        let trace = Trace::from_log(log);
        let j = serde_json::to_value(&trace).ok();
        base_request(EvaluatorKind::RawStream, log, trace.to_table(), j)
    }
}
