//! SubTree references (§13): the `ID` names an existing tree; `_autoremap`
//! is a bool; remaps match the SubTree's `<TreeNodesModel>` entry (declared,
//! and every model port without default is remapped unless `_autoremap`);
//! literal remaps convert to the model port type; a remap the subtree never
//! refers to is a warning.

use std::collections::HashSet;

use super::literals::check_literal;
use super::{port_value, suggest, Code, Cx, Diagnostic, PortValue, Severity};
use crate::document::TreeDef;

/// Every name tree `t` refers to: `{key}` references (without `@`), and
/// identifiers in any attribute value (scripts).
pub(crate) fn referenced_names(t: &TreeDef) -> HashSet<String> {
    let mut out = HashSet::new();
    let mut stack = vec![&t.root];
    while let Some(n) = stack.pop() {
        for a in &n.attrs {
            if let PortValue::Key(k) = port_value(&a.name, &a.value) {
                out.insert(k);
            }
            for word in a
                .value
                .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '@'))
                .filter(|w| !w.is_empty())
            {
                out.insert(word.to_string());
            }
        }
        stack.extend(n.children.iter());
    }
    out
}

fn is_true(v: &str) -> bool {
    matches!(v.trim(), "true" | "TRUE" | "True" | "1")
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    let mut used_cache: std::collections::HashMap<&str, HashSet<String>> = Default::default();
    for v in cx.nodes() {
        let n = v.node;
        if n.id != "SubTree" {
            continue;
        }
        let Some(target) = n.attr("ID") else {
            let mut d = cx.diag(
                v,
                Code::UnknownSubtree,
                Severity::Error,
                None,
                "<SubTree> has no `ID`".into(),
            );
            d.suggestion = Some(format!(
                "name the tree to call: {}",
                suggest::list(cx.doc.trees.iter().map(|t| t.id.as_str()))
            ));
            out.push(d);
            continue;
        };
        let Some(tree) = cx.doc.tree(target) else {
            let ids = cx.doc.trees.iter().map(|t| t.id.as_str());
            let mut d = cx.diag(
                v,
                Code::UnknownSubtree,
                Severity::Error,
                Some("ID"),
                format!("SubTree `{target}`: no <BehaviorTree ID=\"{target}\"> in the document"),
            );
            d.suggestion = Some(match suggest::closest(target, ids.clone()) {
                Some(c) => format!("did you mean `{c}`?"),
                None => format!("trees: {}", suggest::list(ids)),
            });
            out.push(d);
            continue;
        };
        let autoremap = match n.attr("_autoremap") {
            None => false,
            Some(a) => {
                if !matches!(
                    a.trim(),
                    "true" | "false" | "TRUE" | "FALSE" | "True" | "False" | "1" | "0"
                ) {
                    out.push(cx.diag(
                        v,
                        Code::BadLiteral,
                        Severity::Error,
                        Some("_autoremap"),
                        format!("_autoremap=\"{a}\" is not a bool"),
                    ));
                }
                is_true(a)
            }
        };
        let model = cx.subtree_model(target);
        let used = used_cache
            .entry(target)
            .or_insert_with(|| referenced_names(tree));
        for a in &n.attrs {
            if a.name == "ID" || a.name == "name" || a.name.starts_with('_') {
                continue;
            }
            if let Some(m) = model {
                match m.port(&a.name) {
                    None => {
                        let declared = m.ports.iter().map(|p| p.name.as_str());
                        let mut d = cx.diag(
                            v,
                            Code::SubtreePortUndeclared,
                            Severity::Warning,
                            Some(&a.name),
                            format!("SubTree `{target}` does not declare port `{}`", a.name),
                        );
                        d.suggestion = Some(match suggest::closest(&a.name, declared.clone()) {
                            Some(c) => {
                                format!("did you mean `{c}`? declared: {}", suggest::list(declared))
                            }
                            None => format!("declared: {}", suggest::list(declared)),
                        });
                        out.push(d);
                    }
                    Some(p) => {
                        if let PortValue::Literal(lit) = port_value(&a.name, &a.value) {
                            if let Err(e) = check_literal(p, lit) {
                                out.push(cx.diag(
                                    v,
                                    Code::BadLiteral,
                                    Severity::Error,
                                    Some(&a.name),
                                    format!("SubTree port `{}`: {}", a.name, e.message()),
                                ));
                            }
                        }
                    }
                }
            }
            if !used.contains(&a.name) {
                let mut d = cx.diag(
                    v,
                    Code::SubtreePortUnused,
                    Severity::Warning,
                    Some(&a.name),
                    format!("tree `{target}` never refers to `{}`", a.name),
                );
                d.suggestion = Some(format!(
                    "inside `{target}`, read it as `{{{}}}`, or remove the remap",
                    a.name
                ));
                out.push(d);
            }
            if let PortValue::BadRef = port_value(&a.name, &a.value) {
                out.push(cx.diag(
                    v,
                    Code::BadPortReference,
                    Severity::Error,
                    Some(&a.name),
                    format!("`{}` is not a valid blackboard reference", a.value),
                ));
            }
        }
        if let (Some(m), false) = (model, autoremap) {
            for p in &m.ports {
                if p.default.is_none() && n.attr(&p.name).is_none() {
                    let mut d = cx.diag(
                        v,
                        Code::SubtreePortMissing,
                        Severity::Error,
                        None,
                        format!(
                            "SubTree `{target}` port `{}` is neither remapped nor has a default",
                            p.name
                        ),
                    );
                    d.suggestion =
                        Some(format!("add {}=\"{{key}}\" or _autoremap=\"true\"", p.name));
                    d.attribute = Some(p.name.clone());
                    out.push(d);
                }
            }
        }
    }
}
