//! Reading BehaviorTree.CPP XML (`BTCPP_format` 4, and 3 mapped to 4) into a
//! [`Document`].
//!
//! Parsing is pure: no global state survives a call, so a loop can parse any
//! number of documents without growing. [`parse_str`] never touches the file
//! system (an `<include>` is recorded in [`Document::includes`] but not
//! loaded); [`parse_file`] and [`parse_str_at`] resolve includes relative to the
//! including file, recursively, rejecting cycles.
//!
//! What the parser checks (spec §14): the root element is `<root>`;
//! `BTCPP_format` is `4`, `3` or absent; every `<BehaviorTree>` has exactly one
//! child element and an `ID` unless it is the only tree; tree IDs are unique
//! within one file; at most one `<TreeNodesModel>`, whose entries have an `ID`;
//! an explicit-form element (`<Action ID=…>`) has an `ID`; `<include>` has a
//! `path`; nesting depth ≤ [`MAX_DEPTH`], input size ≤ [`MAX_INPUT_BYTES`] and
//! node count ≤ [`MAX_NODES`]. Everything that needs the node manifest (unknown
//! IDs, child counts of controls and decorators, ports, name rules) is left to
//! [`crate::validate`], which reports every problem at once.
//!
//! # v3 documents
//!
//! With `BTCPP_format="3"` the v3 names are mapped to v4 (spec §15):
//! `SequenceStar` → `SequenceWithMemory`; `SubTreePlus` → `SubTree` with
//! `__autoremap` → `_autoremap`; the old v3 `SubTree` has its raw key-name
//! remaps (`port="parent_key"`) turned into `port="{parent_key}"` and
//! `__shared_blackboard` into `_autoremap`; `Parallel`'s `success_threshold` /
//! `failure_threshold` → `success_count` / `failure_count`; the v3 spelling
//! `RetryUntilSuccesful` → `RetryUntilSuccessful`. [`Document::format`] keeps
//! `"3"` as written.

use std::collections::HashSet;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::document::{Attr, Document, ElementForm, ExplicitKind, Pos, TreeDef, XmlNode};
use crate::manifest::{NodeKind, NodeModel, PortDirection, PortModel};

/// Maximum nesting depth of XML elements inside a `<BehaviorTree>` (as in
/// BehaviorTree.CPP).
pub const MAX_DEPTH: usize = 256;
/// Maximum size of one XML input, in bytes (16 MiB).
pub const MAX_INPUT_BYTES: usize = 16 * 1024 * 1024;
/// Maximum number of tree nodes in one document, includes counted.
pub const MAX_NODES: usize = 100_000;
/// Maximum depth of nested `<include>`s.
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// Tree ID given to a lone `<BehaviorTree>` written without `ID`.
pub const DEFAULT_TREE_ID: &str = "MainTree";

/// What went wrong while parsing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// Not well-formed XML (roxmltree's message).
    Xml,
    /// The input exceeds [`MAX_INPUT_BYTES`].
    TooLarge,
    /// Elements nested deeper than [`MAX_DEPTH`], or includes deeper than
    /// [`MAX_INCLUDE_DEPTH`].
    TooDeep,
    /// More than [`MAX_NODES`] tree nodes.
    TooManyNodes,
    /// The root element is not `<root>`.
    NotRoot,
    /// `BTCPP_format` is neither `4` nor `3`.
    UnsupportedFormat,
    /// A required attribute (`ID`, `path`, `name`) is missing or empty.
    MissingAttribute,
    /// A `<BehaviorTree>` does not have exactly one child element.
    TreeChildCount,
    /// An element that is not allowed where it stands.
    UnexpectedElement,
    /// Two trees with the same ID in one file.
    DuplicateTree,
    /// More than one `<TreeNodesModel>`.
    DuplicateModels,
    /// An invalid entry inside `<TreeNodesModel>`.
    BadModel,
    /// Two attributes with the same (local) name on one element.
    DuplicateAttribute,
    /// An `<include>` that (indirectly) includes itself.
    IncludeCycle,
    /// An `<include>` that cannot be resolved (e.g. `ros_pkg`).
    UnsupportedInclude,
    /// A file could not be read.
    Io,
}

