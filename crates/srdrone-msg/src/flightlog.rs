//! The flight log: everything recorded during one flight, as one typed value
//! and as JSON lines.
//!
//! This is the paper's action-centric state capture plus the full-rate
//! telemetry and the events. One JSON object per line, each with a `type`
//! field: a `header` first, then `telemetry`, `action`, `event` and
//! `transition` records in time order, and an `end` record when the flight
//! finished cleanly. A log cut short by a crash of the process has no `end`
//! record and still reads.

use std::collections::BTreeMap;
use std::io::{BufRead, Write};

use serde::{Deserialize, Serialize};

use crate::events::FlightEvent;
use crate::geometry::Vec3;
use crate::scene::Scene;
use crate::task::{Briefing, Start};
use crate::topics::{CameraId, FlightMode, LandedState};

/// Version of the JSON-lines schema written by this crate.
pub const FLIGHT_LOG_SCHEMA_VERSION: u32 = 1;

/// First record: what was flown, where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightHeader {
    /// Schema version ([`FLIGHT_LOG_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Task id, if the flight was a task.
    #[serde(default)]
    pub task_id: Option<String>,
    /// The instruction, if any.
    #[serde(default)]
    pub instruction: Option<String>,
    /// RNG seed of the world (placements, noise, wind).
    pub seed: u64,
    /// The plan as flown (BT XML).
    pub plan_xml: String,
    /// Hardware profile name.
    pub profile: String,
    /// Vehicle backend description.
    pub vehicle: String,
    /// Envelope mode (`enforce` or `monitor`).
    #[serde(default)]
    pub envelope: String,
    /// Start state.
    #[serde(default)]
    pub start: Start,
    /// What the planner was told.
    #[serde(default)]
    pub briefing: Briefing,
    /// The instantiated world (ground truth, for oracles only).
    #[serde(default)]
    pub world: Scene,
    /// Telemetry period, µs (20 000 for 50 Hz).
    pub telemetry_period_us: u64,
}

/// One full-rate telemetry sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TelemetrySample {
    /// Vehicle time, µs.
    pub t_us: u64,
    /// Estimated position, NWU m.
    pub position: Vec3,
    /// Estimated velocity, NWU m/s.
    pub velocity: Vec3,
    /// Yaw, degrees.
    pub yaw_deg: f64,
    /// Roll, degrees.
    pub roll_deg: f64,
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// Armed.
    pub armed: bool,
    /// Flight mode.
    pub mode: FlightMode,
    /// Landed state.
    pub landed: LandedState,
    /// True position (simulator only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<Vec3>,
}

/// A pose (x, y, z, yaw) as the paper's state s_i.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position, NWU m.
    pub position: Vec3,
    /// Yaw, degrees.
    pub yaw_deg: f64,
}

/// Completion status of an action node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionStatus {
    /// Returned SUCCESS.
    Success,
    /// Returned FAILURE.
    Failure,
    /// Halted while RUNNING.
    Halted,
}

/// Why an action failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureTag {
    /// Stable code, e.g. `timeout`, `no_detection`, `envelope`, `collision`, `bad_input`.
    pub code: String,
    /// Human-readable reason.
    pub reason: String,
}

/// An observation made by an information-capture node (the paper's E_i).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Camera.
    pub camera: CameraId,
    /// Class label.
    pub class_name: String,
    /// Estimated position, NWU m.
    pub position: Vec3,
    /// Confidence.
    pub score: f64,
}

/// One completed action node: π_i = (a_i, D_i).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActionRecord {
    /// When the node started, µs.
    pub t_start_us: u64,
    /// When it completed or was halted, µs.
    pub t_end_us: u64,
    /// Node uid in the instantiated tree.
    pub uid: u32,
    /// Node definition path (edit-language format).
    pub path: String,
    /// Node ID, e.g. `MoveForward`.
    pub node_id: String,
    /// Port values as resolved when the node started.
    #[serde(default)]
    pub ports: BTreeMap<String, String>,
    /// Completion status.
    pub status: ActionStatus,
    /// Pose at completion.
    pub pose: Pose,
    /// Pose at start.
    #[serde(default)]
    pub start_pose: Pose,
    /// Failure tag, when `status` is not success.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<FailureTag>,
    /// Observations (information-capture nodes).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub observations: Vec<Observation>,
}

/// A node status transition (all nodes, not only actions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransitionRecord {
    /// Time, µs.
    pub t_us: u64,
    /// Node uid.
    pub uid: u32,
    /// Node definition path.
    pub path: String,
    /// Node ID.
    pub node_id: String,
    /// Old status (`IDLE`, `RUNNING`, `SUCCESS`, `FAILURE`, `SKIPPED`).
    pub from: String,
    /// New status.
    pub to: String,
}

