//! Error types of the runtime: port access, node execution, tree building.

use std::fmt;

use crate::document::Pos;
use crate::script::ScriptError;
use crate::status::NodeStatus;

/// A port could not be read or written. Every variant names the node (its
/// full path) and the port.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PortError {
    /// The node's model does not declare the port.
    #[error("node `{node}`: port `{port}` is not declared by the node's model")]
    Undeclared {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
    },
    /// The input port is absent from the XML and has no default.
    #[error("node `{node}`: input port `{port}` is not set and has no default")]
    Missing {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
    },
    /// The port is bound to a blackboard entry that does not exist.
    #[error("node `{node}`: port `{port}`: blackboard entry `{key}` does not exist")]
    EntryNotFound {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
        /// Blackboard key.
        key: String,
    },
    /// The blackboard entry exists but holds no value yet.
    #[error("node `{node}`: port `{port}`: blackboard entry `{key}` has no value yet")]
    EntryEmpty {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
        /// Blackboard key.
        key: String,
    },
    /// The value (literal or entry) does not convert to the port type.
    #[error("node `{node}`: port `{port}`: cannot convert `{value}` to {type_name}: {reason}")]
    Conversion {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
        /// The text or value that failed.
        value: String,
        /// Requested type.
        type_name: String,
        /// Why.
        reason: String,
    },
    /// An output port is bound to a literal instead of a `{key}` (quirk Q12).
    #[error("node `{node}`: output port `{port}` is bound to the literal `{value}`; write it as `{{key}}`")]
    OutputToLiteral {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
        /// The literal.
        value: String,
    },
    /// Writing would change the type of a typed entry.
    #[error("node `{node}`: port `{port}`: entry `{key}` has type {entry_type}, cannot store a {value_type}")]
    TypeLocked {
        /// Node path.
        node: String,
        /// Port name.
        port: String,
        /// Blackboard key.
        key: String,
        /// Locked type of the entry.
        entry_type: String,
        /// Type of the rejected value.
        value_type: String,
    },
}

/// An error raised by a node while ticking (a leaf's `Err`, a bad port, a
/// script failure or a logic error of the tree).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NodeError {
    /// A port access failed.
    #[error(transparent)]
    Port(Box<PortError>),
    /// A script failed at run time.
    #[error("script error: {0}")]
    Script(String),
    /// A node returned a status its contract forbids (e.g. a sync action
    /// returning RUNNING, a child returning IDLE).
    #[error("returned {status}: {reason}")]
    InvalidStatus {
        /// The offending status.
        status: NodeStatus,
        /// Which rule it breaks.
        reason: String,
    },
    /// A structural problem found at tick time (wrong child count,
    /// impossible thresholds, …).
    #[error("{0}")]
    Logic(String),
    /// A loop ran more iterations in one tick than the limit allows.
    #[error("loop limit of {0} iterations in one tick exceeded")]
    LoopLimit(u64),
    /// An application-defined failure with a message.
    #[error("{0}")]
    Custom(String),
}

impl From<PortError> for NodeError {
    fn from(e: PortError) -> NodeError {
        NodeError::Port(Box::new(e))
    }
}

impl NodeError {
    /// An application error with a message.
    pub fn custom(msg: impl Into<String>) -> NodeError {
        NodeError::Custom(msg.into())
    }
}

/// A tick aborted with an error. It names the innermost failing node (the
/// node backtrace of BT.CPP's `NodeExecutionError`). Derefs to
/// [`TickErrorInfo`] (boxed, so that tick results stay small).
#[derive(Debug, Clone, PartialEq)]
pub struct TickError(pub Box<TickErrorInfo>);

impl std::ops::Deref for TickError {
    type Target = TickErrorInfo;
    fn deref(&self) -> &TickErrorInfo {
        &self.0
    }
}

/// The details of a [`TickError`].
#[derive(Debug, Clone, PartialEq)]
pub struct TickErrorInfo {
    /// Full path of the failing node.
    pub node: String,
    /// Registration ID of the failing node.
    pub id: String,
    /// UID of the failing node.
    pub uid: u32,
    /// What went wrong.
    pub error: NodeError,
}

impl fmt::Display for TickError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "node `{}` ({}): {}", self.node, self.id, self.error)
    }
}

impl std::error::Error for TickError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.error)
    }
}

