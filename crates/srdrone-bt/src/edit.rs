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

// ---------------------------------------------------------------------------
// Node paths
// ---------------------------------------------------------------------------

use crate::document::{Document, XmlNode};

/// A parsed node path (see the module docs).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct NodePath {
    /// The `<BehaviorTree>` ID.
    pub tree: String,
    /// One `(ID, index)` per level, starting with the tree's root element
    /// (index 0).
    pub segments: Vec<(String, usize)>,
}

impl NodePath {
    /// Parses `Tree/ID[i]/ID[j]…`. At least one segment is required.
    pub fn parse(s: &str) -> Result<NodePath, EditError> {
        let bad = |why: &str| {
            EditError::new(
                EditErrorCode::BadPath,
                Some(s),
                format!("malformed node path `{s}`: {why} (expected `Tree/ID[0]/ID[i]…`)"),
            )
        };
        let mut parts = s.split('/');
        let tree = parts.next().unwrap_or("");
        if tree.is_empty() {
            return Err(bad("empty tree ID"));
        }
        let mut segments = Vec::new();
        for p in parts {
            let (id, rest) = p
                .rsplit_once('[')
                .ok_or_else(|| bad("segment without `[index]`"))?;
            let idx = rest
                .strip_suffix(']')
                .and_then(|n| n.trim().parse::<usize>().ok())
                .ok_or_else(|| bad("index is not a number"))?;
            if id.is_empty() {
                return Err(bad("empty node ID"));
            }
            segments.push((id.to_string(), idx));
        }
        if segments.is_empty() {
            return Err(bad("no node segment"));
        }
        Ok(NodePath {
            tree: tree.to_string(),
            segments,
        })
    }

    /// The parent's path (`None` for a tree root).
    pub fn parent(&self) -> Option<NodePath> {
        (self.segments.len() > 1).then(|| NodePath {
            tree: self.tree.clone(),
            segments: self.segments[..self.segments.len() - 1].to_vec(),
        })
    }

    /// The index among the parent's children.
    pub fn index(&self) -> usize {
        self.segments.last().map(|s| s.1).unwrap_or(0)
    }
}

impl std::fmt::Display for NodePath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.tree)?;
        for (id, i) in &self.segments {
            write!(f, "/{id}[{i}]")?;
        }
        Ok(())
    }
}

/// The path of child `index` (whose ID is `id`) under the node at `parent`
/// (or, with `parent` a bare tree ID, of the tree's root when `index` is 0).
pub fn child_path(parent: &str, id: &str, index: usize) -> String {
    format!("{parent}/{id}[{index}]")
}

/// Checks that `path` names a node of `doc` and returns it parsed, with the
/// IDs exactly as in the document. IDs that themselves contain `/` or `[`
/// (possible in explicit form, `<Action ID="a/b"/>`) are matched against the
/// document's actual children.
pub fn locate(doc: &Document, path: &str) -> Result<NodePath, EditError> {
    let first = NodePath::parse(path).and_then(|np| resolve_parsed(doc, &np, path).map(|_| np));
    match first {
        Ok(np) => Ok(np),
        Err(e) => locate_by_matching(doc, path).ok_or(e),
    }
}

/// Backtracking match of `path` against the document's IDs.
fn locate_by_matching(doc: &Document, path: &str) -> Option<NodePath> {
    fn walk(n: &XmlNode, rest: &str, depth: usize, out: &mut Vec<(String, usize)>) -> bool {
        if rest.is_empty() {
            return true;
        }
        let Some(rest) = rest.strip_prefix('/') else {
            return false;
        };
        if depth > crate::parse::MAX_DEPTH + 1 {
            return false;
        }
        for (i, c) in n.children.iter().enumerate() {
            let seg = format!("{}[{i}]", c.id);
            if let Some(after) = rest.strip_prefix(seg.as_str()) {
                out.push((c.id.clone(), i));
                if walk(c, after, depth + 1, out) {
                    return true;
                }
                out.pop();
            }
        }
        false
    }
    for t in &doc.trees {
        let Some(rest) = path
            .strip_prefix(t.id.as_str())
            .and_then(|r| r.strip_prefix('/'))
        else {
            continue;
        };
        let seg = format!("{}[0]", t.root.id);
        let Some(after) = rest.strip_prefix(seg.as_str()) else {
            continue;
        };
        let mut segments = vec![(t.root.id.clone(), 0)];
        if walk(&t.root, after, 1, &mut segments) {
            return Some(NodePath {
                tree: t.id.clone(),
                segments,
            });
        }
    }
    None
}

