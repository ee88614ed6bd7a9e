//! Errors of every reasoner, and the machine-readable issue type used in
//! repair prompts.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::types::{CallRecord, Role};

/// One machine-readable problem with a reply, a tree or an edit: what the
/// repair prompt shows the reasoner, and what error messages list.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ValidationIssue {
    /// Short stable code, e.g. `unknown_node`, `missing_port`, `json_syntax`,
    /// `schema`, `not_allowed`.
    pub code: String,
    /// Human-readable description of the problem.
    pub message: String,
    /// Where: a node path (`MainTree/Sequence[0]/TakeOff[0]`) or a JSON
    /// pointer into the reply (`/experiences/0/edits/1`), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// 1-based line in the tree XML, if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
}

impl ValidationIssue {
    /// An issue with a code and a message, at no particular place.
    pub fn new(code: impl Into<String>, message: impl Into<String>) -> Self {
        ValidationIssue {
            code: code.into(),
            message: message.into(),
            path: None,
            line: None,
        }
    }

    /// The same issue located at `path`.
    pub fn at(mut self, path: impl Into<String>) -> Self {
        self.path = Some(path.into());
        self
    }

    /// The same issue located at `line`.
    pub fn on_line(mut self, line: u32) -> Self {
        self.line = Some(line);
        self
    }
}

impl fmt::Display for ValidationIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}]", self.code)?;
        if let Some(p) = &self.path {
            write!(f, " at {p}")?;
        }
        if let Some(l) = self.line {
            write!(f, " (line {l})")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Formats a list of issues on one line (for error messages).
pub(crate) fn issues_summary(issues: &[ValidationIssue]) -> String {
    match issues {
        [] => "no details".to_string(),
        [one] => one.to_string(),
        [first, rest @ ..] => format!("{first} (and {} more)", rest.len()),
    }
}

/// Everything that can go wrong in a reasoner call. Every variant says what
/// and where; none of them carries an API key.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum ReasonerError {
    /// A spec string (`--llm`, `SRDRONE_LLM`) that cannot be used.
    #[error("bad reasoner spec `{spec}`: {reason}")]
    Spec {
        /// The spec as given.
        spec: String,
        /// What is wrong, including the valid forms.
        reason: String,
    },
    /// `offline` was requested but the binary did not link the offline
    /// reasoner (no [`crate::SpecContext::offline`] hook).
    #[error("offline reasoner not linked: this build has no offline reasoner (spec `offline`)")]
    OfflineNotLinked,
    /// A cloud provider needs a key that is not in the environment.
    #[error("no API key for `{spec}`: set {env} (or SRDRONE_API_KEY) in the environment")]
    MissingKey {
        /// The spec string.
        spec: String,
        /// The environment variable that would hold the key.
        env: String,
    },
    /// The provider could not be reached or kept failing (after the bounded
    /// retries), or answered with a non-retryable HTTP error.
    #[error("{role} call to {endpoint} failed after {attempts} attempt(s){}: {message}",
        .status.map(|s| format!(" (HTTP {s})")).unwrap_or_default())]
    Provider {
        /// Which role made the call.
        role: Role,
        /// The endpoint URL (never with a key in it).
        endpoint: String,
        /// HTTP requests made, retries included.
        attempts: u32,
        /// The last HTTP status, if a response arrived.
        status: Option<u16>,
        /// What went wrong.
        message: String,
        /// What the call had already spent when it failed (earlier
        /// attempts of the same call), if anything.
        spent: Option<Box<CallRecord>>,
    },
    /// The replies stayed unusable (not JSON, wrong shape, disallowed
    /// values) after the bounded repairs.
    #[error("invalid {role} reply after {attempts} attempt(s): {}", issues_summary(.issues))]
    InvalidReply {
        /// Which role.
        role: Role,
        /// Replies requested (1 + repairs).
        attempts: u32,
        /// Problems with the last reply.
        issues: Vec<ValidationIssue>,
        /// The last reply text (for reports).
        last_reply: String,
        /// What the call spent (all its attempts).
        spent: Option<Box<CallRecord>>,
    },
    /// The plan stayed invalid for the caller's validator after the bounded
    /// repairs (see [`crate::plan_with_repair`]).
    #[error("plan still invalid after {attempts} attempt(s): {}", issues_summary(.issues))]
    InvalidPlan {
        /// Plans requested (1 + repairs).
        attempts: u32,
        /// Problems with the last plan.
        issues: Vec<ValidationIssue>,
        /// The last plan's XML.
        last_xml: String,
    },
    /// The edits stayed unusable for the caller's validator after the
    /// bounded repairs (see [`crate::modify_with_repair`]).
    #[error("modification still rejected after {attempts} attempt(s): {}", issues_summary(.issues))]
    InvalidModification {
        /// Modifications requested (1 + repairs).
        attempts: u32,
        /// Problems with the last modification.
        issues: Vec<ValidationIssue>,
    },
    /// Replay found no recorded exchange for a request.
    #[error("replay {file}: no recorded {role} exchange for request {key} (the run asked something the recording does not contain; first words of the prompt: {preview:?})")]
    ReplayMissing {
        /// The recording file.
        file: String,
        /// Role of the request.
        role: Role,
        /// Request key (FNV-1a 64 of the rendered request).
        key: String,
        /// The start of the last user message.
        preview: String,
    },
    /// A recording file that cannot be read or written.
    #[error("recording {file}: {message}")]
    Recording {
        /// The file.
        file: String,
        /// What went wrong (with line number when reading).
        message: String,
    },
    /// A prompt template failed to render.
    #[error("prompt template `{name}`: {message}")]
    Template {
        /// Template name.
        name: String,
        /// Renderer message.
        message: String,
    },
    /// A reasoner declined to answer (e.g. the offline reasoner: "cannot
    /// plan: …").
    #[error("cannot {role}: {reason}")]
    Declined {
        /// Which role.
        role: Role,
        /// Why.
        reason: String,
    },
    /// The reasoner does not implement this role.
    #[error("{role} is not supported by {reasoner}")]
    Unsupported {
        /// Which role.
        role: Role,
        /// Which reasoner.
        reasoner: String,
    },
    /// The scripted test double ran out of replies or got an unexpected role.
    #[error("scripted reasoner: {0}")]
    Script(String),
}

impl ReasonerError {
    /// The accounting of the attempts a failed call had already made (so
    /// their tokens are still counted), if any.
    pub fn spent(&self) -> Option<&CallRecord> {
        match self {
            ReasonerError::Provider { spent, .. } | ReasonerError::InvalidReply { spent, .. } => {
                spent.as_deref()
            }
            _ => None,
        }
    }
}
