//! srdrone-bench: the benchmark harness — SRDrone, its ablations and the
//! baselines (ChatFly, LLM-Planner-HLP, LLM-Planner, REFLECT) on the same
//! executor, node set, instructions, seeds and attempt budget.
//!
//! Main types:
//! * [`Method`] (names, drivers, documented adaptations);
//! * [`BenchTask`] (a task with its mission and profile), [`load_tasks`];
//! * [`SimExecutor`] (a [`FlightExecutor`](srdrone_refine::FlightExecutor)
//!   over `srdrone_drone::fly` for one task and seed);
//! * [`run_episode`] → [`EpisodeResult`] (one line of the results store);
//! * [`run_suite`] (threads, bounded reasoner concurrency via [`Bounded`],
//!   resumable JSON-lines store [`RESULTS_FILE`]);
//! * [`metrics`] (SR as the paper's formula, curves, Wilson intervals);
//! * [`report`] (Markdown/HTML with the paper's numbers beside ours, SVG
//!   curves, flight paths, failure examples, Det/Loc/Exp);
//! * [`build_experience`] (the training pool → frozen experience base and
//!   gold plans), [`build_pool`] (gold flat plans for LLM-Planner's kNN);
//! * [`chatfly`] (MiniSpec grammar, strict parser, skill catalogue,
//!   interpreter over [`srdrone_drone::SkillSession`], prompt, BT → MiniSpec),
//!   [`baselines`] (ChatFly and LLM-Planner(-HLP) drivers, re-plans that
//!   continue the same flight), [`flat`] (flat plans, TF-IDF kNN),
//!   [`reflect`] (REFLECT's own prompts).
//!
//! ```
//! use srdrone_bench::{metrics::wilson, Method};
//! assert_eq!(Method::parse("reflect").unwrap(), Method::Reflect);
//! assert!(Method::parse("nope").unwrap_err().to_string().contains("llm-planner-hlp"));
//! let (lo, hi) = wilson(5, 10, metrics::Z95);
//! assert!(lo < 0.5 && hi > 0.5);
//! # use srdrone_bench::metrics;
//! ```

#![deny(missing_docs)]

pub mod baselines;
pub mod chatfly;
pub mod episode;
mod error;
pub mod flat;
pub mod method;
pub mod metrics;
pub mod paper;
pub mod reflect;
pub mod report;
pub mod runner;
pub mod train;

pub use episode::{
    episode_key, exec_options, explicit_failure, fly_plan, load_tasks, refly, run_episode,
    BenchTask, EpisodeEnv, EpisodeResult, FlightSummary, SimExecutor,
};
pub use error::BenchError;
pub use flat::{read_pool, PoolEntry};
pub use method::{Driver, Method};
pub use metrics::{summarise, wilson, MethodSummary, Rate};
pub use report::{failset_table, write_report, FailsetRow, ReportFiles, ReportMeta};
pub use runner::{
    read_store, run_suite, Bounded, SuiteOutcome, SuiteSpec, REASONER_ERROR, RESULTS_FILE,
};
pub use train::{build_experience, build_pool, TrainOutcome, POOL_FILE};
