//! Writing trees as BehaviorTree.CPP v4 XML with step comments, and small
//! helpers for node paths (the edit language's addresses).

use srdrone_bt::document::{Document, XmlNode};

/// Escapes an attribute value.
pub fn escape_attr(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            _ => o.push(c),
        }
    }
    o
}

fn comment_text(s: &str) -> String {
    // "--" may not appear inside an XML comment.
    s.replace("--", "- -")
}

/// Writes one node (and its subtree) at `indent` levels, comments first.
pub fn write_node(node: &XmlNode, indent: usize, out: &mut String) {
    let pad = "  ".repeat(indent);
    for c in &node.comments {
        out.push_str(&format!("{pad}<!-- {} -->\n", comment_text(c)));
    }
    out.push_str(&pad);
    out.push('<');
    out.push_str(&node.id);
    for a in &node.attrs {
        out.push_str(&format!(" {}=\"{}\"", a.name, escape_attr(&a.value)));
    }
    if node.children.is_empty() {
        out.push_str("/>\n");
        return;
    }
    out.push_str(">\n");
    for c in &node.children {
        write_node(c, indent + 1, out);
    }
    out.push_str(&format!("{pad}</{}>\n", node.id));
}

/// A whole v4 document with one `MainTree`.
pub fn write_document(root: &XmlNode) -> String {
    let mut out = String::from("<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"MainTree\">\n");
    write_node(root, 2, &mut out);
    out.push_str("  </BehaviorTree>\n</root>\n");
    out
}

/// A node fragment (for `insert_child` / `replace_*` edits), no comments.
pub fn fragment(node: &XmlNode) -> String {
    let mut n = node.clone();
    strip_comments(&mut n);
    let mut out = String::new();
    write_node(&n, 0, &mut out);
    out.trim_end().to_string()
}

fn strip_comments(n: &mut XmlNode) {
    n.comments.clear();
    for c in &mut n.children {
        strip_comments(c);
    }
}

/// Every node of the main tree with its path (`MainTree/Sequence[0]/…`),
/// depth first, pre-order.
pub fn node_paths(doc: &Document) -> Vec<(String, &XmlNode)> {
    let mut out = Vec::new();
    if let Some(t) = doc.main_tree_def() {
        walk(&t.root, &format!("{}/{}[0]", t.id, t.root.id), &mut out);
    }
    out
}

fn walk<'a>(n: &'a XmlNode, path: &str, out: &mut Vec<(String, &'a XmlNode)>) {
    out.push((path.to_string(), n));
    for (i, c) in n.children.iter().enumerate() {
        walk(c, &format!("{path}/{}[{i}]", c.id), out);
    }
}

/// A node element built in code: `id` with attributes.
pub fn node(id: &str, attrs: &[(&str, String)]) -> XmlNode {
    let mut n = XmlNode::new(id);
    for (k, v) in attrs {
        n.set_attr(k, v.clone());
    }
    n
}

/// A node with children.
pub fn parent(id: &str, attrs: &[(&str, String)], children: Vec<XmlNode>) -> XmlNode {
    let mut n = node(id, attrs);
    n.children = children;
    n
}

/// Adds a step comment to a node.
pub fn with_comment(mut n: XmlNode, c: impl Into<String>) -> XmlNode {
    n.comments.push(c.into());
    n
}