/// Why a tree could not be built from a document.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BuildErrorKind {
    /// The requested tree ID does not exist.
    #[error("no tree with ID `{id}` (trees: {available:?})")]
    TreeNotFound {
        /// Requested ID.
        id: String,
        /// Trees in the document.
        available: Vec<String>,
    },
    /// No tree ID was given and the document does not determine one.
    #[error("cannot choose the main tree: set main_tree_to_execute or pass a tree ID (trees: {available:?})")]
    MainTreeNotSpecified {
        /// Trees in the document.
        available: Vec<String>,
    },
    /// The document contains no tree.
    #[error("the document contains no <BehaviorTree>")]
    NoTrees,
    /// An element names a node type the factory does not know.
    #[error("node `{id}` is not registered{}", suggestion.as_ref().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default())]
    UnknownNode {
        /// The unknown ID.
        id: String,
        /// Closest registered ID, if any.
        suggestion: Option<String>,
    },
    /// A `<SubTree ID>` names no tree of the document.
    #[error("SubTree ID `{id}` names no <BehaviorTree> in the document")]
    UnknownSubTree {
        /// The ID.
        id: String,
    },
    /// `<SubTree>` without `ID`.
    #[error("<SubTree> has no ID attribute")]
    SubTreeWithoutId,
    /// A SubTree includes itself.
    #[error("recursive SubTree: {}", chain.join(" -> "))]
    RecursiveSubTree {
        /// The chain of tree IDs ending with the repeated one.
        chain: Vec<String>,
    },
    /// An attribute that is a port name is not declared by the model.
    #[error("port `{port}` is not declared by `{id}`{}", if declared.is_empty() { "; it declares no ports".to_string() } else { format!("; declared: {}", declared.join(", ")) })]
    UnknownPort {
        /// Node ID.
        id: String,
        /// The attribute.
        port: String,
        /// Declared port names.
        declared: Vec<String>,
    },
    /// A literal does not convert to the port's type.
    #[error("port `{port}`: `{value}` cannot be converted to {type_name}: {reason}")]
    BadLiteral {
        /// Port.
        port: String,
        /// The literal.
        value: String,
        /// Port type.
        type_name: String,
        /// Why.
        reason: String,
    },
    /// Wrong number of children.
    #[error("`{id}` must have {expected} child(ren), has {found}")]
    ChildCount {
        /// Node ID.
        id: String,
        /// Expected count, in words.
        expected: String,
        /// Actual count.
        found: usize,
    },
    /// A script attribute or port does not parse.
    #[error("script in `{attr}`: {error}")]
    Script {
        /// The attribute holding the script.
        attr: String,
        /// The parse error.
        error: ScriptError,
    },
    /// Two strongly typed ports of different types use one blackboard key
    /// (type rule 7).
    #[error("blackboard key `{key}` was first used with type [{first}] and later with type [{second}] (port `{port}`)")]
    PortTypeConflict {
        /// Key.
        key: String,
        /// First type.
        first: String,
        /// Conflicting type.
        second: String,
        /// The port that conflicts.
        port: String,
    },
    /// A SubTree model port has no default and is not remapped.
    #[error("SubTree `{id}`: port `{port}` has no default and is not remapped (use _autoremap or set it)")]
    SubTreePortNotRemapped {
        /// Subtree ID.
        id: String,
        /// Port.
        port: String,
    },
    /// Two SubTree instances have the same path.
    #[error("duplicate SubTree instance path `{path}`; give the instances distinct `name`s")]
    DuplicatePath {
        /// The path.
        path: String,
    },
    /// An output port is bound to a literal (strict mode, quirk Q12).
    #[error("output port `{port}` is bound to the literal `{value}`; write it as `{{key}}`")]
    OutputToLiteral {
        /// Port.
        port: String,
        /// Literal.
        value: String,
    },
    /// A blackboard reference `{…}` is malformed.
    #[error("port `{port}`: malformed blackboard reference `{value}`")]
    BadReference {
        /// Port.
        port: String,
        /// Value.
        value: String,
    },
    /// A required port of a built-in node is missing or invalid.
    #[error("{0}")]
    Invalid(String),
    /// `BTCPP_format` is not 3 or 4 (strict mode, quirk Q11).
    #[error("unsupported BTCPP_format `{0}` (expected 4, or 3)")]
    Format(String),
    /// The instantiated tree is deeper than the limit.
    #[error("tree nesting deeper than {0} levels (including SubTrees)")]
    TooDeep(usize),
    /// The instantiated tree has more nodes than the limit.
    #[error("tree has more than {0} nodes (including SubTree expansions)")]
    TooManyNodes(usize),
}

/// A tree could not be built: what, where (node definition path and source
/// position).
#[derive(Debug, Clone, PartialEq)]
pub struct BuildError {
    /// What went wrong.
    pub kind: Box<BuildErrorKind>,
    /// Definition path of the node (edit-language format), or the tree ID.
    pub path: String,
    /// Source position (0:0 when unknown).
    pub pos: Pos,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.kind)
        } else if self.pos.line > 0 {
            write!(
                f,
                "{}:{}: {}: {}",
                self.pos.line, self.pos.col, self.path, self.kind
            )
        } else {
            write!(f, "{}: {}", self.path, self.kind)
        }
    }
}

impl std::error::Error for BuildError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.kind)
    }
}
