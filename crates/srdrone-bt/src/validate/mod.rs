//! Static validation of a [`Document`] against a node [`Manifest`], before
//! anything runs: every problem at once, each a [`Diagnostic`] with a stable
//! [`Code`], message, line:column, tree, node path, attribute and, where one
//! exists, a suggestion ("did you mean `FlyToCoordinates`?").
//!
//! One check per file:
//!
//! | File | Codes |
//! |---|---|
//! | `document_rules.rs` | `missing_format`, `unknown_main_tree`, `ambiguous_main_tree` |
//! | `unknown_node.rs` | `unknown_node`, `form_mismatch` |
//! | `child_count.rs` | `child_count` |
//! | `ports.rs` | `unknown_port`, `missing_port`, `ignored_attribute` |
//! | `literals.rs` | `bad_literal`, `out_of_range`, `output_literal`, `bad_port_reference` |
//! | `blackboard.rs` | `blackboard_type_conflict` |
//! | `subtree.rs` | `unknown_subtree`, `subtree_port_missing`, `subtree_port_undeclared`, `subtree_port_unused` |
//! | `recursion.rs` | `recursive_subtree`, `subtree_too_deep` |
//! | `names.rs` | `bad_name`, `reserved_name`, `tree_shadows_node`, `duplicate_subtree_path` |
//! | `script.rs` | `script_syntax`, `empty_script` |
//!
//! # Decisions
//!
//! - **Required port** = an `input` or `inout` port without a default that is
//!   not in the attribute list. (BehaviorTree.CPP only fails at `getInput`
//!   time; for planners an early error is more useful.) Output ports are
//!   never required.
//! - Numbers are parsed strictly (no trailing garbage; the strict fix of
//!   quirk Q9). A value with a `format` such as `"x;y;z"` must have exactly
//!   as many `;`-separated numbers; `range` applies to each component.
//! - `std::string` ports are universal donors: a string port sharing a key
//!   with a typed port is a warning, two different strong types an error.
//!   Blackboard scopes are per tree definition, joined through SubTree
//!   remaps, `_autoremap` and `@` root keys.
//! - By default only `manifest` registers nodes (the document's own
//!   `<TreeNodesModel>` is for Groot2); [`Options::trust_document_models`]
//!   also accepts nodes declared there (used by `srdrone bt validate`
//!   without `--nodes`). SubTree models always supply SubTree port
//!   declarations and defaults.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::document::{Document, Pos, TreeDef, XmlNode};
use crate::edit::child_path;
use crate::manifest::{Manifest, NodeKind, NodeModel};

mod blackboard;
mod child_count;
mod document_rules;
#[doc(hidden)]
pub mod fuzz;
mod literals;
mod names;
mod ports;
mod recursion;
mod script;
mod subtree;
pub mod suggest;
mod unknown_node;

pub use child_count::{allowed_children, describe as describe_children};
pub use literals::{check_literal, parse_number, ValueProblem};
pub use names::{forbidden_char, model_name_problem};
pub use script::script_attributes;

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// The tree will not load or will misbehave.
    Error,
    /// Suspicious but loadable.
    Warning,
}

/// Stable diagnostic codes (serialised in `snake_case`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Code {
    /// `BTCPP_format` missing (quirk Q11).
    MissingFormat,
    /// `main_tree_to_execute` names no tree.
    UnknownMainTree,
    /// Several trees and no `main_tree_to_execute`.
    AmbiguousMainTree,
    /// A node ID that is not registered.
    UnknownNode,
    /// Explicit wrapper element disagrees with the node's kind.
    FormMismatch,
    /// Wrong number of children.
    ChildCount,
    /// An attribute that looks like a port but is not declared.
    UnknownPort,
    /// A required input port is not set.
    MissingPort,
    /// An attribute that is not a valid port name and is ignored.
    IgnoredAttribute,
    /// A literal that does not convert to the port type.
    BadLiteral,
    /// A number outside the port's range.
    OutOfRange,
    /// An output port bound to a literal instead of `{key}` (quirk Q12).
    OutputLiteral,
    /// A malformed `{key}` reference.
    BadPortReference,
    /// The same blackboard entry bound to ports of different types.
    BlackboardTypeConflict,
    /// `<SubTree ID>` names no tree.
    UnknownSubtree,
    /// A SubTree port without default is neither remapped nor autoremapped.
    SubtreePortMissing,
    /// A SubTree remap not declared by the SubTree's model.
    SubtreePortUndeclared,
    /// A SubTree remap that the subtree never uses.
    SubtreePortUnused,
    /// A tree includes itself through SubTrees.
    RecursiveSubtree,
    /// SubTrees nested deeper than 256.
    SubtreeTooDeep,
    /// A name breaks the name rules (§14.6).
    BadName,
    /// A reserved name (`Root`) used as a model name.
    ReservedName,
    /// A tree ID equal to a registered node ID.
    TreeShadowsNode,
    /// Two SubTree instances with the same path.
    DuplicateSubtreePath,
    /// A script that does not parse.
    ScriptSyntax,
    /// An empty script.
    EmptyScript,
}

