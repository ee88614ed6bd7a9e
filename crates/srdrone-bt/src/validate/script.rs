//! Scripts: the `code` of `Script`/`ScriptCondition`, `Precondition`'s
//! `if`, and the eight pre/post-condition attributes. An empty script
//! (nothing but whitespace and `;`) is an error (§12.2).
//!
//! Syntax checking with the engine's script parser is added once
//! `crate::script` provides one.

use super::{Code, Cx, Diagnostic, Severity, SCRIPT_ATTRS};

/// The attributes of `node_id` that hold scripts.
pub fn script_attributes(node_id: &str) -> Vec<&'static str> {
    let mut v: Vec<&'static str> = SCRIPT_ATTRS.to_vec();
    match node_id {
        "Script" | "ScriptCondition" => v.push("code"),
        "Precondition" => v.push("if"),
        _ => {}
    }
    v
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    for v in cx.nodes() {
        for name in script_attributes(&v.node.id) {
            let Some(code) = v.node.attr(name) else {
                continue;
            };
            if code.chars().all(|c| c.is_whitespace() || c == ';') {
                let mut d = cx.diag(
                    v,
                    Code::EmptyScript,
                    Severity::Error,
                    Some(name),
                    format!("`{name}` is an empty script"),
                );
                d.suggestion = Some(format!("write a statement, or remove `{name}`"));
                out.push(d);
            }
        }
    }
}
