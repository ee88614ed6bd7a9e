//! The offline reasoner's errors.

/// What went wrong in the offline reasoner.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OfflineError {
    /// The instruction (or what it needs from the briefing or the profile)
    /// cannot be turned into a plan; the reason says what is missing.
    #[error("cannot plan: {reason}")]
    CannotPlan {
        /// What is missing or not understood.
        reason: String,
    },
    /// A tree given to the judge or the reflector is not valid XML.
    #[error("tree XML does not parse: {0}")]
    BadTree(String),
    /// Evidence that cannot be read (e.g. malformed JSON).
    #[error("cannot read the evidence: {0}")]
    BadEvidence(String),
}

impl OfflineError {
    /// A [`OfflineError::CannotPlan`] with `reason`.
    pub fn cannot_plan(reason: impl Into<String>) -> Self {
        OfflineError::CannotPlan {
            reason: reason.into(),
        }
    }
}
