//! srdrone-refine: the self-refinement loop (under construction).
//!
//! * [`experience`]: the experience base ([`ExperienceBase`]).

#![deny(missing_docs)]

pub mod experience;
pub mod run;
pub mod validators;

pub use experience::{ExperienceBase, ExperienceError};
pub use run::{
    run_loop, FlightExecutor, GroundTruth, IterationReport, LoopConfig, LoopContext, LoopError,
    Mission, RunReport, StopReason, TextEmbedder,
};