/// The node at `path`.
pub fn resolve<'a>(doc: &'a Document, path: &str) -> Result<&'a XmlNode, EditError> {
    let np = locate(doc, path)?;
    resolve_parsed(doc, &np, path)
}

fn resolve_parsed<'a>(
    doc: &'a Document,
    np: &NodePath,
    raw: &str,
) -> Result<&'a XmlNode, EditError> {
    let tree = doc.tree(&np.tree).ok_or_else(|| {
        EditError::new(
            EditErrorCode::NoSuchNode,
            Some(raw),
            format!(
                "no tree `{}`; trees: {}",
                np.tree,
                list(doc.trees.iter().map(|t| t.id.as_str()))
            ),
        )
    })?;
    let mut cur = &tree.root;
    let mut here = np.tree.clone();
    for (depth, (id, idx)) in np.segments.iter().enumerate() {
        let node = if depth == 0 {
            (*idx == 0).then_some(cur)
        } else {
            cur.children.get(*idx)
        };
        let node = node.ok_or_else(|| {
            EditError::new(
                EditErrorCode::NoSuchNode,
                Some(raw),
                format!(
                    "`{here}` has no child [{idx}] (it has {})",
                    if depth == 0 { 1 } else { cur.children.len() }
                ),
            )
        })?;
        if node.id != *id {
            return Err(EditError::new(
                EditErrorCode::StalePath,
                Some(raw),
                format!("`{here}` child [{idx}] is `{}`, not `{id}`", node.id),
            ));
        }
        here = child_path(&here, id, *idx);
        cur = node;
    }
    Ok(cur)
}

/// The node at `path`, mutably.
pub fn resolve_mut<'a>(doc: &'a mut Document, path: &str) -> Result<&'a mut XmlNode, EditError> {
    // Locate first (immutable), then walk mutably without checks.
    let np = locate(doc, path)?;
    let tree = doc
        .trees
        .iter_mut()
        .find(|t| t.id == np.tree)
        .expect("checked");
    let mut cur = &mut tree.root;
    for (_, idx) in np.segments.iter().skip(1) {
        cur = &mut cur.children[*idx];
    }
    Ok(cur)
}

/// Every node path of `doc`, tree by tree, in pre-order, with the node.
pub fn node_paths_with_nodes(doc: &Document) -> Vec<(String, &XmlNode)> {
    fn walk<'a>(n: &'a XmlNode, path: String, out: &mut Vec<(String, &'a XmlNode)>) {
        out.push((path.clone(), n));
        for (i, c) in n.children.iter().enumerate() {
            walk(c, child_path(&path, &c.id, i), out);
        }
    }
    let mut out = Vec::new();
    for t in &doc.trees {
        walk(&t.root, child_path(&t.id, &t.root.id, 0), &mut out);
    }
    out
}

/// Every node path of `doc`, tree by tree, in pre-order.
pub fn node_paths(doc: &Document) -> Vec<String> {
    node_paths_with_nodes(doc)
        .into_iter()
        .map(|(p, _)| p)
        .collect()
}

fn list<'a>(items: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<String> = items.map(|s| format!("`{s}`")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

