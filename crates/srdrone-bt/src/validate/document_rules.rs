//! Document-level rules: `BTCPP_format` present (quirk Q11), the main tree
//! resolvable (§14.4).

use super::{suggest, Code, Cx, Diagnostic, Severity};
use crate::document::Pos;

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    let doc = cx.doc;
    let d = |code, severity, message: String, suggestion: Option<String>| Diagnostic {
        code,
        severity,
        message,
        pos: Pos { line: 1, col: 1 },
        file: None,
        tree: None,
        path: None,
        attribute: None,
        suggestion,
    };
    if doc.format.is_none() {
        out.push(d(
            Code::MissingFormat,
            Severity::Warning,
            "<root> has no BTCPP_format attribute; it is read as version 4".into(),
            Some("add BTCPP_format=\"4\" to <root>".into()),
        ));
    }
    if let Some(m) = &doc.main_tree {
        if doc.tree(m).is_none() {
            let ids = doc.trees.iter().map(|t| t.id.as_str());
            let sug = suggest::closest(m, ids.clone())
                .map(|c| format!("did you mean `{c}`?"))
                .or_else(|| Some(format!("trees: {}", suggest::list(ids))));
            out.push(d(
                Code::UnknownMainTree,
                Severity::Error,
                format!("main_tree_to_execute=\"{m}\" names no <BehaviorTree>"),
                sug,
            ));
        }
    } else if doc.main_tree_id().is_none() && !doc.trees.is_empty() {
        out.push(d(
            Code::AmbiguousMainTree,
            Severity::Warning,
            format!(
                "{} trees and no main_tree_to_execute: the tree to run must be named by the caller",
                doc.trees.len()
            ),
            Some("add main_tree_to_execute=\"…\" to <root>".into()),
        ));
    }
}
