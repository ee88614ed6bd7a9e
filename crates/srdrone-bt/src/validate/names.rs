//! Name rules (§14.6): model names (tree IDs, node IDs, SubTree IDs) have
//! no forbidden characters and are not `Root`; a tree ID must not shadow a
//! registered node; SubTree instance names (used in instance paths) have no
//! forbidden characters and are unique within a tree definition.

use std::collections::HashMap;

use super::{Code, Cx, Diagnostic, Severity};

/// The first forbidden character of a model/port name, if any: space, tab,
/// newline, CR, `< > & " ' / \ : * ? | .`, or an ASCII control character.
pub fn forbidden_char(name: &str) -> Option<char> {
    name.chars().find(|c| {
        matches!(
            c,
            ' ' | '\t'
                | '\n'
                | '\r'
                | '<'
                | '>'
                | '&'
                | '"'
                | '\''
                | '/'
                | '\\'
                | ':'
                | '*'
                | '?'
                | '|'
                | '.'
        ) || (*c as u32) < 32
            || *c as u32 == 127
    })
}

/// Why `name` is not a valid model name, if it is not.
pub fn model_name_problem(name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("is empty".into());
    }
    if name == "Root" {
        return Some("`Root` is reserved".into());
    }
    forbidden_char(name).map(|c| format!("contains the forbidden character {c:?}"))
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    for t in &cx.doc.trees {
        if let Some(p) = model_name_problem(&t.id) {
            let code = if t.id == "Root" {
                Code::ReservedName
            } else {
                Code::BadName
            };
            out.push(cx.tree_diag(t, code, Severity::Error, format!("tree ID `{}` {p}", t.id)));
        }
        if cx.model(&t.id).is_some() || t.id == "SubTree" {
            let mut d = cx.tree_diag(
                t,
                Code::TreeShadowsNode,
                Severity::Error,
                format!("tree ID `{}` is also the ID of a registered node", t.id),
            );
            d.suggestion = Some(format!("rename the tree, e.g. `{}Tree`", t.id));
            out.push(d);
        }
    }
    let mut seen: HashMap<(&str, &str), ()> = HashMap::new();
    for v in cx.nodes() {
        let n = v.node;
        if let Some(p) = model_name_problem(&n.id) {
            out.push(cx.diag(
                v,
                if n.id == "Root" {
                    Code::ReservedName
                } else {
                    Code::BadName
                },
                Severity::Error,
                None,
                format!("node ID `{}` {p}", n.id),
            ));
        }
        if n.id != "SubTree" {
            continue;
        }
        if let Some(target) = n.attr("ID") {
            if let Some(p) = model_name_problem(target) {
                out.push(cx.diag(
                    v,
                    Code::BadName,
                    Severity::Error,
                    Some("ID"),
                    format!("SubTree ID `{target}` {p}"),
                ));
            }
        }
        if let Some(name) = n.attr("name") {
            if let Some(c) = forbidden_char(name) {
                out.push(cx.diag(
                    v,
                    Code::BadName,
                    Severity::Warning,
                    Some("name"),
                    format!("SubTree instance name `{name}` contains {c:?}, which breaks instance paths"),
                ));
            }
            if seen.insert((v.tree.id.as_str(), name), ()).is_some() {
                let mut d = cx.diag(
                    v,
                    Code::DuplicateSubtreePath,
                    Severity::Error,
                    Some("name"),
                    format!(
                        "two SubTrees in tree `{}` are named `{name}`; their instance paths collide",
                        v.tree.id
                    ),
                );
                d.suggestion = Some("give each SubTree a unique `name`".into());
                out.push(d);
            }
        }
    }
}
