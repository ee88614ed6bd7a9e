//! The parsed form of a BehaviorTree.CPP XML document: plain data with
//! source positions, before any node is instantiated.
//!
//! Parsing (`parse`), writing, formatting, diffing, validation and editing
//! all work on these types; the runtime builds executable trees from them.

use serde::{Deserialize, Serialize};

use crate::manifest::NodeModel;

/// A 1-based line and column in the source text.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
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
