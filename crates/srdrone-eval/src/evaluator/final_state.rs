//! The final-state evaluator (the paper's baseline): only the last state
//! and the last observation.

use serde_json::json;
use srdrone_msg::{FlightLog, LandedState};
use srdrone_reason::{EvaluatorKind, JudgeRequest};

use super::{base_request, Evaluator};
use crate::geom::fmt_nwu;

/// Judges from the last telemetry state and the last observation of any
/// information-capture node.
#[derive(Debug, Clone, Copy, Default)]
pub struct FinalState;

impl Evaluator for FinalState {
    fn kind(&self) -> EvaluatorKind {
        EvaluatorKind::FinalState
    }

    fn build(&self, log: &FlightLog) -> JudgeRequest {
        let last = log.telemetry.last();
        let state = match last {
            Some(s) => {
                let on_ground = matches!(s.landed, LandedState::OnGround) || s.position.z <= 0.1;
                format!(
                    "Final state at t={:.1} s: position {}, yaw {:.0}°, {}{}.",
                    s.t_us as f64 / 1e6,
                    fmt_nwu(s.position),
                    s.yaw_deg,
                    if on_ground {
                        "on the ground"
                    } else {
                        "airborne"
                    },
                    if log.end.as_ref().is_some_and(|e| e.crashed) {
                        ", crashed"
                    } else {
                        ""
                    }
                )
            }
            None => "Final state: no telemetry.".to_string(),
        };
        let obs = log
            .actions
            .iter()
            .rev()
            .find_map(|a| a.observations.last().map(|o| (a, o)));
        let observation = match obs {
            Some((a, o)) => format!(
                "Last observation: {} reported a {} at {} (score {:.2}) at t={:.1} s.",
                a.node_id,
                o.class_name,
                fmt_nwu(o.position),
                o.score,
                a.t_end_us as f64 / 1e6
            ),
            None => "Last observation: none.".to_string(),
        };
        let evidence = format!("{state}\n{observation}\n");
        let j = json!({
            "final_state": last.map(|s| json!({
                "t_s": s.t_us as f64 / 1e6,
                "position": s.position,
                "yaw_deg": s.yaw_deg,
                "landed": s.landed,
            })),
            "crashed": log.end.as_ref().is_some_and(|e| e.crashed),
            "last_observation": obs.map(|(a, o)| json!({"node": a.node_id, "path": a.path, "observation": o})),
        });
        base_request(EvaluatorKind::FinalState, log, evidence, Some(j))
    }
}
