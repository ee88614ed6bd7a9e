//! Scripts: the `code` of `Script`/`ScriptCondition`, `Precondition`'s
//! `if`, and the eight pre/post-condition attributes, parsed with the
//! engine's own parser ([`crate::script`]). An empty script (nothing but
//! whitespace and `;`) is an error (§12.2). A script that BehaviorTree.CPP
//! accepts (compat dialect) but strict mode rejects (e.g. statements
//! without `;` between them, quirk Q16) is a warning. Positions point into
//! the attribute value (exact for single-line scripts without entities).

use super::{Code, Cx, Diagnostic, Severity, SCRIPT_ATTRS};
use crate::document::Pos;
use crate::script::{parse_with, Dialect, ScriptError};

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
                continue;
            }
            if code.trim_start().starts_with('{') && code.trim_end().ends_with('}') {
                // A blackboard reference (`code="{script_key}"`): read at run time.
                continue;
            }
            let at = |e: &ScriptError| {
                let base = v.node.attr_entry(name).map(|a| a.pos).unwrap_or(v.node.pos);
                if base.line == 0 {
                    return base;
                }
                if e.line <= 1 {
                    Pos {
                        line: base.line,
                        col: base.col + e.col.saturating_sub(1),
                    }
                } else {
                    Pos {
                        line: base.line + e.line - 1,
                        col: e.col,
                    }
                }
            };
            match parse_with(code, Dialect::Compat) {
                Err(e) => {
                    let mut d = cx.diag(
                        v,
                        Code::ScriptSyntax,
                        Severity::Error,
                        Some(name),
                        format!(
                            "script in `{name}` does not parse: {} (script {}:{})",
                            e.message, e.line, e.col
                        ),
                    );
                    d.pos = at(&e);
                    d.suggestion = Some(
                        "scripts use `:=`/`=` to assign, single-quoted strings, `;` between statements".into(),
                    );
                    out.push(d);
                }
                Ok(_) => {
                    if let Err(e) = parse_with(code, Dialect::Strict) {
                        let mut d = cx.diag(
                            v,
                            Code::ScriptSyntax,
                            Severity::Warning,
                            Some(name),
                            format!(
                                "script in `{name}` is accepted by BehaviorTree.CPP but not in strict mode: {} (script {}:{})",
                                e.message, e.line, e.col
                            ),
                        );
                        d.pos = at(&e);
                        d.suggestion = Some("separate statements with `;`".into());
                        out.push(d);
                    }
                }
            }
        }
    }
}