/// Why an edit was rejected (stable, machine-readable; serialised in
/// `snake_case`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum EditErrorCode {
    /// The path is not of the form `Tree/ID[i]/…`.
    BadPath,
    /// No node at that path.
    NoSuchNode,
    /// The path's ID does not match the node at that index.
    StalePath,
    /// The XML fragment does not parse.
    BadFragment,
    /// A node ID not in the manifest (action space).
    UnknownNode,
    /// A port the node does not declare.
    UndeclaredPort,
    /// A reserved attribute (`ID`, …) cannot be set this way.
    ReservedAttribute,
    /// A literal that does not convert to the port's type.
    BadValue,
    /// A numeric value (or a component of one) outside the port's range.
    OutOfRange,
    /// The operation would break a child-count rule (logic space).
    ChildCount,
    /// The node is not of the kind the operation needs (e.g. `unwrap` on a
    /// control, `change_control` to a decorator).
    WrongKind,
    /// The tree root cannot be removed or moved.
    RootNode,
    /// A node cannot be moved into its own subtree.
    MoveIntoSelf,
    /// The index is beyond the parent's children.
    BadIndex,
    /// The edited document does not validate (see `diagnostics`).
    Invalid,
}

impl EditErrorCode {
    /// The code as a string, e.g. `"undeclared_port"`.
    pub fn as_str(self) -> &'static str {
        match self {
            EditErrorCode::BadPath => "bad_path",
            EditErrorCode::NoSuchNode => "no_such_node",
            EditErrorCode::StalePath => "stale_path",
            EditErrorCode::BadFragment => "bad_fragment",
            EditErrorCode::UnknownNode => "unknown_node",
            EditErrorCode::UndeclaredPort => "undeclared_port",
            EditErrorCode::ReservedAttribute => "reserved_attribute",
            EditErrorCode::BadValue => "bad_value",
            EditErrorCode::OutOfRange => "out_of_range",
            EditErrorCode::ChildCount => "child_count",
            EditErrorCode::WrongKind => "wrong_kind",
            EditErrorCode::RootNode => "root_node",
            EditErrorCode::MoveIntoSelf => "move_into_self",
            EditErrorCode::BadIndex => "bad_index",
            EditErrorCode::Invalid => "invalid",
        }
    }
}

/// A rejected edit: a code, the path concerned, a reason an LLM can act on,
/// and for [`EditErrorCode::Invalid`] the validator's diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct EditError {
    /// What kind of rejection.
    pub code: EditErrorCode,
    /// Index of the operation in a batch ([`apply_all`]), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub op_index: Option<usize>,
    /// Node path concerned, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Human- and LLM-readable reason, with the allowed alternatives where
    /// known.
    pub reason: String,
    /// Validation problems of the edited document ([`EditErrorCode::Invalid`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub diagnostics: Vec<crate::validate::Diagnostic>,
}

impl EditError {
    /// A new error.
    pub fn new(code: EditErrorCode, path: Option<&str>, reason: impl Into<String>) -> Self {
        EditError {
            code,
            op_index: None,
            path: path.map(str::to_string),
            reason: reason.into(),
            diagnostics: Vec::new(),
        }
    }
}

impl std::fmt::Display for EditError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(i) = self.op_index {
            write!(f, "edit #{i}: ")?;
        }
        write!(f, "{}", self.code.as_str())?;
        if let Some(p) = &self.path {
            write!(f, " at {p}")?;
        }
        write!(f, ": {}", self.reason)?;
        for d in &self.diagnostics {
            write!(f, "\n  {d}")?;
        }
        Ok(())
    }
}

impl std::error::Error for EditError {}

// ---------------------------------------------------------------------------
// Applying edits
// ---------------------------------------------------------------------------

use crate::document::clear_positions;
use crate::manifest::{Manifest, NodeKind, NodeModel, PortDirection};
use crate::validate::{self, Diagnostic};

/// Applies one operation to a copy of `doc`.
///
/// The operation is first checked against the action space (every node ID
/// is in `manifest`, every port is declared, literal values convert to the
/// port type and lie inside [`crate::manifest::PortModel::range`], for each
/// component of `"x;y;z"`-format values) and the logic space (child counts
/// of controls and decorators, leaves have no children, the kind an
/// operation needs). Then it is applied, and the result must not have a
/// validation error that `doc` did not already have (so an edit can repair
/// one problem of a broken tree without fixing all of them). `manifest`
/// must include the built-in nodes.
pub fn apply(doc: &Document, op: &EditOp, manifest: &Manifest) -> Result<Document, EditError> {
    apply_with(doc, op, manifest, &validate::Options::default())
}

