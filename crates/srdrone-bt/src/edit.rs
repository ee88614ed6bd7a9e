//! The edit language: structured operations on a tree, addressed by node
//! path. This is the constrained strategy space of hierarchical BT
//! modification; it knows nothing of drones.
//!
//! # Node paths
//!
//! A node path names a node in a parsed document (the definition, not an
//! instance): the `<BehaviorTree>` ID followed by one segment per level,
//! each segment `NodeID[i]` where `i` is the node's index among its
//! parent's children (the tree's root element has index 0), e.g.
//! `MainTree/Sequence[0]/RetryUntilSuccessful[2]/ForwardDetectFrame[0]`.
//! A segment whose ID does not match the child at that index is an error
//! (it catches stale paths).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One edit operation. Serialised with an `op` tag, e.g.
/// `{"op":"set_port","path":"MainTree/Sequence[0]/TakeOff[0]","port":"takeoff_target","value":"0;0;1.2"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum EditOp {
    /// Set (or add) a port attribute on a node.
    SetPort {
        /// Node to change.
        path: String,
        /// Port (attribute) name.
        port: String,
        /// New value (literal or `{blackboard_key}`).
        value: String,
    },
    /// Replace a leaf by another node given as an XML fragment
    /// (children of the old node are dropped).
    ReplaceNode {
        /// Node to replace.
        path: String,
        /// XML fragment of the new node, e.g. `<MoveLeft MoveLeft_distance="1"/>`.
        xml: String,
    },
    /// Insert a subtree (XML fragment) as child `index` of `parent`
    /// (`index` may equal the child count to append).
    InsertChild {
        /// Parent control or decorator.
        parent: String,
        /// Position among the parent's children.
        index: usize,
        /// XML fragment of the new child.
        xml: String,
    },
    /// Remove a node and its subtree.
    RemoveNode {
        /// Node to remove.
        path: String,
    },
    /// Move a node (with its subtree) under another parent.
    MoveNode {
        /// Node to move.
        path: String,
        /// New parent (path taken before the move).
        new_parent: String,
        /// Index among the new parent's children after the move.
        index: usize,
    },
    /// Wrap a node in a decorator, e.g. `RetryUntilSuccessful` with
    /// `num_attempts="5"`.
    Wrap {
        /// Node to wrap.
        path: String,
        /// Decorator ID.
        decorator: String,
        /// Decorator ports.
        #[serde(default)]
        ports: BTreeMap<String, String>,
    },
    /// Remove a decorator, putting its child in its place.
    Unwrap {
        /// The decorator to remove.
        path: String,
    },
    /// Change a control node's type, keeping its children
    /// (e.g. `Sequence` → `Fallback`).
    ChangeControl {
        /// The control node.
        path: String,
        /// New control ID.
        new_id: String,
    },
    /// Replace a node and its whole subtree with an XML fragment.
    ReplaceSubtree {
        /// Root of the subtree to replace.
        path: String,
        /// XML fragment of the new subtree.
        xml: String,
    },
}
