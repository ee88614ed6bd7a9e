//! Errors of the simulator.

/// Errors building a simulator, a world or a scene.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A parameter is out of range or inconsistent.
    #[error("invalid simulator parameter `{name}`: {reason}")]
    BadParam {
        /// Parameter name, e.g. `physics_hz`.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// A scene object has invalid geometry.
    #[error("scene object `{object}`: {reason}")]
    BadObject {
        /// Object id.
        object: String,
        /// What is wrong.
        reason: String,
    },
    /// Two objects share an id.
    #[error("scene object id `{0}` is used twice")]
    DuplicateId(String),
    /// The start position is invalid (outside the room, inside an obstacle).
    #[error("start position {position}: {reason}")]
    BadStart {
        /// The start position.
        position: srdrone_msg::Vec3,
        /// What is wrong.
        reason: String,
    },
    /// A placement names an object that does not exist.
    #[error("hidden object `{object}`: placement avoids unknown object `{avoid}`")]
    UnknownAvoid {
        /// Object being placed.
        object: String,
        /// The unknown id.
        avoid: String,
    },
    /// Rejection sampling found no valid placement.
    #[error("hidden object `{object}`: no valid placement after {tries} tries ({reason})")]
    Placement {
        /// Object being placed.
        object: String,
        /// Number of samples drawn.
        tries: u32,
        /// The last rejection reason.
        reason: String,
    },
}