impl ParseErrorKind {
    /// Stable machine-readable code, e.g. `"xml"`, `"tree_child_count"`.
    pub fn code(self) -> &'static str {
        match self {
            ParseErrorKind::Xml => "xml",
            ParseErrorKind::TooLarge => "too_large",
            ParseErrorKind::TooDeep => "too_deep",
            ParseErrorKind::TooManyNodes => "too_many_nodes",
            ParseErrorKind::NotRoot => "not_root",
            ParseErrorKind::UnsupportedFormat => "unsupported_format",
            ParseErrorKind::MissingAttribute => "missing_attribute",
            ParseErrorKind::TreeChildCount => "tree_child_count",
            ParseErrorKind::UnexpectedElement => "unexpected_element",
            ParseErrorKind::DuplicateTree => "duplicate_tree",
            ParseErrorKind::DuplicateModels => "duplicate_models",
            ParseErrorKind::BadModel => "bad_model",
            ParseErrorKind::DuplicateAttribute => "duplicate_attribute",
            ParseErrorKind::IncludeCycle => "include_cycle",
            ParseErrorKind::UnsupportedInclude => "unsupported_include",
            ParseErrorKind::Io => "io",
        }
    }
}

/// A parse error: kind, position (line:column, 0:0 when unknown), the file it
/// occurred in (when known) and a message.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub struct ParseError {
    /// What went wrong.
    pub kind: ParseErrorKind,
    /// Where (1-based line and column).
    pub pos: Pos,
    /// File in which the error occurred, when parsing from a file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Human-readable description.
    pub message: String,
}

impl ParseError {
    fn new(kind: ParseErrorKind, pos: Pos, message: impl Into<String>) -> Self {
        ParseError {
            kind,
            pos,
            file: None,
            message: message.into(),
        }
    }

    fn in_file(mut self, file: &Path) -> Self {
        if self.file.is_none() {
            self.file = Some(file.display().to_string());
        }
        self
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}:")?;
        }
        write!(
            f,
            "{}:{}: {} [{}]",
            self.pos.line,
            self.pos.col,
            self.message,
            self.kind.code()
        )
    }
}

impl std::error::Error for ParseError {}

/// Parses XML text. `<include>` elements are recorded but not loaded (no file
/// system access); use [`parse_file`] or [`parse_str_at`] to resolve them.
pub fn parse_str(text: &str) -> Result<Document, ParseError> {
    let mut ctx = Ctx::default();
    parse_text(text, None, &mut ctx)
}

/// Parses XML text that came from `path` (which need not exist): includes are
/// resolved relative to `path`'s directory.
pub fn parse_str_at(text: &str, path: &Path) -> Result<Document, ParseError> {
    let mut ctx = Ctx::default();
    ctx.stack.push(canonical(path));
    parse_text(text, Some(path), &mut ctx).map_err(|e| e.in_file(path))
}

/// Reads and parses an XML file, resolving `<include path>` relative to the
/// including file (recursively; cycles are an error).
pub fn parse_file(path: &Path) -> Result<Document, ParseError> {
    let text = read_file(path, Pos::default())?;
    parse_str_at(&text, path)
}

/// Parses one node element given as an XML fragment (e.g. `<Wait msec="5"/>`
/// or a whole subtree), as used by the edit language. Names are read as v4.
pub fn parse_fragment(text: &str) -> Result<XmlNode, ParseError> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(too_large(text.len()));
    }
    let doc = roxml(text)?;
    let mut ctx = Ctx::default();
    let root = doc.root_element();
    parse_node(&doc, root, 1, false, &mut ctx)
}

#[derive(Default)]
struct Ctx {
    /// Canonical paths of the files being parsed (include stack).
    stack: Vec<PathBuf>,
    /// Tree nodes created so far.
    nodes: usize,
}

fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

fn read_file(path: &Path, pos: Pos) -> Result<String, ParseError> {
    let meta = std::fs::metadata(path).map_err(|e| {
        ParseError::new(
            ParseErrorKind::Io,
            pos,
            format!("cannot read `{}`: {e}", path.display()),
        )
    })?;
    if meta.len() > MAX_INPUT_BYTES as u64 {
        return Err(too_large(meta.len() as usize).in_file(path));
    }
    std::fs::read_to_string(path).map_err(|e| {
        ParseError::new(
            ParseErrorKind::Io,
            pos,
            format!("cannot read `{}`: {e}", path.display()),
        )
    })
}

fn too_large(len: usize) -> ParseError {
    ParseError::new(
        ParseErrorKind::TooLarge,
        Pos::default(),
        format!("input is {len} bytes; the limit is {MAX_INPUT_BYTES}"),
    )
}