/// [`apply`] with validation options.
pub fn apply_with(
    doc: &Document,
    op: &EditOp,
    manifest: &Manifest,
    opts: &validate::Options,
) -> Result<Document, EditError> {
    let out = apply_unchecked(doc, op, manifest, opts)?;
    check_result(doc, &out, manifest, opts)?;
    Ok(out)
}

/// Applies `ops` in order, atomically: each is pre-checked against the
/// document as left by the previous ones, and only the final result must
/// validate (intermediate states may be incomplete). The error carries the
/// index of the failing operation in [`EditError::op_index`].
pub fn apply_all(
    doc: &Document,
    ops: &[EditOp],
    manifest: &Manifest,
) -> Result<Document, EditError> {
    let opts = validate::Options::default();
    let mut cur = doc.clone();
    for (i, op) in ops.iter().enumerate() {
        cur = apply_unchecked(&cur, op, manifest, &opts).map_err(|mut e| {
            e.op_index = Some(i);
            e
        })?;
    }
    check_result(doc, &cur, manifest, &opts)?;
    Ok(cur)
}

fn check_result(
    before: &Document,
    after: &Document,
    manifest: &Manifest,
    opts: &validate::Options,
) -> Result<(), EditError> {
    let key = |d: &Diagnostic| (d.code, d.message.clone());
    let mut old: Vec<_> = validate::validate_with(before, manifest, opts)
        .iter()
        .filter(|d| d.is_error())
        .map(key)
        .collect();
    let mut fresh = Vec::new();
    for d in validate::validate_with(after, manifest, opts) {
        if !d.is_error() {
            continue;
        }
        match old.iter().position(|k| *k == key(&d)) {
            Some(i) => {
                old.swap_remove(i);
            }
            None => fresh.push(d),
        }
    }
    if fresh.is_empty() {
        return Ok(());
    }
    let mut e = EditError::new(
        EditErrorCode::Invalid,
        fresh[0].path.as_deref(),
        format!(
            "the edited tree does not validate: {}",
            fresh
                .iter()
                .map(|d| d.message.as_str())
                .collect::<Vec<_>>()
                .join("; ")
        ),
    );
    e.diagnostics = fresh;
    Err(e)
}

struct Checker<'a> {
    doc: &'a Document,
    manifest: &'a Manifest,
    opts: &'a validate::Options,
}

