//! The parsed form of a BehaviorTree.CPP XML document: plain data with
//! source positions, before any node is instantiated.
//!
//! Parsing (`parse`), writing, formatting, diffing, validation and editing
//! all work on these types; the runtime builds executable trees from them.

use serde::{Deserialize, Serialize};

use crate::manifest::NodeModel;

/// A 1-based line and column in the source text.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub struct Pos {
    /// Line, from 1 (0 when unknown, e.g. a node created by an edit).
    pub line: u32,
    /// Column, from 1 (0 when unknown).
    pub col: u32,
}

/// One attribute of a node element, in source order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attr {
    /// Attribute name (a port, `name`, `ID`, or a `_pre/_post` attribute).
    pub name: String,
    /// Attribute value (unescaped).
    pub value: String,
    /// Position of the attribute value.
    pub pos: Pos,
}

/// How a node element was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementForm {
    /// `<FlyToCoordinates coordinates="1;1;1.5"/>`
    Compact,
    /// `<Action ID="FlyToCoordinates" .../>` (the wrapper element name is kept).
    Explicit(ExplicitKind),
}

/// The wrapper element of the explicit form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExplicitKind {
    /// `<Action ID=…>`
    Action,
    /// `<Condition ID=…>`
    Condition,
    /// `<Control ID=…>`
    Control,
    /// `<Decorator ID=…>`
    Decorator,
    /// `<SubTree ID=…>` is always written compactly; this is for completeness.
    SubTree,
}

/// One node element of a tree definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct XmlNode {
    /// Registration ID (element name in compact form, `ID` attribute in explicit
    /// form). For `<SubTree ID="X">` this is `SubTree` and [`XmlNode::attrs`]
    /// contains `ID`.
    pub id: String,
    /// How the element was written.
    pub form: ElementForm,
    /// Attributes except the explicit form's `ID` (but including SubTree's `ID`),
    /// in source order.
    pub attrs: Vec<Attr>,
    /// Child nodes.
    pub children: Vec<XmlNode>,
    /// Position of the element's start tag.
    pub pos: Pos,
    /// XML comments immediately preceding this element (trimmed), kept so that
    /// writing a tree back preserves the planner's step comments.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub comments: Vec<String>,
}

impl XmlNode {
    /// The value of attribute `name`, if present.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|a| a.name == name)
            .map(|a| a.value.as_str())
    }
}

/// One `<BehaviorTree ID="…">`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TreeDef {
    /// Tree ID.
    pub id: String,
    /// The single root node.
    pub root: XmlNode,
    /// Position of the `<BehaviorTree>` element.
    pub pos: Pos,
    /// Source file (for trees that came through `<include>`), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// XML comments immediately preceding the `<BehaviorTree>` element (trimmed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub comments: Vec<String>,
}

/// A whole document: all trees (including those pulled in by `<include>`),
/// the main tree choice and any embedded `<TreeNodesModel>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Document {
    /// `BTCPP_format` as written (`"4"`, `"3"`), if present.
    pub format: Option<String>,
    /// `main_tree_to_execute`, if present.
    pub main_tree: Option<String>,
    /// Tree definitions in document order (included documents first).
    pub trees: Vec<TreeDef>,
    /// Models from an embedded `<TreeNodesModel>`.
    pub models: Vec<NodeModel>,
    /// Paths of `<include>` elements, as written.
    pub includes: Vec<String>,
}

impl Document {
    /// The tree definition with ID `id`, if any.
    pub fn tree(&self, id: &str) -> Option<&TreeDef> {
        self.trees.iter().find(|t| t.id == id)
    }

    /// The tree to execute when the caller names none (spec §14.4, without
    /// the factory-state fallback of quirk Q10): `main_tree_to_execute` if
    /// set (even when no such tree exists; the validator reports that),
    /// else the single tree defined in this file, else the single tree
    /// overall (e.g. from an include). `None` when ambiguous.
    pub fn main_tree_id(&self) -> Option<&str> {
        if let Some(m) = &self.main_tree {
            return Some(m.as_str());
        }
        let mut own = self.trees.iter().filter(|t| t.source.is_none());
        if let (Some(t), None) = (own.next(), own.next()) {
            return Some(&t.id);
        }
        match self.trees.as_slice() {
            [t] => Some(&t.id),
            _ => None,
        }
    }

    /// The tree that [`Document::main_tree_id`] names, if it exists.
    pub fn main_tree_def(&self) -> Option<&TreeDef> {
        self.main_tree_id().and_then(|id| self.tree(id))
    }
}

impl XmlNode {
    /// A node with ID `id` in compact form, without attributes, children or
    /// position (for building trees in code).
    pub fn new(id: impl Into<String>) -> Self {
        XmlNode {
            id: id.into(),
            form: ElementForm::Compact,
            attrs: Vec::new(),
            children: Vec::new(),
            pos: Pos::default(),
            comments: Vec::new(),
        }
    }

    /// The attribute named `name`, if present.
    pub fn attr_entry(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// Sets attribute `name` to `value` (replacing it in place, or appending).
    pub fn set_attr(&mut self, name: &str, value: impl Into<String>) {
        let value = value.into();
        match self.attrs.iter_mut().find(|a| a.name == name) {
            Some(a) => a.value = value,
            None => self.attrs.push(Attr {
                name: name.to_string(),
                value,
                pos: Pos::default(),
            }),
        }
    }

    /// The SubTree's target tree ID when this is a `<SubTree ID="…">` node.
    pub fn subtree_target(&self) -> Option<&str> {
        (self.id == "SubTree").then(|| self.attr("ID")).flatten()
    }

    /// Number of nodes in this subtree, this node included.
    pub fn count(&self) -> usize {
        1 + self.children.iter().map(XmlNode::count).sum::<usize>()
    }

    /// Depth of this subtree (1 for a leaf).
    pub fn depth(&self) -> usize {
        1 + self.children.iter().map(XmlNode::depth).max().unwrap_or(0)
    }
}

/// Sets every position in `node` and its descendants to unknown (0:0), e.g.
/// to compare documents modulo positions.
pub fn clear_positions(node: &mut XmlNode) {
    node.pos = Pos::default();
    for a in &mut node.attrs {
        a.pos = Pos::default();
    }
    for c in &mut node.children {
        clear_positions(c);
    }
}

impl Document {
    /// A copy of the document with every position cleared (for comparisons
    /// modulo positions, e.g. parse → write → parse).
    pub fn without_positions(&self) -> Document {
        let mut d = self.clone();
        for t in &mut d.trees {
            t.pos = Pos::default();
            clear_positions(&mut t.root);
        }
        d
    }
}
