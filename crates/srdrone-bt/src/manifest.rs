//! Node manifests: the typed, static declaration of every node a factory
//! knows (ID, kind, ports with types, descriptions, units and ranges).
//!
//! A [`Manifest`] is the single source for validation, for the Groot2
//! `TreeNodesModel` export and for the node documentation an LLM planner
//! reads. It is plain data (serde), so it can be saved as JSON
//! (`srdrone bt nodes --format json`) and loaded again (`--nodes MANIFEST`).

use serde::{Deserialize, Serialize};

/// The category of a node, as in BehaviorTree.CPP's `NodeType`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// A leaf that acts (may return RUNNING).
    Action,
    /// A leaf that checks (never RUNNING).
    Condition,
    /// A node with one or more children.
    Control,
    /// A node with exactly one child.
    Decorator,
    /// A reference to another `<BehaviorTree>`.
    SubTree,
}

/// Direction of a port.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PortDirection {
    /// Read by the node.
    Input,
    /// Written by the node.
    Output,
    /// Read and written.
    InOut,
}

/// Declaration of one port of a node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PortModel {
    /// Port name (the XML attribute name).
    pub name: String,
    /// Direction.
    pub direction: PortDirection,
    /// Type name, e.g. `int`, `double`, `bool`, `std::string`, `Position3D`.
    /// `AnyTypeAllowed` (or empty) accepts any type.
    pub type_name: String,
    /// Human-readable description (shown to LLM planners).
    #[serde(default)]
    pub description: String,
    /// Default value as text, used when the attribute is absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default: Option<String>,
    /// Unit of the value (e.g. `m`, `deg`, `m/s`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Inclusive valid range of numeric values (each component for
    /// vector types), if restricted. This is how hardware profiles narrow
    /// the action space.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<(f64, f64)>,
    /// Value format for structured types, e.g. `"x;y;z"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
}

/// Declaration of one node type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeModel {
    /// Registration ID (`Sequence`, `FlyToCoordinates`, …).
    pub id: String,
    /// Category.
    pub kind: NodeKind,
    /// What the node does (shown to LLM planners).
    #[serde(default)]
    pub description: String,
    /// Declared ports.
    #[serde(default)]
    pub ports: Vec<PortModel>,
    /// True for nodes built into the engine (controls, decorators, leaves
    /// such as `Script`); false for application nodes.
    #[serde(default)]
    pub builtin: bool,
}

impl NodeModel {
    /// The port declaration named `name`, if any.
    pub fn port(&self, name: &str) -> Option<&PortModel> {
        self.ports.iter().find(|p| p.name == name)
    }
}

/// The set of node types a factory (or a hardware profile) provides.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Node models, in registration order.
    pub nodes: Vec<NodeModel>,
}

impl Manifest {
    /// The node model registered as `id`, if any.
    pub fn node(&self, id: &str) -> Option<&NodeModel> {
        self.nodes.iter().find(|n| n.id == id)
    }

    /// Only the application (non-built-in) nodes.
    pub fn application_nodes(&self) -> impl Iterator<Item = &NodeModel> {
        self.nodes.iter().filter(|n| !n.builtin)
    }
}
