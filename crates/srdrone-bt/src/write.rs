//! Writing a [`Document`] back to BehaviorTree.CPP v4 XML, in one canonical
//! layout (this is `srdrone bt fmt`).
//!
//! The canonical form:
//! - `<?xml version="1.0" encoding="UTF-8"?>`, then `<root BTCPP_format="4">`
//!   (always `"4"`: a v3 document has already been mapped to v4 names by the
//!   parser) with `main_tree_to_execute` when set;
//! - `<include>`s, then the document's own `<BehaviorTree>`s (trees that came
//!   through an include stay in their file), then `<TreeNodesModel>`;
//! - two spaces of indentation per level, one element per line, `/>` for
//!   elements without children;
//! - attributes in their stored order ([`write`]), or, with [`format`]
//!   (`srdrone bt fmt`), in a stable order: `ID` (explicit form or SubTree),
//!   `name`, the remaining attributes in their source order, then the
//!   `_`-prefixed ones (`_skipIf`, `_autoremap`, …) in their source order;
//! - comments preceding an element are written before it, one
//!   `<!-- … -->` each;
//! - attribute values escape `& < > "` and tab/newline/carriage return (so
//!   that they survive attribute-value normalisation), text escapes `& < >`.
//!
//! Parsing the output of [`write`] gives the same [`Document`] up to
//! positions and the `format` field (see the round-trip tests); [`format`] is
//! idempotent.

use crate::document::{Document, ElementForm, ExplicitKind, TreeDef, XmlNode};
use crate::manifest::{Manifest, NodeKind, NodeModel, PortDirection};

/// Which trees [`write_with`] emits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum TreeSelection {
    /// `<include>` elements plus the trees defined in the file itself
    /// (the default: reproduces the file).
    #[default]
    OwnWithIncludes,
    /// Every tree, included ones inlined; no `<include>` elements.
    Flattened,
}

/// The canonical format of `srdrone bt fmt`: [`canonicalize`]d, then
/// [`write`]n.
pub fn format(doc: &Document) -> String {
    let mut d = doc.clone();
    canonicalize(&mut d);
    write(&d)
}

/// Puts every node's attributes into the canonical order (see the module
/// docs). Semantics are unchanged: attribute order carries no meaning.
pub fn canonicalize(doc: &mut Document) {
    fn walk(n: &mut XmlNode) {
        let order = canonical_attr_order(n);
        let old = std::mem::take(&mut n.attrs);
        let mut slots: Vec<Option<crate::document::Attr>> = old.into_iter().map(Some).collect();
        n.attrs = order.into_iter().filter_map(|i| slots[i].take()).collect();
        for c in &mut n.children {
            walk(c);
        }
    }
    for t in &mut doc.trees {
        walk(&mut t.root);
    }
}

/// Serialises `doc` (own trees plus `<include>`s), attributes in stored order.
pub fn write(doc: &Document) -> String {
    write_with(doc, TreeSelection::OwnWithIncludes)
}

/// Serialises `doc`, choosing which trees to emit.
pub fn write_with(doc: &Document, sel: TreeSelection) -> String {
    let mut w = Writer::default();
    w.out
        .push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    w.out.push_str("<root BTCPP_format=\"4\"");
    if let Some(m) = &doc.main_tree {
        w.attr("main_tree_to_execute", m);
    }
    w.out.push_str(">\n");
    if sel == TreeSelection::OwnWithIncludes {
        for inc in &doc.includes {
            w.indent(1);
            w.out.push_str("<include");
            w.attr("path", inc);
            w.out.push_str("/>\n");
        }
    }
    for t in &doc.trees {
        if sel == TreeSelection::OwnWithIncludes && t.source.is_some() {
            continue;
        }
        w.tree(t);
    }
    if !doc.models.is_empty() {
        w.models(doc.models.iter(), 1);
    }
    w.out.push_str("</root>\n");
    w.out
}

/// Serialises one node (and its subtree) as an XML fragment, without a
/// trailing newline, e.g. for edit operations and LLM prompts.
pub fn write_node(node: &XmlNode) -> String {
    let mut w = Writer::default();
    w.node(node, 0);
    while w.out.ends_with('\n') {
        w.out.pop();
    }
    w.out
}

/// A Groot2-compatible `<root><TreeNodesModel>` document of the models in
/// `manifest` (built-in ones only when `include_builtin`). srdrone's
/// extensions `unit`, `range="min;max"` and `format` are written as extra
/// port attributes (Groot2 ignores them; the parser reads them back).
pub fn tree_nodes_model(manifest: &Manifest, include_builtin: bool) -> String {
    let mut w = Writer::default();
    w.out
        .push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<root BTCPP_format=\"4\">\n");
    w.models(
        manifest
            .nodes
            .iter()
            .filter(|n| include_builtin || !n.builtin),
        1,
    );
    w.out.push_str("</root>\n");
    w.out
}

/// Escapes text for an attribute value in double quotes.
pub fn escape_attr(s: &str) -> String {
    escape(s, true)
}

/// Escapes character data.
pub fn escape_text(s: &str) -> String {
    escape(s, false)
}

/// Escapes markup characters and carriage returns; in attributes also
/// quotes, newlines and tabs (which attribute normalisation would lose).
fn escape(s: &str, attr: bool) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '\r' => o.push_str("&#13;"),
            '"' if attr => o.push_str("&quot;"),
            '\n' if attr => o.push_str("&#10;"),
            '\t' if attr => o.push_str("&#9;"),
            c => o.push(c),
        }
    }
    o
}

