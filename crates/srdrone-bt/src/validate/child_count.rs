//! Child counts (§14.3, §7): decorators exactly 1, leaves and SubTrees 0,
//! controls ≥ 1, `TryCatch` ≥ 2, `IfThenElse`/`WhileDoElse` 2–3,
//! `SwitchN` exactly N + 1.

use super::{Code, Cx, Diagnostic, Severity};
use crate::manifest::NodeKind;

/// Allowed child counts of node `id` of kind `kind`: (min, max).
pub fn allowed_children(id: &str, kind: NodeKind) -> (usize, usize) {
    match kind {
        NodeKind::Action | NodeKind::Condition | NodeKind::SubTree => (0, 0),
        NodeKind::Decorator => (1, 1),
        NodeKind::Control => match id {
            "TryCatch" => (2, usize::MAX),
            "IfThenElse" | "WhileDoElse" => (2, 3),
            s => match s
                .strip_prefix("Switch")
                .and_then(|n| n.parse::<usize>().ok())
            {
                Some(n) if (1..=64).contains(&n) => (n + 1, n + 1),
                _ => (1, usize::MAX),
            },
        },
    }
}

/// "exactly 1", "2 to 3", "at least 1", "none".
pub fn describe(min: usize, max: usize) -> String {
    match (min, max) {
        (0, 0) => "no children".into(),
        (a, b) if a == b => format!("exactly {a}"),
        (a, usize::MAX) => format!("at least {a}"),
        (a, b) => format!("{a} to {b}"),
    }
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    for v in cx.nodes() {
        let Some(kind) = cx.kind(v.node) else {
            continue;
        };
        let (min, max) = allowed_children(&v.node.id, kind);
        let n = v.node.children.len();
        if n < min || n > max {
            let what = match kind {
                NodeKind::Action | NodeKind::Condition => "a leaf",
                NodeKind::SubTree => "a SubTree reference",
                NodeKind::Decorator => "a decorator",
                NodeKind::Control => "a control",
            };
            let mut d = cx.diag(
                v,
                Code::ChildCount,
                Severity::Error,
                None,
                format!(
                    "`{}` is {what} and needs {} child{}, found {n}",
                    v.node.id,
                    describe(min, max),
                    if max == 1 && min == 1 { "" } else { "ren" }
                ),
            );
            d.suggestion = Some(match kind {
                NodeKind::Decorator if n > 1 => "wrap the children in a <Sequence>".into(),
                NodeKind::Action | NodeKind::Condition | NodeKind::SubTree => {
                    "remove the children or use a control node (e.g. Sequence) here".into()
                }
                _ => format!("give it {} child node(s)", describe(min, max)),
            });
            out.push(d);
        }
    }
}