impl Code {
    /// The code as a string, e.g. `"unknown_node"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Code::MissingFormat => "missing_format",
            Code::UnknownMainTree => "unknown_main_tree",
            Code::AmbiguousMainTree => "ambiguous_main_tree",
            Code::UnknownNode => "unknown_node",
            Code::FormMismatch => "form_mismatch",
            Code::ChildCount => "child_count",
            Code::UnknownPort => "unknown_port",
            Code::MissingPort => "missing_port",
            Code::IgnoredAttribute => "ignored_attribute",
            Code::BadLiteral => "bad_literal",
            Code::OutOfRange => "out_of_range",
            Code::OutputLiteral => "output_literal",
            Code::BadPortReference => "bad_port_reference",
            Code::BlackboardTypeConflict => "blackboard_type_conflict",
            Code::UnknownSubtree => "unknown_subtree",
            Code::SubtreePortMissing => "subtree_port_missing",
            Code::SubtreePortUndeclared => "subtree_port_undeclared",
            Code::SubtreePortUnused => "subtree_port_unused",
            Code::RecursiveSubtree => "recursive_subtree",
            Code::SubtreeTooDeep => "subtree_too_deep",
            Code::BadName => "bad_name",
            Code::ReservedName => "reserved_name",
            Code::TreeShadowsNode => "tree_shadows_node",
            Code::DuplicateSubtreePath => "duplicate_subtree_path",
            Code::ScriptSyntax => "script_syntax",
            Code::EmptyScript => "empty_script",
        }
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One problem found by [`validate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// Stable code.
    pub code: Code,
    /// Error or warning.
    pub severity: Severity,
    /// What is wrong.
    pub message: String,
    /// Where (line:column; 0:0 for whole-document problems).
    pub pos: Pos,
    /// File of the tree, when it came through an `<include>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Tree ID.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tree: Option<String>,
    /// Node path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Attribute (port) concerned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attribute: Option<String>,
    /// How to fix it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub suggestion: Option<String>,
}

impl Diagnostic {
    /// True for [`Severity::Error`].
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// `file:line:col: error[code]: message (at path, attribute `a`) — suggestion`
impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}:")?;
        }
        let sev = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(
            f,
            "{}:{}: {sev}[{}]: {}",
            self.pos.line, self.pos.col, self.code, self.message
        )?;
        if let Some(p) = &self.path {
            write!(f, " (at {p}")?;
            if let Some(a) = &self.attribute {
                write!(f, ", attribute `{a}`")?;
            }
            write!(f, ")")?;
        }
        if let Some(s) = &self.suggestion {
            write!(f, "; {s}")?;
        }
        Ok(())
    }
}

/// Validation options.
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct Options {
    /// Also treat nodes declared in the document's `<TreeNodesModel>` as
    /// registered.
    pub trust_document_models: bool,
}

impl Options {
    /// Options with [`Options::trust_document_models`] set as given.
    pub fn trusting_document_models(trust: bool) -> Self {
        Options {
            trust_document_models: trust,
        }
    }
}

/// Validates `doc` against `manifest` (which must include the built-in
/// nodes if the tree uses them). Errors first, then warnings, each group in
/// document order.
pub fn validate(doc: &Document, manifest: &Manifest) -> Vec<Diagnostic> {
    validate_with(doc, manifest, &Options::default())
}

