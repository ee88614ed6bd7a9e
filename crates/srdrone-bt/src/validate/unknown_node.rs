//! Unknown node IDs (with the nearest registered name), and explicit-form
//! wrappers that disagree with the node's kind (`<Action ID="Sequence">`).

use super::{suggest, Code, Cx, Diagnostic, Severity};
use crate::document::{ElementForm, ExplicitKind};
use crate::manifest::NodeKind;

/// Hints for names that BehaviorTree.CPP v3 had or that are commonly
/// misspelled.
fn legacy_hint(id: &str) -> Option<&'static str> {
    Some(match id {
        "SequenceStar" => {
            "`SequenceStar` is the v3 name: use `SequenceWithMemory` (or set BTCPP_format=\"3\")"
        }
        "SubTreePlus" => "`SubTreePlus` is the v3 name: use `SubTree` with `_autoremap`",
        "RetryUntilSuccesful" => {
            "the old misspelling is not registered in v4: use `RetryUntilSuccessful`"
        }
        "BlackboardCheckInt"
        | "BlackboardCheckDouble"
        | "BlackboardCheckString"
        | "BlackboardCheckBool" => {
            "removed in v4: use `Precondition` or a `_skipIf`/`_failureIf` attribute"
        }
        "ManualSelector" => "`ManualSelector` is not registered by default",
        _ => return None,
    })
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    let known = cx.known_ids();
    for v in cx.nodes() {
        let n = v.node;
        if n.id == "SubTree" {
            continue;
        }
        let Some(kind) = cx.kind(n) else {
            let mut d = cx.diag(
                v,
                Code::UnknownNode,
                Severity::Error,
                None,
                format!("node `{}` is not registered", n.id),
            );
            d.suggestion = legacy_hint(&n.id)
                .map(str::to_string)
                .or_else(|| {
                    suggest::closest(&n.id, known.iter().copied())
                        .map(|c| format!("did you mean `{c}`?"))
                })
                .or_else(|| {
                    cx.doc.tree(&n.id).map(|_| {
                        format!("to call tree `{}`, write <SubTree ID=\"{}\"/>", n.id, n.id)
                    })
                });
            out.push(d);
            continue;
        };
        if let ElementForm::Explicit(k) = n.form {
            let ok = match k {
                ExplicitKind::Action => kind == NodeKind::Action,
                ExplicitKind::Condition => kind == NodeKind::Condition,
                ExplicitKind::Control => kind == NodeKind::Control,
                ExplicitKind::Decorator => kind == NodeKind::Decorator,
                ExplicitKind::SubTree => kind == NodeKind::SubTree,
            };
            if !ok {
                let mut d = cx.diag(
                    v,
                    Code::FormMismatch,
                    Severity::Warning,
                    None,
                    format!(
                        "`{}` is a {kind:?} node but is written as <{k:?} ID=…>",
                        n.id
                    ),
                );
                d.suggestion = Some(format!("write it as <{}/>", n.id));
                out.push(d);
            }
        }
    }
}
