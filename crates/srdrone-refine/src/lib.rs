//! srdrone-refine: the self-refinement loop (under construction).
//!
//! * [`experience`]: the experience base ([`ExperienceBase`]).

#![deny(missing_docs)]

pub mod experience;

pub use experience::{ExperienceBase, ExperienceError};