impl<'a> Checker<'a> {
    fn model(&self, id: &str) -> Option<&'a NodeModel> {
        self.manifest.node(id).or_else(|| {
            self.opts
                .trust_document_models
                .then(|| {
                    self.doc
                        .models
                        .iter()
                        .find(|m| m.id == id && m.kind != NodeKind::SubTree)
                })
                .flatten()
        })
    }

    fn kind(&self, n: &XmlNode) -> Option<NodeKind> {
        if n.id == "SubTree" {
            Some(NodeKind::SubTree)
        } else {
            self.model(&n.id).map(|m| m.kind)
        }
    }

    fn known(&self) -> Vec<&'a str> {
        self.manifest.nodes.iter().map(|n| n.id.as_str()).collect()
    }

    fn unknown(&self, id: &str, path: &str) -> EditError {
        let known = self.known();
        let hint = match validate::suggest::closest(id, known.iter().copied()) {
            Some(c) => format!("; did you mean `{c}`?"),
            None => format!(
                "; application nodes: {}",
                validate::suggest::list(self.manifest.application_nodes().map(|n| n.id.as_str()))
            ),
        };
        EditError::new(
            EditErrorCode::UnknownNode,
            Some(path),
            format!("node `{id}` is not in the manifest{hint}"),
        )
    }

    /// Checks setting attribute `port` = `value` on node `n` (action space).
    fn port(&self, n: &XmlNode, port: &str, value: &str, path: &str) -> Result<(), EditError> {
        if let Some(c) = value
            .chars()
            .find(|c| (*c as u32) < 32 && !matches!(c, '\t' | '\n' | '\r'))
        {
            return Err(EditError::new(
                EditErrorCode::BadValue,
                Some(path),
                format!("value of `{port}` contains the control character {c:?}"),
            ));
        }
        if port == "ID" {
            return Err(EditError::new(
                EditErrorCode::ReservedAttribute,
                Some(path),
                "`ID` cannot be set with set_port; use replace_node or change_control".to_string(),
            ));
        }
        if port == "name" || port.starts_with('_') {
            if port.starts_with('_') && !validate::RESERVED_ATTRS.contains(&port) {
                return Err(EditError::new(
                    EditErrorCode::ReservedAttribute,
                    Some(path),
                    format!(
                        "`{port}` is not a pre/post-condition attribute; allowed: {}",
                        validate::suggest::list(validate::SCRIPT_ATTRS.iter().copied())
                    ),
                ));
            }
            return Ok(());
        }
        if n.id == "SubTree" {
            if !validate::is_valid_port_name(port) {
                return Err(EditError::new(
                    EditErrorCode::UndeclaredPort,
                    Some(path),
                    format!("`{port}` is not a valid port name"),
                ));
            }
            let target = n.attr("ID").unwrap_or("");
            if let Some(m) = self
                .doc
                .models
                .iter()
                .find(|m| m.id == target && m.kind == NodeKind::SubTree)
            {
                if m.port(port).is_none() {
                    return Err(undeclared(port, target, m, path));
                }
            }
            return Ok(());
        }
        let model = self.model(&n.id).ok_or_else(|| self.unknown(&n.id, path))?;
        let p = model
            .port(port)
            .ok_or_else(|| undeclared(port, &n.id, model, path))?;
        match validate::port_value_kind(port, value) {
            validate::ValueKind::BadRef => Err(EditError::new(
                EditErrorCode::BadValue,
                Some(path),
                format!("`{value}` is not a valid blackboard reference `{{key}}`"),
            )),
            validate::ValueKind::Key => Ok(()),
            validate::ValueKind::Literal => {
                if p.direction == PortDirection::Output {
                    return Err(EditError::new(
                        EditErrorCode::BadValue,
                        Some(path),
                        format!(
                            "`{port}` is an output port: bind it to a blackboard key, e.g. `{{{}}}`",
                            value.trim()
                        ),
                    ));
                }
                validate::check_literal(p, value).map_err(|e| {
                    let (code, m) = match e {
                        validate::ValueProblem::BadLiteral(m) => (EditErrorCode::BadValue, m),
                        validate::ValueProblem::OutOfRange(m) => (EditErrorCode::OutOfRange, m),
                    };
                    let mut reason = format!("port `{port}` of `{}`: {m}", n.id);
                    if let Some(f) = &p.format {
                        reason.push_str(&format!("; format `{f}`"));
                    }
                    if let Some((lo, hi)) = p.range {
                        reason.push_str(&format!("; range [{lo}, {hi}]"));
                        if let Some(u) = &p.unit {
                            reason.push_str(&format!(" {u}"));
                        }
                    }
                    EditError::new(code, Some(path), reason)
                })
            }
        }
    }

    /// Checks a whole new subtree (from a fragment) placed at `path`.
    fn subtree(&self, n: &XmlNode, path: &str, depth: usize) -> Result<(), EditError> {
        if depth > crate::parse::MAX_DEPTH {
            return Err(EditError::new(
                EditErrorCode::BadFragment,
                Some(path),
                format!("nesting deeper than {}", crate::parse::MAX_DEPTH),
            ));
        }
        let kind = match self.kind(n) {
            Some(k) => k,
            None => return Err(self.unknown(&n.id, path)),
        };
        if n.id == "SubTree" {
            let target = n.attr("ID").unwrap_or("");
            if self.doc.tree(target).is_none() {
                return Err(EditError::new(
                    EditErrorCode::UnknownNode,
                    Some(path),
                    format!(
                        "SubTree `{target}`: no such tree; trees: {}",
                        validate::suggest::list(self.doc.trees.iter().map(|t| t.id.as_str()))
                    ),
                ));
            }
        }
        for a in &n.attrs {
            if n.id == "SubTree" && a.name == "ID" {
                continue;
            }
            self.port(n, &a.name, &a.value, path)?;
        }
        let (min, max) = validate::allowed_children(&n.id, kind);
        let c = n.children.len();
        if c < min || c > max {
            return Err(EditError::new(
                EditErrorCode::ChildCount,
                Some(path),
                format!(
                    "`{}` needs {} child node(s), the fragment gives it {c}",
                    n.id,
                    validate::describe_children(min, max)
                ),
            ));
        }
        for (i, ch) in n.children.iter().enumerate() {
            self.subtree(ch, &child_path(path, &ch.id, i), depth + 1)?;
        }
        Ok(())
    }

    fn fragment(&self, xml: &str, path: &str) -> Result<XmlNode, EditError> {
        let mut n = crate::parse::parse_fragment(xml).map_err(|e| {
            EditError::new(
                EditErrorCode::BadFragment,
                Some(path),
                format!("the XML fragment does not parse: {e}"),
            )
        })?;
        clear_positions(&mut n);
        Ok(n)
    }

    /// Child-count limits of node `n` (must be known).
    fn limits(&self, n: &XmlNode, path: &str) -> Result<(usize, usize), EditError> {
        let kind = self.kind(n).ok_or_else(|| self.unknown(&n.id, path))?;
        Ok(validate::allowed_children(&n.id, kind))
    }
}

