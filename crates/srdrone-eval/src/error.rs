//! Error types of srdrone-eval.

use std::path::PathBuf;

/// A task file that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TaskError {
    /// The file or directory could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// File or directory.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// The TOML is malformed or does not match the task schema.
    #[error("{}:{line}:{column}: {}{message}", path.display(), field.as_ref().map(|f| format!("field `{f}`: ")).unwrap_or_default())]
    Parse {
        /// File.
        path: PathBuf,
        /// 1-based line (0 when unknown).
        line: usize,
        /// 1-based column (0 when unknown).
        column: usize,
        /// Dotted key path of the offending field, e.g. `success[1].tolerance_m`.
        field: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// The task parses but is inconsistent (e.g. a criterion names an
    /// unknown object, a tolerance is not positive).
    #[error("{}:{line}: field `{field}`: {message}", path.display())]
    Invalid {
        /// File.
        path: PathBuf,
        /// 1-based line of the field (0 when unknown).
        line: usize,
        /// Dotted key path.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// Two task files define the same id.
    #[error("{}: task id {id} is also defined in {}", path.display(), other.display())]
    DuplicateId {
        /// The later file.
        path: PathBuf,
        /// The id.
        id: String,
        /// The earlier file.
        other: PathBuf,
    },
}

/// Errors of the evaluation pipeline (reading logs, judging, failure set).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// A flight log could not be read (the message names the line).
    #[error("{}: {source}", path.display())]
    FlightLog {
        /// File.
        path: PathBuf,
        /// Cause (names the line).
        source: srdrone_msg::FlightLogError,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A line of a JSON-lines data file is malformed.
    #[error("{}:{line}: {message}", path.display())]
    BadRecord {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A plan could not be parsed or mutated.
    #[error("plan: {0}")]
    Plan(String),
    /// The reasoner failed to judge.
    #[error("judge: {0}")]
    Judge(String),
    /// A task file problem.
    #[error(transparent)]
    Task(#[from] TaskError),
}
