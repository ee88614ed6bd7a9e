//! The paper's action-centric trace Π = (π_1, …, π_n), π_i = (a_i, D_i).
//!
//! States are captured at each action node's completion: D_i = s_i =
//! (x, y, z, ψ) for motion nodes and s_i ⊕ E_i (the observations) for
//! information-capture nodes; failed actions carry their failure tag. The
//! trace is built from the recorder's action records, never from the
//! telemetry.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use srdrone_msg::{ActionStatus, FailureTag, FlightEnd, FlightLog, Observation, Pose};

/// What an action node does, for the paper's modality-aware capture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeClass {
    /// Alters the drone's own pose (TakeOff, MoveForward, FlyToCoordinates…).
    Motion,
    /// Acquires environment information (ForwardDetectFrame, DownDetect2D…).
    InformationCapture,
    /// Anything else (conditions, scripts, application nodes of other kinds).
    Other,
}

impl NodeClass {
    /// Classifies a node ID. Detectors, searches and recognisers capture
    /// information; take-off, landing, moves, turns, yaw and velocity
    /// commands are motion.
    pub fn of(node_id: &str) -> NodeClass {
        const MOTION: [&str; 6] = [
            "TakeOff",
            "Land",
            "FlyToCoordinates",
            "SetYawAngle",
            "SendVelocity",
            "HLand",
        ];
        if node_id.contains("Detect")
            || node_id.starts_with("Find")
            || node_id.starts_with("Recognize")
        {
            NodeClass::InformationCapture
        } else if MOTION.contains(&node_id)
            || node_id.starts_with("Move")
            || node_id.starts_with("Turn")
        {
            NodeClass::Motion
        } else {
            NodeClass::Other
        }
    }
}

/// One element π_i of the trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceStep {
    /// 1-based index i.
    pub index: usize,
    /// Node start time, µs.
    pub t_start_us: u64,
    /// Node completion time, µs (the capture time of s_i).
    pub t_end_us: u64,
    /// Node definition path (edit-language format).
    pub path: String,
    /// Node ID (a_i).
    pub node_id: String,
    /// Port values as resolved when the node started.
    pub ports: BTreeMap<String, String>,
    /// Completion status.
    pub status: ActionStatus,
    /// Modality class.
    pub class: NodeClass,
    /// s_i: pose at completion.
    pub pose: Pose,
    /// Pose when the node started.
    pub start_pose: Pose,
    /// E_i: observations (information-capture nodes, and motion nodes that
    /// report what they saw, such as HLand; may be empty).
    pub observations: Vec<Observation>,
    /// Failure tag of a failed or halted action.
    pub failure: Option<FailureTag>,
}

/// The whole trace Π with the initial state s_0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// s_0: the pose at the first telemetry sample (or the start).
    pub initial: Pose,
    /// Time of s_0, µs.
    pub t0_us: u64,
    /// π_1 … π_n in completion order.
    pub steps: Vec<TraceStep>,
    /// How the flight ended; `None` for a log cut short.
    pub end: Option<FlightEnd>,
}

impl Trace {
    /// Builds Π from a flight log's action records.
    pub fn from_log(log: &FlightLog) -> Trace {
        let (initial, t0_us) = match log.telemetry.first() {
            Some(s) => (
                Pose {
                    position: s.position,
                    yaw_deg: s.yaw_deg,
                },
                s.t_us,
            ),
            None => (
                Pose {
                    position: log.header.start.position,
                    yaw_deg: log.header.start.yaw_deg,
                },
                0,
            ),
        };
        let steps = log
            .actions
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let class = NodeClass::of(&a.node_id);
                let class = if class == NodeClass::Other && !a.observations.is_empty() {
                    NodeClass::InformationCapture
                } else {
                    class
                };
                TraceStep {
                    index: i + 1,
                    t_start_us: a.t_start_us,
                    t_end_us: a.t_end_us,
                    path: a.path.clone(),
                    node_id: a.node_id.clone(),
                    ports: a.ports.clone(),
                    status: a.status,
                    class,
                    pose: a.pose,
                    start_pose: a.start_pose,
                    // E_i of every node that reports observations: the
                    // information-capture nodes, and motion nodes that aim
                    // with a camera (HLand lands on the mark it sees).
                    observations: a.observations.clone(),
                    failure: if a.status == ActionStatus::Success {
                        None
                    } else {
                        a.failure.clone()
                    },
                }
            })
            .collect();
        Trace {
            initial,
            t0_us,
            steps,
            end: log.end.clone(),
        }
    }

    /// The filtered states as a numeric table, one row per π_i: the
    /// paper's "w/o CMSR" input (`i,t_s,node,status,x,y,z,yaw,observations`).
    pub fn to_table(&self) -> String {
        let mut s = String::from("i,t_s,node,status,x,y,z,yaw_deg,observations\n");
        s.push_str(&format!(
            "0,{:.2},start,-,{:.2},{:.2},{:.2},{:.1},\n",
            self.t0_us as f64 / 1e6,
            self.initial.position.x,
            self.initial.position.y,
            self.initial.position.z,
            self.initial.yaw_deg
        ));
        for st in &self.steps {
            let obs: Vec<String> = st
                .observations
                .iter()
                .map(|o| {
                    format!(
                        "{}@{:.2};{:.2};{:.2}",
                        o.class_name, o.position.x, o.position.y, o.position.z
                    )
                })
                .collect();
            let status = match (&st.status, &st.failure) {
                (ActionStatus::Success, _) => "success".to_string(),
                (ActionStatus::Failure, Some(f)) => format!("failure:{}", f.code),
                (ActionStatus::Failure, None) => "failure".to_string(),
                (ActionStatus::Halted, _) => "halted".to_string(),
            };
            s.push_str(&format!(
                "{},{:.2},{},{},{:.2},{:.2},{:.2},{:.1},{}\n",
                st.index,
                st.t_end_us as f64 / 1e6,
                st.node_id,
                status,
                st.pose.position.x,
                st.pose.position.y,
                st.pose.position.z,
                st.pose.yaw_deg,
                obs.join(" ")
            ));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes() {
        assert_eq!(NodeClass::of("MoveRight"), NodeClass::Motion);
        assert_eq!(NodeClass::of("TurnLeft"), NodeClass::Motion);
        assert_eq!(NodeClass::of("Land"), NodeClass::Motion);
        assert_eq!(
            NodeClass::of("ForwardDetectFrame"),
            NodeClass::InformationCapture
        );
        assert_eq!(NodeClass::of("FindFrame"), NodeClass::InformationCapture);
        assert_eq!(NodeClass::of("Script"), NodeClass::Other);
    }
}