/// [`validate`] with options.
pub fn validate_with(doc: &Document, manifest: &Manifest, opts: &Options) -> Vec<Diagnostic> {
    let cx = Cx::new(doc, manifest, opts);
    let mut out = Vec::new();
    document_rules::check(&cx, &mut out);
    names::check(&cx, &mut out);
    unknown_node::check(&cx, &mut out);
    child_count::check(&cx, &mut out);
    ports::check(&cx, &mut out);
    literals::check(&cx, &mut out);
    subtree::check(&cx, &mut out);
    recursion::check(&cx, &mut out);
    blackboard::check(&cx, &mut out);
    script::check(&cx, &mut out);
    out.sort_by(|a, b| {
        (a.severity, &a.file, a.pos.line, a.pos.col)
            .cmp(&(b.severity, &b.file, b.pos.line, b.pos.col))
    });
    out
}

/// True when no diagnostic is an error.
pub fn is_valid(diags: &[Diagnostic]) -> bool {
    !diags.iter().any(Diagnostic::is_error)
}

/// The diagnostics as one JSON object:
/// `{"success": bool, "errors": n, "warnings": n, "diagnostics": [...]}`.
pub fn to_json(diags: &[Diagnostic]) -> serde_json::Value {
    let errors = diags.iter().filter(|d| d.is_error()).count();
    serde_json::json!({
        "success": errors == 0,
        "errors": errors,
        "warnings": diags.len() - errors,
        "diagnostics": diags,
    })
}

/// Attributes that are never ports.
pub const RESERVED_ATTRS: &[&str] = &[
    "ID",
    "name",
    "_autoremap",
    "_skipIf",
    "_successIf",
    "_failureIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_post",
    "_onHalted",
];

/// The eight pre/post-condition attributes (all scripts).
pub const SCRIPT_ATTRS: &[&str] = &[
    "_skipIf",
    "_successIf",
    "_failureIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_post",
    "_onHalted",
];

/// One node visited by [`Cx::nodes`].
pub(crate) struct Visit<'a> {
    pub tree: &'a TreeDef,
    pub node: &'a XmlNode,
    /// Index of the parent's visit.
    parent_visit: Option<usize>,
    /// Index among the parent's children.
    index: usize,
}

/// Shared context for the checks.
pub(crate) struct Cx<'a> {
    pub doc: &'a Document,
    pub manifest: &'a Manifest,
    pub opts: &'a Options,
    visits: Vec<Visit<'a>>,
}

impl<'a> Cx<'a> {
    fn new(doc: &'a Document, manifest: &'a Manifest, opts: &'a Options) -> Self {
        let mut visits = Vec::new();
        // Iterative pre-order walk (no recursion on deep input).
        for t in &doc.trees {
            let mut stack: Vec<(&XmlNode, Option<usize>, usize)> = vec![(&t.root, None, 0)];
            while let Some((n, pv, index)) = stack.pop() {
                let me = visits.len();
                visits.push(Visit {
                    tree: t,
                    node: n,
                    parent_visit: pv,
                    index,
                });
                for (i, c) in n.children.iter().enumerate().rev() {
                    stack.push((c, Some(me), i));
                }
            }
        }
        Cx {
            doc,
            manifest,
            opts,
            visits,
        }
    }

    /// The node path of a visit.
    pub fn path(&self, v: &Visit<'_>) -> String {
        let mut segs = vec![(v.node.id.as_str(), v.index)];
        let mut cur = v.parent_visit;
        while let Some(i) = cur {
            let pv = &self.visits[i];
            segs.push((pv.node.id.as_str(), pv.index));
            cur = pv.parent_visit;
        }
        let mut s = v.tree.id.clone();
        for (id, i) in segs.into_iter().rev() {
            s = child_path(&s, id, i);
        }
        s
    }

