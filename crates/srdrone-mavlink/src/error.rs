//! Errors of the MAVLink backend.

/// What can go wrong opening or serving a MAVLink link.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MavlinkError {
    /// The connection URL does not parse.
    #[error("bad MAVLink URL `{url}`: {reason}")]
    BadUrl {
        /// The URL as given.
        url: String,
        /// What is wrong.
        reason: String,
    },
    /// Opening the transport failed.
    #[error("cannot open MAVLink link `{url}`: {reason}")]
    Io {
        /// The URL.
        url: String,
        /// The OS error.
        reason: String,
    },
    /// No autopilot heartbeat arrived in time.
    #[error("no autopilot on `{url}`: {reason}")]
    NoAutopilot {
        /// The URL.
        url: String,
        /// What was (not) heard.
        reason: String,
    },
    /// A feature this build does not support.
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// Bad options.
    #[error("bad option: {0}")]
    Options(String),
}
