//! srdrone-offline: the embedded **offline (rule-based)** reasoner. It plans,
//! judges and reflects with no network and no model, so `srdrone run` and
//! `srdrone demo` work on a fresh machine and the tests have a fast,
//! deterministic reasoner. It is never passed off as an LLM: its label and
//! model name are [`MODEL_NAME`].
//!
//! Main types:
//! - [`planner::plan`]: instruction + [`SceneKnowledge`] + [`Manifest`] →
//!   [`Plan`] (BehaviorTree.CPP v4 XML with a comment on every step), through
//!   the instruction parser [`intent::parse_instruction`] ([`MissionIntent`]);
//! - [`geometry::shortest_safe_path`]: the detour around no-fly zones
//!   (visibility graph over grown polygons);
//!
//! ```
//! use srdrone_offline::{fixtures, plan, PlanOptions, SceneKnowledge};
//! let k = SceneKnowledge::from_briefing_text(
//!     "The target point is at (4, 1). A no-fly zone covers x from 1 to 2 m and y from 0 to 3 m.",
//! );
//! let p = plan(
//!     "Avoid No-Fly zones and proceed to the target point",
//!     &k,
//!     &fixtures::reference_manifest(),
//!     &PlanOptions::default(),
//! )
//! .unwrap();
//! assert!(p.xml.contains("<FlyToCoordinates coordinates=\"4;1;1.5\"/>"));
//! assert!(p.xml.contains("Detour corner 1"));
//! ```
//!
//! [`Manifest`]: srdrone_bt::manifest::Manifest

#![deny(missing_docs)]

pub mod error;
pub mod fixtures;
pub mod geometry;
pub mod intent;
pub mod judge;
pub mod knowledge;
pub mod planner;
pub mod reasoner;
pub mod reflect;
mod route;
pub mod xml;

pub use error::OfflineError;
pub use intent::{parse_instruction, MissionIntent, Step};
pub use knowledge::{render_briefing, SceneKnowledge};
pub use planner::{plan, Plan, PlanOptions};
pub use reasoner::OfflineReasoner;

/// The offline reasoner's label and model name in every report.
pub const MODEL_NAME: &str = "offline (rule-based)";
