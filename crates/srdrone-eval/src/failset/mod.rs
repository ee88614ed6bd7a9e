//! The labelled plan-level failure set.
//!
//! # Storage (`data/failset/`)
//!
//! * `labels.jsonl`: one [`FlightLabel`] per line (JSON), in generation
//!   order;
//! * `logs/<flight_id>.jsonl`: the flight log of each label (the flight
//!   recorder's JSON lines), rebuilt from the seeds by the generator;
//! * `README.md`: how the set was made.
//!
//! Labels are by construction: a flawed flight's plan is a correct
//! reference plan with one mutation ([`mutate`]), so its first wrong node
//! and cause category are known; whether it failed is the task oracle's
//! verdict. Flights of unmodified reference plans that pass their oracle
//! are the successful negatives.

mod category;
pub mod gen;
pub mod metrics;
pub mod mutate;

use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use srdrone_bt::edit::EditOp;

use crate::error::EvalError;

pub use category::{categories_named, CauseCategory};
pub use metrics::{score, BenchReport, Score};
pub use mutate::{Mutation, MutationOp};

/// Name of the label file inside a failure-set directory.
pub const LABELS_FILE: &str = "labels.jsonl";
/// Name of the log directory inside a failure-set directory.
pub const LOGS_DIR: &str = "logs";

/// How a flawed plan was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MutationLabel {
    /// The operator.
    pub operator: MutationOp,
    /// What it changed, in words.
    pub description: String,
    /// The edits that turn the reference plan into the flown one.
    pub edits: Vec<EditOp>,
}

/// The label of one flight of the failure set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightLabel {
    /// Unique id, e.g. `T03-ref1-straight_to_target-2-s4`.
    pub flight_id: String,
    /// Task id.
    pub task: String,
    /// World seed.
    pub seed: u64,
    /// Reference plan name the flight derives from.
    pub plan: String,
    /// The flown tree (XML).
    pub plan_xml: String,
    /// The mutation (`None` for an unmodified reference plan).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mutation: Option<MutationLabel>,
    /// The oracle's verdict: true when the flight failed its task.
    pub failed_by_oracle: bool,
    /// The oracle's reason.
    pub oracle_reason: String,
    /// Path of the first wrong node in the flown tree (for Loc), for
    /// failed flights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_wrong_node: Option<String>,
    /// Cause category (for Exp), for failed flights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cause: Option<CauseCategory>,
    /// Flight log, relative to the set's directory.
    pub log: String,
}

impl FlightLabel {
    /// The log's path inside `dir`.
    pub fn log_path(&self, dir: &Path) -> PathBuf {
        dir.join(&self.log)
    }
}

/// Reads `labels.jsonl` of a failure-set directory (a bad line is an error
/// naming it).
pub fn read_labels(dir: &Path) -> Result<Vec<FlightLabel>, EvalError> {
    let path = dir.join(LABELS_FILE);
    let f = std::fs::File::open(&path).map_err(|source| EvalError::Io {
        path: path.clone(),
        source,
    })?;
    let mut out = Vec::new();
    for (i, line) in std::io::BufReader::new(f).lines().enumerate() {
        let line = line.map_err(|source| EvalError::Io {
            path: path.clone(),
            source,
        })?;
        if line.trim().is_empty() {
            continue;
        }
        let l: FlightLabel = serde_json::from_str(&line).map_err(|e| EvalError::BadRecord {
            path: path.clone(),
            line: i + 1,
            message: e.to_string(),
        })?;
        out.push(l);
    }
    Ok(out)
}

/// Writes `labels.jsonl` (replacing it).
pub fn write_labels(dir: &Path, labels: &[FlightLabel]) -> Result<(), EvalError> {
    let path = dir.join(LABELS_FILE);
    let io = |source| EvalError::Io {
        path: path.clone(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(io)?;
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
    for l in labels {
        let s = serde_json::to_string(l).map_err(|e| EvalError::BadRecord {
            path: path.clone(),
            line: 0,
            message: e.to_string(),
        })?;
        writeln!(f, "{s}").map_err(io)?;
    }
    f.flush().map_err(io)
}

/// Reads a label's flight log.
pub fn read_log(dir: &Path, label: &FlightLabel) -> Result<srdrone_msg::FlightLog, EvalError> {
    let path = label.log_path(dir);
    srdrone_msg::FlightLog::read_file(&path).map_err(|source| EvalError::FlightLog { path, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_roundtrip_and_bad_line() {
        let dir = tempfile::tempdir().unwrap();
        let l = FlightLabel {
            flight_id: "T01-x".into(),
            task: "T01".into(),
            seed: 3,
            plan: "T01/ref".into(),
            plan_xml: "<root/>".into(),
            mutation: Some(MutationLabel {
                operator: MutationOp::FlipDirection,
                description: "MoveLeft -> MoveRight".into(),
                edits: vec![EditOp::RemoveNode {
                    path: "MainTree/Sequence[0]/Land[3]".into(),
                }],
            }),
            failed_by_oracle: true,
            oracle_reason: "never came within".into(),
            first_wrong_node: Some("MainTree/Sequence[0]/MoveRight[2]".into()),
            cause: Some(CauseCategory::WrongDirection),
            log: "logs/T01-x.jsonl".into(),
        };
        write_labels(dir.path(), &[l.clone(), l.clone()]).unwrap();
        assert_eq!(read_labels(dir.path()).unwrap(), vec![l.clone(), l]);
        let p = dir.path().join(LABELS_FILE);
        let mut s = std::fs::read_to_string(&p).unwrap();
        s.push_str("{\"flight_id\": 1}\n");
        std::fs::write(&p, s).unwrap();
        let e = read_labels(dir.path()).unwrap_err();
        assert!(matches!(e, EvalError::BadRecord { line: 3, .. }), "{e}");
    }
}