fn roxml(text: &str) -> Result<roxmltree::Document<'_>, ParseError> {
    // A new document: forget the line table of the previous one (its buffer
    // may have been freed and this one allocated at the same address).
    LINE_TABLE.with(|c| c.borrow_mut().starts.clear());
    let opts = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: (MAX_NODES as u32).saturating_mul(8),
        ..Default::default()
    };
    roxmltree::Document::parse_with_options(text, opts).map_err(|e| {
        let p = e.pos();
        ParseError::new(
            ParseErrorKind::Xml,
            Pos {
                line: p.row,
                col: p.col,
            },
            format!("malformed XML: {e}"),
        )
    })
}

/// Line-start offsets of the text being parsed (roxmltree's `text_pos_at`
/// rescans from the start on every call, which made parsing quadratic in the
/// document size), whether the text is ASCII (columns are then byte
/// distances), and the last position computed (columns of non-ASCII lines are
/// counted forward from it).
#[derive(Default)]
struct LineTable {
    key: (usize, usize),
    starts: Vec<usize>,
    ascii: bool,
    last: (usize, usize, usize),
}

thread_local! {
    static LINE_TABLE: std::cell::RefCell<LineTable> = std::cell::RefCell::new(LineTable::default());
}

fn pos_of(doc: &roxmltree::Document<'_>, offset: usize) -> Pos {
    let text = doc.input_text();
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    LINE_TABLE.with(|cell| {
        let mut t = cell.borrow_mut();
        let key = (text.as_ptr() as usize, text.len());
        if t.key != key || t.starts.is_empty() {
            t.starts.clear();
            t.starts.push(0);
            t.starts
                .extend(text.match_indices('\n').map(|(i, _)| i + 1));
            t.ascii = text.is_ascii();
            t.key = key;
            t.last = (0, 0, 0);
        }
        let line = t.starts.partition_point(|&start| start <= offset);
        let start = t.starts[line - 1];
        let col = if t.ascii {
            offset - start
        } else {
            let (l_line, l_off, l_col) = t.last;
            let col = if l_line == line && l_off <= offset {
                l_col + text[l_off..offset].chars().count()
            } else {
                text[start..offset].chars().count()
            };
            t.last = (line, offset, col);
            col
        };
        Pos {
            line: line as u32,
            col: col as u32 + 1,
        }
    })
}

fn node_pos(doc: &roxmltree::Document<'_>, n: roxmltree::Node<'_, '_>) -> Pos {
    pos_of(doc, n.range().start)
}

