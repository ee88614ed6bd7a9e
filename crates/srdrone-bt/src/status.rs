//! The status a node reports to its parent.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Status of a node (spec §1). The numeric values are those of `.btlog` and Groot2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum NodeStatus {
    /// Not started, or reset after completion. Never returned to a parent.
    #[default]
    Idle = 0,
    /// Started and not finished: the parent must tick again later.
    Running = 1,
    /// Completed successfully.
    Success = 2,
    /// Completed unsuccessfully.
    Failure = 3,
    /// Not executed (returned to the parent, never stored).
    Skipped = 4,
}

impl NodeStatus {
    /// SUCCESS or FAILURE.
    #[inline]
    pub fn is_completed(self) -> bool {
        matches!(self, NodeStatus::Success | NodeStatus::Failure)
    }

    /// Neither IDLE nor SKIPPED.
    #[inline]
    pub fn is_active(self) -> bool {
        !matches!(self, NodeStatus::Idle | NodeStatus::Skipped)
    }

    /// The BT.CPP spelling: `IDLE`, `RUNNING`, `SUCCESS`, `FAILURE`, `SKIPPED`.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeStatus::Idle => "IDLE",
            NodeStatus::Running => "RUNNING",
            NodeStatus::Success => "SUCCESS",
            NodeStatus::Failure => "FAILURE",
            NodeStatus::Skipped => "SKIPPED",
        }
    }

    /// Numeric code (0–4) as used by `.btlog` and Groot2.
    pub fn code(self) -> u8 {
        self as u8
    }
}

impl fmt::Display for NodeStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for NodeStatus {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "IDLE" => Ok(NodeStatus::Idle),
            "RUNNING" => Ok(NodeStatus::Running),
            "SUCCESS" => Ok(NodeStatus::Success),
            "FAILURE" => Ok(NodeStatus::Failure),
            "SKIPPED" => Ok(NodeStatus::Skipped),
            _ => Err(format!(
                "`{s}` is not a NodeStatus (IDLE, RUNNING, SUCCESS, FAILURE, SKIPPED)"
            )),
        }
    }
}
