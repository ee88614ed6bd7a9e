//! srdrone-eval: judge a whole flight, not its last frame.
//!
//! This crate reads flight logs, never vehicles. It holds:
//!
//! * task files ([`load_task`], [`load_tasks_dir`]) and the task
//!   **oracles** ([`oracle::check`] → [`OracleVerdict`]), the benchmark's
//!   ground truth, one [`oracle::Criterion`] type per success-criterion kind;
//! * the paper's **action-centric trace** Π ([`Trace`], [`TraceStep`]);
//! * **CMSR**, the paper's Algorithm 1 ([`cmsr::narrate`] →
//!   [`SemanticTrajectory`]), computed geometrically and deterministically;
//! * the three **evaluators** ([`evaluator::Evaluator`]: continuous,
//!   final-state, raw-stream), each building its own judge input;
//! * **token accounting** ([`tokens`]);
//! * the **plan-level failure set**: labels, metrics (Det/Loc/Exp/false
//!   alarms) and mutation operators ([`failset`]).
//!
//! # Example
//!
//! ```
//! use srdrone_eval::{cmsr, oracle, Trace};
//! use srdrone_msg::{FlightHeader, FlightLog, FLIGHT_LOG_SCHEMA_VERSION};
//!
//! let task = srdrone_eval::parse_task(r#"
//!     id = "T00"
//!     title = "reach"
//!     category = "path_planning"
//!     instruction = "Fly to (1, 0)."
//!     profile = "indoor-px4"
//!     [[success]]
//!     kind = "reach"
//!     point = [1.0, 0.0]
//!     tolerance_m = 0.3
//! "#, "inline.toml").unwrap();
//! let log = FlightLog::new(FlightHeader {
//!     schema_version: FLIGHT_LOG_SCHEMA_VERSION,
//!     task_id: Some("T00".into()),
//!     instruction: Some(task.instruction.clone()),
//!     seed: 0,
//!     plan_xml: String::new(),
//!     profile: "indoor-px4".into(),
//!     vehicle: "none".into(),
//!     envelope: "monitor".into(),
//!     start: Default::default(),
//!     briefing: task.briefing.clone(),
//!     world: Default::default(),
//!     telemetry_period_us: 20_000,
//! });
//! // An empty flight never reaches the point.
//! let verdict = oracle::check(&task, &log);
//! assert!(!verdict.success);
//! let sem = cmsr::narrate(&Trace::from_log(&log), &log);
//! assert!(sem.text().contains("landed"));
//! ```

#![deny(missing_docs)]

pub mod cmsr;
pub mod critical;
mod error;
pub mod evaluator;
pub mod failset;
mod flight;
pub mod geom;
pub mod oracle;
pub mod paths;
pub mod synthetic;
mod taskfile;
pub mod tokens;
mod trace;

pub use cmsr::{SemLine, SemanticTrajectory};
pub use error::{EvalError, TaskError};
pub use flight::{FlightView, Sample};
pub use oracle::{CriterionResult, OracleVerdict};
pub use taskfile::{load_task, load_tasks_dir, parse_task};
pub use trace::{NodeClass, Trace, TraceStep};