fn parse_text(text: &str, file: Option<&Path>, ctx: &mut Ctx) -> Result<Document, ParseError> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(too_large(text.len()));
    }
    let xml = roxml(text)?;
    let root = xml.root_element();
    if root.tag_name().name() != "root" {
        return Err(ParseError::new(
            ParseErrorKind::NotRoot,
            node_pos(&xml, root),
            format!(
                "the root element must be <root>, found <{}>",
                root.tag_name().name()
            ),
        ));
    }
    let format = root.attribute("BTCPP_format").map(str::to_string);
    let v3 = match format.as_deref().map(str::trim) {
        None | Some("4") => false,
        Some("3") => true,
        Some(other) => {
            let a = root.attribute_node("BTCPP_format").expect("present");
            return Err(ParseError::new(
                ParseErrorKind::UnsupportedFormat,
                pos_of(&xml, a.range_value().start),
                format!("BTCPP_format=\"{other}\" is not supported (expected \"4\" or \"3\")"),
            ));
        }
    };
    let mut out = Document {
        format,
        main_tree: root.attribute("main_tree_to_execute").map(str::to_string),
        ..Default::default()
    };

    let tree_elems: Vec<_> = root
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "BehaviorTree")
        .collect();
    let has_includes = root
        .children()
        .any(|c| c.is_element() && c.tag_name().name() == "include");

    let mut included: Vec<TreeDef> = Vec::new();
    let mut own: Vec<TreeDef> = Vec::new();
    let mut seen_models = false;
    let mut pending_comments: Vec<String> = Vec::new();
    for child in root.children() {
        if child.is_comment() {
            pending_comments.push(child.text().unwrap_or("").trim().to_string());
            continue;
        }
        if !child.is_element() {
            continue;
        }
        let pos = node_pos(&xml, child);
        match child.tag_name().name() {
            "include" => {
                let path = child
                    .attribute("path")
                    .filter(|p| !p.trim().is_empty())
                    .ok_or_else(|| {
                        ParseError::new(
                            ParseErrorKind::MissingAttribute,
                            pos,
                            "<include> needs a `path` attribute",
                        )
                    })?;
                out.includes.push(path.to_string());
                let Some(file) = file else { continue };
                let target = Path::new(path);
                if child.attribute("ros_pkg").is_some() && !target.is_absolute() {
                    return Err(ParseError::new(
                        ParseErrorKind::UnsupportedInclude,
                        pos,
                        format!("<include ros_pkg=…> needs ROS; cannot resolve `{path}`"),
                    ));
                }
                let resolved = if target.is_absolute() {
                    target.to_path_buf()
                } else {
                    file.parent().unwrap_or(Path::new(".")).join(target)
                };
                let canon = canonical(&resolved);
                if ctx.stack.contains(&canon) {
                    return Err(ParseError::new(
                        ParseErrorKind::IncludeCycle,
                        pos,
                        format!("include cycle: `{}` includes itself", resolved.display()),
                    ));
                }
                if ctx.stack.len() >= MAX_INCLUDE_DEPTH {
                    return Err(ParseError::new(
                        ParseErrorKind::TooDeep,
                        pos,
                        format!("includes nested deeper than {MAX_INCLUDE_DEPTH}"),
                    ));
                }
                let sub_text = read_file(&resolved, pos)?;
                ctx.stack.push(canon);
                let sub = parse_text(&sub_text, Some(&resolved), ctx)
                    .map_err(|e| e.in_file(&resolved));
                ctx.stack.pop();
                let sub = sub?;
                for mut t in sub.trees {
                    if t.source.is_none() {
                        t.source = Some(resolved.display().to_string());
                    }
                    included.retain(|o| o.id != t.id);
                    included.push(t);
                }
                for m in sub.models {
                    if !out.models.iter().any(|o| o.id == m.id) {
                        out.models.push(m);
                    }
                }
                pending_comments.clear();
            }
            "BehaviorTree" => {
                let id = match child.attribute("ID") {
                    Some(id) => id.to_string(),
                    None if tree_elems.len() == 1 && !has_includes => DEFAULT_TREE_ID.to_string(),
                    None => {
                        return Err(ParseError::new(
                            ParseErrorKind::MissingAttribute,
                            pos,
                            "<BehaviorTree> needs an `ID` when the document has more than one tree",
                        ))
                    }
                };
                if own.iter().any(|t| t.id == id) {
                    return Err(ParseError::new(
                        ParseErrorKind::DuplicateTree,
                        pos,
                        format!("tree `{id}` is defined twice"),
                    ));
                }
                let elems: Vec<_> = child.children().filter(|c| c.is_element()).collect();
                if elems.len() != 1 {
                    return Err(ParseError::new(
                        ParseErrorKind::TreeChildCount,
                        pos,
                        format!(
                            "<BehaviorTree ID=\"{id}\"> must have exactly one child element, found {}",
                            elems.len()
                        ),
                    ));
                }
                let mut root_node = parse_node(&xml, elems[0], 1, v3, ctx)?;
                let mut lead = comments_before(elems[0]);
                if !lead.is_empty() {
                    lead.append(&mut root_node.comments);
                    root_node.comments = lead;
                }
                own.push(TreeDef {
                    id,
                    root: root_node,
                    pos,
                    source: None,
                    comments: std::mem::take(&mut pending_comments),
                });
            }
            "TreeNodesModel" => {
                if seen_models {
                    return Err(ParseError::new(
                        ParseErrorKind::DuplicateModels,
                        pos,
                        "a document may contain at most one <TreeNodesModel>",
                    ));
                }
                seen_models = true;
                for m in parse_models(&xml, child)? {
                    out.models.retain(|o| o.id != m.id);
                    out.models.push(m);
                }
                pending_comments.clear();
            }
            other => {
                return Err(ParseError::new(
                    ParseErrorKind::UnexpectedElement,
                    pos,
                    format!(
                        "unexpected <{other}> under <root> (allowed: BehaviorTree, include, TreeNodesModel)"
                    ),
                ))
            }
        }
    }
    included.retain(|t| !own.iter().any(|o| o.id == t.id));
    out.trees = included;
    out.trees.extend(own);
    Ok(out)
}