/// How the flight ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightEnd {
    /// Time, µs.
    pub t_us: u64,
    /// Final tree status (`SUCCESS`, `FAILURE`, or `HALTED`).
    pub tree_status: String,
    /// Why the flight ended (tree finished, crash, time limit, link lost …).
    pub reason: String,
    /// True if the vehicle crashed.
    #[serde(default)]
    pub crashed: bool,
}

/// One line of the JSON-lines flight log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum LogRecord {
    /// The header (first line).
    Header(FlightHeader),
    /// A telemetry sample.
    Telemetry(TelemetrySample),
    /// A completed action.
    Action(ActionRecord),
    /// An event.
    Event(FlightEvent),
    /// A node status transition.
    Transition(TransitionRecord),
    /// The end of the flight.
    End(FlightEnd),
}

/// A whole flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightLog {
    /// Header.
    pub header: FlightHeader,
    /// Full-rate telemetry, in time order.
    pub telemetry: Vec<TelemetrySample>,
    /// Completed actions, in completion order.
    pub actions: Vec<ActionRecord>,
    /// Events, in time order.
    pub events: Vec<FlightEvent>,
    /// Node transitions (may be empty when not recorded).
    #[serde(default)]
    pub transitions: Vec<TransitionRecord>,
    /// End record; `None` for a log cut short.
    pub end: Option<FlightEnd>,
}