fn undeclared(port: &str, id: &str, model: &NodeModel, path: &str) -> EditError {
    let declared: Vec<&str> = model.ports.iter().map(|p| p.name.as_str()).collect();
    let mut reason = format!("port `{port}` is not declared by `{id}`");
    if let Some(c) = validate::suggest::closest(port, declared.iter().copied()) {
        reason.push_str(&format!("; did you mean `{c}`?"));
    }
    reason.push_str(&format!(
        "; declared: {}",
        validate::suggest::list(declared)
    ));
    EditError::new(EditErrorCode::UndeclaredPort, Some(path), reason)
}

fn count_err(path: &str, id: &str, min: usize, max: usize, after: usize) -> EditError {
    EditError::new(
        EditErrorCode::ChildCount,
        Some(path),
        format!(
            "`{id}` needs {} child node(s); after this edit it would have {after}",
            validate::describe_children(min, max)
        ),
    )
}

/// Parent path and index of a non-root node.
fn split(doc: &Document, path: &str) -> Result<(NodePath, NodePath, usize), EditError> {
    let np = locate(doc, path)?;
    let parent = np.parent().ok_or_else(|| {
        EditError::new(
            EditErrorCode::RootNode,
            Some(path),
            "this is the tree's root node; it cannot be removed or moved (replace it instead)",
        )
    })?;
    let idx = np.index();
    Ok((np, parent, idx))
}

fn node_at_mut<'d>(doc: &'d mut Document, np: &NodePath) -> &'d mut XmlNode {
    let tree = doc
        .trees
        .iter_mut()
        .find(|t| t.id == np.tree)
        .expect("resolved");
    let mut cur = &mut tree.root;
    for (_, i) in np.segments.iter().skip(1) {
        cur = &mut cur.children[*i];
    }
    cur
}

