//! Error types of the crate.

use std::path::PathBuf;

use srdrone_bt::validate::Diagnostic;

/// A hardware profile could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProfileError {
    /// The file could not be read.
    #[error("{}: cannot read profile: {message}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// OS error.
        message: String,
    },
    /// The TOML is malformed, or a field is wrong.
    #[error("{}:{line}: field `{field}`: {message}", path.display())]
    Invalid {
        /// File (or `<builtin:NAME>`).
        path: PathBuf,
        /// 1-based line (0 when unknown).
        line: usize,
        /// Field concerned (dotted path; empty when unknown).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// No profile of that name.
    #[error("unknown hardware profile `{name}` (known: {known})")]
    Unknown {
        /// Requested name.
        name: String,
        /// Known names, comma separated.
        known: String,
    },
}

/// Flying a plan failed before or outside the flight itself. Plan-level
/// failures during the flight are not errors: they are in the flight log.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExecError {
    /// The plan XML did not parse.
    #[error("plan does not parse: {0}")]
    Parse(#[from] srdrone_bt::parse::ParseError),
    /// The plan does not validate against the profile's manifest (no flight).
    #[error("plan is invalid for profile `{profile}`: {}", summary(.diagnostics))]
    Invalid {
        /// Profile name.
        profile: String,
        /// Every error (and warning) found.
        diagnostics: Vec<Diagnostic>,
    },
    /// The tree could not be built.
    #[error("plan cannot be built: {0}")]
    Build(#[from] srdrone_bt::BuildError),
    /// The hardware profile is bad or unknown.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The simulator refused the task's world or start.
    #[error("simulator: {0}")]
    Sim(#[from] srdrone_sim::SimError),
    /// A bad option.
    #[error("bad option: {0}")]
    Options(String),
}

fn summary(d: &[Diagnostic]) -> String {
    let errs: Vec<String> = d
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.to_string())
        .collect();
    errs.join("; ")
}