/// Comments between an element and its previous element sibling.
fn comments_before(n: roxmltree::Node<'_, '_>) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = n.prev_sibling();
    while let Some(s) = cur {
        if s.is_element() {
            break;
        }
        if s.is_comment() {
            out.push(s.text().unwrap_or("").trim().to_string());
        }
        cur = s.prev_sibling();
    }
    out.reverse();
    out
}

fn explicit_kind(name: &str) -> Option<ExplicitKind> {
    Some(match name {
        "Action" => ExplicitKind::Action,
        "Condition" => ExplicitKind::Condition,
        "Control" => ExplicitKind::Control,
        "Decorator" => ExplicitKind::Decorator,
        _ => return None,
    })
}

fn parse_node(
    xml: &roxmltree::Document<'_>,
    el: roxmltree::Node<'_, '_>,
    depth: usize,
    v3: bool,
    ctx: &mut Ctx,
) -> Result<XmlNode, ParseError> {
    let pos = node_pos(xml, el);
    if depth > MAX_DEPTH {
        return Err(ParseError::new(
            ParseErrorKind::TooDeep,
            pos,
            format!("maximum XML nesting depth ({MAX_DEPTH}) exceeded"),
        ));
    }
    ctx.nodes += 1;
    if ctx.nodes > MAX_NODES {
        return Err(ParseError::new(
            ParseErrorKind::TooManyNodes,
            pos,
            format!("more than {MAX_NODES} nodes"),
        ));
    }
    let tag = el.tag_name().name();
    let (mut id, form) = match explicit_kind(tag) {
        Some(kind) => {
            let id = el
                .attribute("ID")
                .filter(|s| !s.is_empty())
                .ok_or_else(|| {
                    ParseError::new(
                        ParseErrorKind::MissingAttribute,
                        pos,
                        format!("<{tag}> (explicit form) needs an `ID` attribute"),
                    )
                })?;
            (id.to_string(), ElementForm::Explicit(kind))
        }
        None => (tag.to_string(), ElementForm::Compact),
    };
    let mut attrs: Vec<Attr> = el
        .attributes()
        .filter(|a| !(matches!(form, ElementForm::Explicit(_)) && a.name() == "ID"))
        .map(|a| Attr {
            name: a.name().to_string(),
            value: a.value().to_string(),
            pos: pos_of(xml, a.range_value().start),
        })
        .collect();
    if let Some(dup) = attrs
        .iter()
        .enumerate()
        .find(|(i, a)| attrs[..*i].iter().any(|b| b.name == a.name))
        .map(|(_, a)| a)
    {
        return Err(ParseError::new(
            ParseErrorKind::DuplicateAttribute,
            dup.pos,
            format!("attribute `{}` appears twice on <{tag}>", dup.name),
        ));
    }
    if v3 {
        map_v3(&mut id, &mut attrs);
        let mut seen = HashSet::new();
        attrs.retain(|a| seen.insert(a.name.clone()));
    }
    let mut children = Vec::new();
    for c in el.children().filter(|c| c.is_element()) {
        let mut child = parse_node(xml, c, depth + 1, v3, ctx)?;
        child.comments = comments_before(c);
        children.push(child);
    }
    Ok(XmlNode {
        id,
        form,
        attrs,
        children,
        pos,
        comments: Vec::new(),
    })
}

fn rename_attr(attrs: &mut [Attr], from: &str, to: &str) {
    if attrs.iter().any(|a| a.name == to) {
        return;
    }
    for a in attrs.iter_mut().filter(|a| a.name == from) {
        a.name = to.to_string();
    }
}

/// Maps v3 node and port names to v4 (spec §15).
fn map_v3(id: &mut String, attrs: &mut [Attr]) {
    // A v3 attribute is renamed only when its v4 name is not written too.
    match id.as_str() {
        "SequenceStar" => *id = "SequenceWithMemory".into(),
        "RetryUntilSuccesful" => *id = "RetryUntilSuccessful".into(),
        "SubTreePlus" => {
            *id = "SubTree".into();
            rename_attr(attrs, "__autoremap", "_autoremap");
        }
        "SubTree" => {
            rename_attr(attrs, "__shared_blackboard", "_autoremap");
            rename_attr(attrs, "__autoremap", "_autoremap");
            for a in attrs.iter_mut() {
                let reserved = a.name == "ID" || a.name == "name" || a.name.starts_with('_');
                let v = a.value.trim();
                let is_ref = v.starts_with('{') && v.ends_with('}');
                if !(reserved || is_ref || v.is_empty()) {
                    a.value = format!("{{{v}}}");
                }
            }
        }
        "Parallel" => {
            rename_attr(attrs, "success_threshold", "success_count");
            rename_attr(attrs, "failure_threshold", "failure_count");
        }
        _ => {}
    }
}