fn apply_unchecked(
    doc: &Document,
    op: &EditOp,
    manifest: &Manifest,
    opts: &validate::Options,
) -> Result<Document, EditError> {
    let ck = Checker {
        doc,
        manifest,
        opts,
    };
    let mut out = doc.clone();
    match op {
        EditOp::SetPort { path, port, value } => {
            let n = resolve(doc, path)?;
            ck.port(n, port, value, path)?;
            resolve_mut(&mut out, path)?.set_attr(port, value.clone());
        }
        EditOp::ReplaceNode { path, xml } | EditOp::ReplaceSubtree { path, xml } => {
            let old = resolve(doc, path)?;
            let mut new = ck.fragment(xml, path)?;
            let np = locate(doc, path)?;
            let newpath = match np.parent() {
                Some(p) => child_path(&p.to_string(), &new.id, np.index()),
                None => child_path(&np.tree, &new.id, 0),
            };
            ck.subtree(&new, &newpath, np.segments.len())?;
            if new.comments.is_empty() {
                new.comments = old.comments.clone();
            }
            *resolve_mut(&mut out, path)? = new;
        }
        EditOp::InsertChild { parent, index, xml } => {
            let p = resolve(doc, parent)?;
            let (min, max) = ck.limits(p, parent)?;
            if max == 0 {
                return Err(EditError::new(
                    EditErrorCode::ChildCount,
                    Some(parent),
                    format!("`{}` is a leaf and cannot have children", p.id),
                ));
            }
            if p.children.len() + 1 > max {
                return Err(count_err(parent, &p.id, min, max, p.children.len() + 1));
            }
            if *index > p.children.len() {
                return Err(EditError::new(
                    EditErrorCode::BadIndex,
                    Some(parent),
                    format!(
                        "index {index} is beyond the {} children (use 0..={})",
                        p.children.len(),
                        p.children.len()
                    ),
                ));
            }
            let new = ck.fragment(xml, parent)?;
            let depth = locate(doc, parent)?.segments.len() + 1;
            ck.subtree(&new, &child_path(parent, &new.id, *index), depth)?;
            resolve_mut(&mut out, parent)?.children.insert(*index, new);
        }
        EditOp::RemoveNode { path } => {
            resolve(doc, path)?;
            let (_, parent, idx) = split(doc, path)?;
            let pstr = parent.to_string();
            let p = resolve_parsed(doc, &parent, &pstr)?;
            let (min, max) = ck.limits(p, &pstr)?;
            if p.children.len() - 1 < min {
                return Err(count_err(&pstr, &p.id, min, max, p.children.len() - 1));
            }
            node_at_mut(&mut out, &parent).children.remove(idx);
        }
        EditOp::MoveNode {
            path,
            new_parent,
            index,
        } => {
            resolve(doc, path)?;
            let (np, parent, idx) = split(doc, path)?;
            let dest = locate(doc, new_parent)?;
            let d = resolve(doc, new_parent)?;
            if dest.tree == np.tree
                && dest.segments.len() >= np.segments.len()
                && dest.segments[..np.segments.len()] == np.segments[..]
            {
                return Err(EditError::new(
                    EditErrorCode::MoveIntoSelf,
                    Some(path),
                    format!("`{new_parent}` is inside the node being moved"),
                ));
            }
            let (dmin, dmax) = ck.limits(d, new_parent)?;
            let same_parent = dest == parent;
            let pstr = parent.to_string();
            let p = resolve_parsed(doc, &parent, &pstr)?;
            if !same_parent {
                let (min, max) = ck.limits(p, &pstr)?;
                if p.children.len() - 1 < min {
                    return Err(count_err(&pstr, &p.id, min, max, p.children.len() - 1));
                }
                if d.children.len() + 1 > dmax {
                    return Err(count_err(
                        new_parent,
                        &d.id,
                        dmin,
                        dmax,
                        d.children.len() + 1,
                    ));
                }
            }
            let len_after = if same_parent {
                d.children.len() - 1
            } else {
                d.children.len()
            };
            if *index > len_after {
                return Err(EditError::new(
                    EditErrorCode::BadIndex,
                    Some(new_parent),
                    format!(
                        "index {index} is beyond the {len_after} children (use 0..={len_after})"
                    ),
                ));
            }
            let node = node_at_mut(&mut out, &parent).children.remove(idx);
            // Removing the node shifts later siblings on the way to `dest`.
            let mut dest = dest;
            if dest.tree == parent.tree && dest.segments.len() > parent.segments.len() {
                let lvl = parent.segments.len();
                if dest.segments[..lvl] == parent.segments[..] && dest.segments[lvl].1 > idx {
                    dest.segments[lvl].1 -= 1;
                }
            }
            node_at_mut(&mut out, &dest).children.insert(*index, node);
        }
        EditOp::Wrap {
            path,
            decorator,
            ports,
        } => {
            resolve(doc, path)?;
            let model = ck
                .model(decorator)
                .ok_or_else(|| ck.unknown(decorator, path))?;
            if model.kind != NodeKind::Decorator {
                return Err(EditError::new(
                    EditErrorCode::WrongKind,
                    Some(path),
                    format!(
                        "`{decorator}` is a {:?} node, not a decorator; decorators: {}",
                        model.kind,
                        validate::suggest::list(
                            manifest
                                .nodes
                                .iter()
                                .filter(|m| m.kind == NodeKind::Decorator)
                                .map(|m| m.id.as_str())
                        )
                    ),
                ));
            }
            let mut w = XmlNode::new(decorator.clone());
            for (k, v) in ports {
                ck.port(&w, k, v, path)?;
                w.set_attr(k, v.clone());
            }
            let np = locate(doc, path)?;
            if np.segments.len() + 1 > crate::parse::MAX_DEPTH {
                return Err(EditError::new(
                    EditErrorCode::ChildCount,
                    Some(path),
                    format!(
                        "wrapping would nest deeper than {}",
                        crate::parse::MAX_DEPTH
                    ),
                ));
            }
            let slot = resolve_mut(&mut out, path)?;
            w.comments = std::mem::take(&mut slot.comments);
            let inner = std::mem::replace(slot, XmlNode::new(""));
            w.children.push(inner);
            *slot = w;
        }
        EditOp::Unwrap { path } => {
            let n = resolve(doc, path)?;
            if ck.kind(n) != Some(NodeKind::Decorator) || n.children.len() != 1 {
                return Err(EditError::new(
                    EditErrorCode::WrongKind,
                    Some(path),
                    format!(
                        "`{}` is not a decorator with one child; only decorators can be unwrapped",
                        n.id
                    ),
                ));
            }
            let slot = resolve_mut(&mut out, path)?;
            let mut child = slot.children.remove(0);
            if child.comments.is_empty() {
                child.comments = std::mem::take(&mut slot.comments);
            }
            *slot = child;
        }
        EditOp::ChangeControl { path, new_id } => {
            let n = resolve(doc, path)?;
            if ck.kind(n) != Some(NodeKind::Control) {
                return Err(EditError::new(
                    EditErrorCode::WrongKind,
                    Some(path),
                    format!("`{}` is not a control node", n.id),
                ));
            }
            let model = ck.model(new_id).ok_or_else(|| ck.unknown(new_id, path))?;
            if model.kind != NodeKind::Control {
                return Err(EditError::new(
                    EditErrorCode::WrongKind,
                    Some(path),
                    format!(
                        "`{new_id}` is not a control node; controls: {}",
                        validate::suggest::list(
                            manifest
                                .nodes
                                .iter()
                                .filter(|m| m.kind == NodeKind::Control)
                                .map(|m| m.id.as_str())
                        )
                    ),
                ));
            }
            let (min, max) = validate::allowed_children(new_id, NodeKind::Control);
            if n.children.len() < min || n.children.len() > max {
                return Err(count_err(path, new_id, min, max, n.children.len()));
            }
            let slot = resolve_mut(&mut out, path)?;
            slot.id = new_id.clone();
            // Ports the new control does not declare are dropped.
            slot.attrs.retain(|a| {
                a.name == "name" || a.name.starts_with('_') || model.port(&a.name).is_some()
            });
            if let crate::document::ElementForm::Explicit(_) = slot.form {
                slot.form =
                    crate::document::ElementForm::Explicit(crate::document::ExplicitKind::Control);
            }
        }
    }
    Ok(out)
}