/// Makes `s` safe inside `<!-- … -->` (no `--`, no trailing `-`).
fn comment_text(s: &str) -> String {
    let mut o = s.replace("--", "- -");
    while o.contains("--") {
        o = o.replace("--", "- -");
    }
    if o.ends_with('-') {
        o.push(' ');
    }
    o
}

/// The element name of a node as it is written.
pub fn element_name(node: &XmlNode) -> &str {
    match node.form {
        ElementForm::Compact | ElementForm::Explicit(ExplicitKind::SubTree) => &node.id,
        ElementForm::Explicit(ExplicitKind::Action) => "Action",
        ElementForm::Explicit(ExplicitKind::Condition) => "Condition",
        ElementForm::Explicit(ExplicitKind::Control) => "Control",
        ElementForm::Explicit(ExplicitKind::Decorator) => "Decorator",
    }
}

/// Indices of `node.attrs` in canonical order (see the module docs).
pub fn canonical_attr_order(node: &XmlNode) -> Vec<usize> {
    let rank = |name: &str| match name {
        "ID" => 0,
        "name" => 1,
        n if n.starts_with('_') => 3,
        _ => 2,
    };
    let mut idx: Vec<usize> = (0..node.attrs.len()).collect();
    idx.sort_by_key(|&i| rank(&node.attrs[i].name));
    idx
}

#[derive(Default)]
struct Writer {
    out: String,
}

impl Writer {
    fn indent(&mut self, level: usize) {
        for _ in 0..level {
            self.out.push_str("  ");
        }
    }

    fn attr(&mut self, name: &str, value: &str) {
        self.out.push(' ');
        self.out.push_str(name);
        self.out.push_str("=\"");
        self.out.push_str(&escape_attr(value));
        self.out.push('"');
    }

    fn comments(&mut self, comments: &[String], level: usize) {
        for c in comments {
            self.indent(level);
            self.out.push_str("<!-- ");
            self.out.push_str(&comment_text(c));
            self.out.push_str(" -->\n");
        }
    }

    fn tree(&mut self, t: &TreeDef) {
        self.comments(&t.comments, 1);
        self.indent(1);
        self.out.push_str("<BehaviorTree");
        self.attr("ID", &t.id);
        self.out.push_str(">\n");
        self.node(&t.root, 2);
        self.indent(1);
        self.out.push_str("</BehaviorTree>\n");
    }

    fn node(&mut self, n: &XmlNode, level: usize) {
        self.comments(&n.comments, level);
        self.indent(level);
        let name = element_name(n);
        self.out.push('<');
        self.out.push_str(name);
        if matches!(n.form, ElementForm::Explicit(k) if k != ExplicitKind::SubTree) {
            self.attr("ID", &n.id);
        }
        for a in &n.attrs {
            self.attr(&a.name, &a.value);
        }
        if n.children.is_empty() {
            self.out.push_str("/>\n");
            return;
        }
        self.out.push_str(">\n");
        for c in &n.children {
            self.node(c, level + 1);
        }
        self.indent(level);
        self.out.push_str("</");
        self.out.push_str(name);
        self.out.push_str(">\n");
    }

    fn models<'a>(&mut self, models: impl Iterator<Item = &'a NodeModel>, level: usize) {
        self.indent(level);
        self.out.push_str("<TreeNodesModel>\n");
        for m in models {
            self.indent(level + 1);
            let tag = match m.kind {
                NodeKind::Action => "Action",
                NodeKind::Condition => "Condition",
                NodeKind::Control => "Control",
                NodeKind::Decorator => "Decorator",
                NodeKind::SubTree => "SubTree",
            };
            self.out.push('<');
            self.out.push_str(tag);
            self.attr("ID", &m.id);
            if m.ports.is_empty() && m.description.is_empty() {
                self.out.push_str("/>\n");
                continue;
            }
            self.out.push_str(">\n");
            for p in &m.ports {
                self.indent(level + 2);
                let ptag = match p.direction {
                    PortDirection::Input => "input_port",
                    PortDirection::Output => "output_port",
                    PortDirection::InOut => "inout_port",
                };
                self.out.push('<');
                self.out.push_str(ptag);
                self.attr("name", &p.name);
                if !p.type_name.is_empty() {
                    self.attr("type", &p.type_name);
                }
                if let Some(d) = &p.default {
                    self.attr("default", d);
                }
                if let Some(u) = &p.unit {
                    self.attr("unit", u);
                }
                if let Some((lo, hi)) = p.range {
                    self.attr("range", &format!("{lo};{hi}"));
                }
                if let Some(f) = &p.format {
                    self.attr("format", f);
                }
                if p.description.is_empty() {
                    self.out.push_str("/>\n");
                } else {
                    self.out.push('>');
                    self.out.push_str(&escape_text(&p.description));
                    self.out.push_str("</");
                    self.out.push_str(ptag);
                    self.out.push_str(">\n");
                }
            }
            if !m.description.is_empty() {
                self.indent(level + 2);
                self.out.push_str("<MetadataFields>\n");
                self.indent(level + 3);
                self.out.push_str("<Metadata");
                self.attr("description", &m.description);
                self.out.push_str("/>\n");
                self.indent(level + 2);
                self.out.push_str("</MetadataFields>\n");
            }
            self.indent(level + 1);
            self.out.push_str("</");
            self.out.push_str(tag);
            self.out.push_str(">\n");
        }
        self.indent(level);
        self.out.push_str("</TreeNodesModel>\n");
    }
}