/// Errors reading a flight log.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FlightLogError {
    /// I/O failure.
    #[error("reading flight log: {0}")]
    Io(#[from] std::io::Error),
    /// A line that is not a valid record.
    #[error("flight log line {line}: {message}")]
    BadLine {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The first record is not a header, or the log is empty.
    #[error("flight log line {line}: expected a header record first")]
    MissingHeader {
        /// 1-based line number of the offending record (1 for an empty log).
        line: usize,
    },
    /// The schema version is newer than this build understands.
    #[error("flight log schema version {found} is newer than supported ({supported})")]
    NewerSchema {
        /// Version found.
        found: u32,
        /// Version supported.
        supported: u32,
    },
}

impl FlightLog {
    /// Creates an empty log with `header`.
    pub fn new(header: FlightHeader) -> Self {
        FlightLog {
            header,
            telemetry: Vec::new(),
            actions: Vec::new(),
            events: Vec::new(),
            transitions: Vec::new(),
            end: None,
        }
    }

    /// All records in time order (header first, end last), as written.
    pub fn records(&self) -> Vec<LogRecord> {
        let mut timed: Vec<(u64, u8, LogRecord)> = Vec::with_capacity(
            self.telemetry.len() + self.actions.len() + self.events.len() + self.transitions.len(),
        );
        for t in &self.telemetry {
            timed.push((t.t_us, 0, LogRecord::Telemetry(*t)));
        }
        for e in &self.events {
            timed.push((e.t_us, 1, LogRecord::Event(e.clone())));
        }
        for tr in &self.transitions {
            timed.push((tr.t_us, 2, LogRecord::Transition(tr.clone())));
        }
        for a in &self.actions {
            timed.push((a.t_end_us, 3, LogRecord::Action(a.clone())));
        }
        // Stable sort keeps insertion order within one kind and time.
        timed.sort_by_key(|(t, k, _)| (*t, *k));
        let mut out = Vec::with_capacity(timed.len() + 2);
        out.push(LogRecord::Header(self.header.clone()));
        out.extend(timed.into_iter().map(|(_, _, r)| r));
        if let Some(end) = &self.end {
            out.push(LogRecord::End(end.clone()));
        }
        out
    }

    /// Writes the log as JSON lines.
    pub fn write_jsonl<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        for r in self.records() {
            serde_json::to_writer(&mut w, &r)?;
            w.write_all(b"\n")?;
        }
        w.flush()
    }

    /// The log as a JSON-lines string.
    pub fn to_jsonl_string(&self) -> String {
        let mut buf = Vec::new();
        self.write_jsonl(&mut buf)
            .expect("writing to a Vec cannot fail");
        String::from_utf8(buf).expect("serde_json writes UTF-8")
    }

    /// Reads a JSON-lines log. A missing end record is allowed (a flight cut
    /// short); a malformed line is an error naming the line, except a
    /// truncated final line, which is dropped when `allow_truncated_tail`.
    pub fn read_jsonl<R: BufRead>(
        r: R,
        allow_truncated_tail: bool,
    ) -> Result<Self, FlightLogError> {
        let lines: Vec<String> = r.lines().collect::<Result<_, _>>()?;
        let mut log: Option<FlightLog> = None;
        let n = lines.len();
        for (i, line) in lines.iter().enumerate() {
            let lineno = i + 1;
            if line.trim().is_empty() {
                continue;
            }
            let rec: LogRecord = match serde_json::from_str(line) {
                Ok(r) => r,
                Err(e) => {
                    if allow_truncated_tail && lineno == n && log.is_some() && e.is_eof() {
                        break;
                    }
                    return Err(FlightLogError::BadLine {
                        line: lineno,
                        message: e.to_string(),
                    });
                }
            };
            match (rec, log.as_mut()) {
                (LogRecord::Header(h), None) => {
                    if h.schema_version > FLIGHT_LOG_SCHEMA_VERSION {
                        return Err(FlightLogError::NewerSchema {
                            found: h.schema_version,
                            supported: FLIGHT_LOG_SCHEMA_VERSION,
                        });
                    }
                    log = Some(FlightLog::new(h));
                }
                (_, None) => return Err(FlightLogError::MissingHeader { line: lineno }),
                (LogRecord::Header(_), Some(_)) => {
                    return Err(FlightLogError::BadLine {
                        line: lineno,
                        message: "a second header record".into(),
                    })
                }
                (LogRecord::Telemetry(t), Some(l)) => l.telemetry.push(t),
                (LogRecord::Action(a), Some(l)) => l.actions.push(a),
                (LogRecord::Event(e), Some(l)) => l.events.push(e),
                (LogRecord::Transition(t), Some(l)) => l.transitions.push(t),
                (LogRecord::End(e), Some(l)) => l.end = Some(e),
            }
        }
        log.ok_or(FlightLogError::MissingHeader { line: 1 })
    }

    /// Reads a JSON-lines log from a file.
    pub fn read_file(path: &std::path::Path) -> Result<Self, FlightLogError> {
        let f = std::fs::File::open(path)?;
        Self::read_jsonl(std::io::BufReader::new(f), true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::events::EventKind;

    fn sample() -> FlightLog {
        let mut log = FlightLog::new(FlightHeader {
            schema_version: FLIGHT_LOG_SCHEMA_VERSION,
            task_id: Some("T01".into()),
            instruction: Some("fly".into()),
            seed: 7,
            plan_xml: "<root BTCPP_format=\"4\"/>".into(),
            profile: "indoor".into(),
            vehicle: "sim".into(),
            envelope: "monitor".into(),
            start: Start::default(),
            briefing: Briefing::default(),
            world: Scene::default(),
            telemetry_period_us: 20_000,
        });
        for i in 0..3u64 {
            log.telemetry.push(TelemetrySample {
                t_us: i * 20_000,
                position: Vec3::new(i as f64, 0.0, 1.0),
                velocity: Vec3::ZERO,
                yaw_deg: 0.0,
                roll_deg: 0.0,
                pitch_deg: 0.0,
                armed: true,
                mode: FlightMode::Offboard,
                landed: LandedState::InAir,
                truth: None,
            });
        }
        log.events.push(FlightEvent {
            t_us: 20_000,
            kind: EventKind::Takeoff {
                position: Vec3::ZERO,
            },
        });
        log.end = Some(FlightEnd {
            t_us: 40_000,
            tree_status: "SUCCESS".into(),
            reason: "tree finished".into(),
            crashed: false,
        });
        log
    }

    #[test]
    fn roundtrip_jsonl() {
        let log = sample();
        let s = log.to_jsonl_string();
        let back = FlightLog::read_jsonl(s.as_bytes(), false).unwrap();
        assert_eq!(back, log);
        assert_eq!(back.to_jsonl_string(), s);
    }

    #[test]
    fn truncated_tail_and_bad_line() {
        let s = sample().to_jsonl_string();
        let cut = &s[..s.len() - 10];
        let back = FlightLog::read_jsonl(cut.as_bytes(), true).unwrap();
        assert!(back.end.is_none());
        let err = FlightLog::read_jsonl(cut.as_bytes(), false).unwrap_err();
        assert!(
            matches!(err, FlightLogError::BadLine { line: 6, .. }),
            "{err}"
        );
        let bad = s.replacen("\"telemetry\"", "\"telemetri\"", 1);
        let err = FlightLog::read_jsonl(bad.as_bytes(), true).unwrap_err();
        assert!(err.to_string().contains("line 2"), "{err}");
    }

    #[test]
    fn header_must_come_first() {
        let s = sample().to_jsonl_string();
        let body: String = s.lines().skip(1).map(|l| format!("{l}\n")).collect();
        let err = FlightLog::read_jsonl(body.as_bytes(), true).unwrap_err();
        assert!(matches!(err, FlightLogError::MissingHeader { line: 1 }));
    }
}
