//! srdrone-bt: a BehaviorTree.CPP-v4-compatible behavior tree engine.
//!
//! XML is read into a [`Document`] ([`parse`]), a [`Factory`] that knows
//! every built-in node plus the application's leaves builds an executable
//! [`Tree`] from it, and the tree is ticked on an injectable [`Clock`]
//! (a [`ManualClock`] in tests and simulation). Application leaves
//! implement [`SyncAction`], [`StatefulAction`] or [`Condition`] and read
//! and write typed ports through [`LeafCtx`]; port types implement
//! [`PortValue`]. Status changes stream to [`Observer`]s
//! ([`VecCollector`], [`JsonLinesWriter`]). The scripting language lives in
//! [`script`].
//!
//! Two modes ([`Mode`]): `Strict` (default) fixes the BT.CPP 4.10 quirks
//! listed in the crate README; `Compat` reproduces them.
//!
//! # Example
//!
//! ```
//! use srdrone_bt::{Factory, NodeStatus};
//!
//! let xml = r#"<root BTCPP_format="4">
//!   <BehaviorTree ID="MainTree">
//!     <Sequence>
//!       <Script code="count := 1"/>
//!       <ScriptCondition code="count == 1"/>
//!     </Sequence>
//!   </BehaviorTree>
//! </root>"#;
//! let doc = srdrone_bt::parse::parse_str(xml).unwrap();
//! let mut tree = Factory::new().build(&doc, None).unwrap();
//! assert_eq!(tree.tick_while_running(std::time::Duration::from_millis(10), 100).unwrap(),
//!            NodeStatus::Success);
//! assert_eq!(tree.blackboard().get::<i64>("count").unwrap(), 1);
//! ```

#![deny(missing_docs)]

pub mod diff;
pub mod document;
pub mod edit;
pub mod manifest;
pub mod parse;
pub mod script;
pub mod validate;
pub mod write;

mod blackboard;
mod build;
mod clock;
mod error;
mod factory;
mod leaf;
mod node;
pub(crate) mod nodes;
mod observe;
mod port;
mod status;
mod tree;
mod value;

pub use blackboard::{BlackboardError, BlackboardMut};
pub use build::{blackboard_key, CONDITION_ATTRS};
pub use clock::{Clock, ManualClock, SystemClock};
pub use document::Document;
pub use error::{BuildError, BuildErrorKind, NodeError, PortError, TickError, TickErrorInfo};
pub use factory::{Factory, NodeInit};
pub use leaf::{Condition, StatefulAction, SyncAction};
pub use manifest::{Manifest, NodeKind, NodeModel, PortDirection, PortModel};
pub use node::{LeafCtx, NodeUid};
pub use observe::{
    ChannelCollector, JsonLinesWriter, Observer, Transition, TransitionRecord, VecCollector,
};
pub use port::{NodeDecl, PortDecl};
pub use status::NodeStatus;
pub use tree::{NodeRef, RunOptions, RunSummary, TickMode, Tree};
pub use value::{CustomValue, PortValue, TypeTag, Value, ValueKind};

/// Execution mode of a tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Reproduce BehaviorTree.CPP 4.10, including its quirks (spec §16).
    Compat,
    /// Fix the quirks listed in the crate README (default).
    #[default]
    Strict,
}

impl std::str::FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Mode, String> {
        match s {
            "compat" => Ok(Mode::Compat),
            "strict" => Ok(Mode::Strict),
            _ => Err(format!("unknown mode `{s}` (compat, strict)")),
        }
    }
}

/// Options for building trees.
#[derive(Debug, Clone)]
pub struct BuildOptions {
    /// Execution mode.
    pub mode: Mode,
    /// Yield (wake-up + RUNNING) between synchronous iterations of
    /// `SequenceWithMemory`, `Repeat` and `RetryUntilSuccessful`, as BT.CPP
    /// does (quirk Q1). Default true in both modes.
    pub yield_loops: bool,
    /// Maximum nesting depth of the instantiated tree (SubTrees included).
    pub max_depth: usize,
    /// Maximum SubTree nesting.
    pub max_subtree_depth: usize,
    /// Maximum number of node instances (SubTree expansions included).
    pub max_nodes: usize,
    /// Maximum iterations of one loop within one tick, and of wake-up
    /// re-ticks within one `tick_once`.
    pub max_loop_iterations: u64,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            mode: Mode::Strict,
            yield_loops: true,
            max_depth: 512,
            max_subtree_depth: 256,
            max_nodes: 200_000,
            max_loop_iterations: 100_000,
        }
    }
}

impl BuildOptions {
    /// Defaults with the given mode.
    pub fn with_mode(mode: Mode) -> Self {
        BuildOptions {
            mode,
            ..Default::default()
        }
    }
}

/// Parsing or building failed ([`Factory::build_from_text`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The XML did not parse.
    #[error(transparent)]
    Parse(#[from] parse::ParseError),
    /// The tree could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
}