fn parse_models(
    xml: &roxmltree::Document<'_>,
    el: roxmltree::Node<'_, '_>,
) -> Result<Vec<NodeModel>, ParseError> {
    let mut out: Vec<NodeModel> = Vec::new();
    for m in el.children().filter(|c| c.is_element()) {
        let pos = node_pos(xml, m);
        let kind = match m.tag_name().name() {
            "Action" => NodeKind::Action,
            "Condition" => NodeKind::Condition,
            "Control" => NodeKind::Control,
            "Decorator" => NodeKind::Decorator,
            "SubTree" => NodeKind::SubTree,
            other => {
                return Err(ParseError::new(
                    ParseErrorKind::BadModel,
                    pos,
                    format!(
                        "unexpected <{other}> in <TreeNodesModel> (allowed: Action, Condition, Control, Decorator, SubTree)"
                    ),
                ))
            }
        };
        let id = m.attribute("ID").filter(|s| !s.is_empty()).ok_or_else(|| {
            ParseError::new(
                ParseErrorKind::BadModel,
                pos,
                format!(
                    "<{}> in <TreeNodesModel> needs an `ID`",
                    m.tag_name().name()
                ),
            )
        })?;
        let mut model = NodeModel {
            id: id.to_string(),
            kind,
            description: m.attribute("description").unwrap_or("").to_string(),
            ports: Vec::new(),
            builtin: false,
        };
        let mut names = HashSet::new();
        for p in m.children().filter(|c| c.is_element()) {
            let ppos = node_pos(xml, p);
            let direction = match p.tag_name().name() {
                "input_port" => PortDirection::Input,
                "output_port" => PortDirection::Output,
                "inout_port" => PortDirection::InOut,
                "MetadataFields" => {
                    for md in p.children().filter(|c| c.is_element()) {
                        if let Some(d) = md.attribute("description") {
                            model.description = d.to_string();
                        }
                    }
                    continue;
                }
                "description" => {
                    model.description = p.text().unwrap_or("").trim().to_string();
                    continue;
                }
                other => {
                    return Err(ParseError::new(
                        ParseErrorKind::BadModel,
                        ppos,
                        format!("unexpected <{other}> in model `{id}` (allowed: input_port, output_port, inout_port, MetadataFields)"),
                    ))
                }
            };
            let name = p
                .attribute("name")
                .filter(|s| !s.is_empty())
                .ok_or_else(|| {
                    ParseError::new(
                        ParseErrorKind::BadModel,
                        ppos,
                        format!("a port of model `{id}` has no `name`"),
                    )
                })?;
            if !names.insert(name.to_string()) {
                return Err(ParseError::new(
                    ParseErrorKind::BadModel,
                    ppos,
                    format!("port `{name}` of model `{id}` is declared twice"),
                ));
            }
            let range = match p.attribute("range") {
                None => None,
                Some(r) => Some(parse_range(r).ok_or_else(|| {
                    ParseError::new(
                        ParseErrorKind::BadModel,
                        ppos,
                        format!("port `{name}`: range=\"{r}\" is not `min;max`"),
                    )
                })?),
            };
            model.ports.push(PortModel {
                name: name.to_string(),
                direction,
                type_name: p.attribute("type").unwrap_or("").to_string(),
                description: p.text().unwrap_or("").trim().to_string(),
                default: p.attribute("default").map(str::to_string),
                unit: p.attribute("unit").map(str::to_string),
                range,
                format: p.attribute("format").map(str::to_string),
            });
        }
        out.retain(|o| o.id != model.id);
        out.push(model);
    }
    Ok(out)
}

/// Parses `"min;max"` (srdrone's extension attribute `range` on model ports).
pub(crate) fn parse_range(s: &str) -> Option<(f64, f64)> {
    let (a, b) = s.split_once(';')?;
    let lo: f64 = a.trim().parse().ok()?;
    let hi: f64 = b.trim().parse().ok()?;
    (lo <= hi).then_some((lo, hi))
}