    /// Every node of every tree.
    pub fn nodes(&self) -> impl Iterator<Item = &Visit<'a>> {
        self.visits.iter()
    }

    /// Every visited node other than `SubTree` that has a model, with it.
    pub fn modelled_nodes(&self) -> impl Iterator<Item = (&Visit<'a>, &'a NodeModel)> {
        self.visits
            .iter()
            .filter(|v| v.node.id != "SubTree")
            .filter_map(|v| self.model(&v.node.id).map(|m| (v, m)))
    }

    /// The model registered as `id` (manifest first, then trusted
    /// document models).
    pub fn model(&self, id: &str) -> Option<&'a NodeModel> {
        self.manifest.node(id).or_else(|| {
            if self.opts.trust_document_models {
                self.doc
                    .models
                    .iter()
                    .find(|m| m.id == id && m.kind != NodeKind::SubTree)
            } else {
                None
            }
        })
    }

    /// The `<TreeNodesModel>` entry of SubTree `id`, if any.
    pub fn subtree_model(&self, id: &str) -> Option<&'a NodeModel> {
        self.doc
            .models
            .iter()
            .find(|m| m.id == id && m.kind == NodeKind::SubTree)
    }

    /// The kind of a node (SubTree for `SubTree`).
    pub fn kind(&self, node: &XmlNode) -> Option<NodeKind> {
        if node.id == "SubTree" {
            return Some(NodeKind::SubTree);
        }
        self.model(&node.id).map(|m| m.kind)
    }

    /// Every known node ID (for suggestions).
    pub fn known_ids(&self) -> Vec<&'a str> {
        let mut v: Vec<&str> = self.manifest.nodes.iter().map(|n| n.id.as_str()).collect();
        if self.opts.trust_document_models {
            v.extend(
                self.doc
                    .models
                    .iter()
                    .filter(|m| m.kind != NodeKind::SubTree)
                    .map(|m| m.id.as_str()),
            );
        }
        v.push("SubTree");
        v
    }

    /// A diagnostic located at a node (or at one of its attributes).
    pub fn diag(
        &self,
        v: &Visit<'_>,
        code: Code,
        severity: Severity,
        attr: Option<&str>,
        message: String,
    ) -> Diagnostic {
        let pos = attr
            .and_then(|a| v.node.attr_entry(a))
            .map(|a| a.pos)
            .filter(|p| p.line > 0)
            .unwrap_or(v.node.pos);
        Diagnostic {
            code,
            severity,
            message,
            pos,
            file: v.tree.source.clone(),
            tree: Some(v.tree.id.clone()),
            path: Some(self.path(v)),
            attribute: attr.map(str::to_string),
            suggestion: None,
        }
    }

    /// A diagnostic located at a tree definition.
    pub fn tree_diag(
        &self,
        t: &TreeDef,
        code: Code,
        severity: Severity,
        message: String,
    ) -> Diagnostic {
        Diagnostic {
            code,
            severity,
            message,
            pos: t.pos,
            file: t.source.clone(),
            tree: Some(t.id.clone()),
            path: None,
            attribute: None,
            suggestion: None,
        }
    }
}

/// How a port attribute value is to be read (spec §10.2).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum PortValue<'s> {
    /// A literal.
    Literal(&'s str),
    /// `{key}` (trimmed; `@` kept), `{=}`/`=` resolved to the port name.
    Key(String),
    /// Starts with `{` and ends with `}` but is not a usable key.
    BadRef,
}

/// How a port attribute value is read (spec §10.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    /// A literal, converted with the port type's converter.
    Literal,
    /// A blackboard reference: `{key}`, `{@key}`, `{=}` or `=`.
    Key,
    /// Looks like a reference but is not a usable one (`{}`, `{a{b}`).
    BadRef,
}

/// Classifies the value of port `port`.
pub fn port_value_kind(port: &str, value: &str) -> ValueKind {
    match port_value(port, value) {
        PortValue::Literal(_) => ValueKind::Literal,
        PortValue::Key(_) => ValueKind::Key,
        PortValue::BadRef => ValueKind::BadRef,
    }
}

pub(crate) fn port_value<'s>(port: &str, value: &'s str) -> PortValue<'s> {
    if value == "=" || value == "{=}" {
        return PortValue::Key(port.to_string());
    }
    if let Some(inner) = value.strip_prefix('{').and_then(|v| v.strip_suffix('}')) {
        let k = inner.trim();
        if k.is_empty() || k.contains(['{', '}']) {
            return PortValue::BadRef;
        }
        return PortValue::Key(k.to_string());
    }
    PortValue::Literal(value)
}

/// True for a name that is a valid port name (§14.6): starts with an ASCII
/// letter, no forbidden character, not reserved.
pub fn is_valid_port_name(name: &str) -> bool {
    name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && names::forbidden_char(name).is_none()
        && !RESERVED_ATTRS.contains(&name)
}

/// True for a generic type that connects to anything.
pub(crate) fn is_any_type(t: &str) -> bool {
    matches!(
        t.trim(),
        "" | "AnyTypeAllowed" | "BT::AnyTypeAllowed" | "BT::Any" | "Any"
    )
}

pub(crate) fn is_string_type(t: &str) -> bool {
    matches!(
        t.trim(),
        "std::string"
            | "string"
            | "String"
            | "std::basic_string<char>"
            | "BT::StringView"
            | "std::string_view"
    )
}
