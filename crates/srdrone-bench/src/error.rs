//! Errors of the harness.

use std::path::PathBuf;

/// What can go wrong before or around episodes (an episode's own failures
/// are results, not errors).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// An unknown method name.
    #[error("unknown method `{given}`; valid methods: {}", valid.join(", "))]
    UnknownMethod {
        /// What was given.
        given: String,
        /// The valid names.
        valid: Vec<&'static str>,
    },
    /// An unknown task id.
    #[error("unknown task `{given}`; valid tasks: {}", valid.join(", "))]
    UnknownTask {
        /// What was given.
        given: String,
        /// The valid ids.
        valid: Vec<String>,
    },
    /// A task file could not be loaded.
    #[error(transparent)]
    Task(#[from] srdrone_eval::TaskError),
    /// A task's profile could not be resolved.
    #[error("task {task}: profile: {source}")]
    Profile {
        /// Task id.
        task: String,
        /// The cause.
        source: srdrone_drone::ProfileError,
    },
    /// Reading or writing a file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A malformed line in the results store.
    #[error("{}:{line}: bad result line: {message}", path.display())]
    Store {
        /// The store file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The experience base failed.
    #[error("experience base: {0}")]
    Experience(#[from] srdrone_refine::ExperienceError),
    /// The refinement loop failed before producing a run.
    #[error("refinement loop: {0}")]
    Loop(#[from] srdrone_refine::LoopError),
    /// Bad options.
    #[error("{0}")]
    Options(String),
}

impl BenchError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        BenchError::Io {
            path: path.into(),
            source,
        }
    }
}
