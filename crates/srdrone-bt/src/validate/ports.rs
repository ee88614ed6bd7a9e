//! Unknown and missing ports (§10.3). An attribute with a valid port name
//! that the node does not declare is an error (BehaviorTree.CPP refuses to
//! build it); one that is not a valid port name (e.g. `_description`) is
//! ignored by BehaviorTree.CPP and reported as a warning unless it starts
//! with `_`. A required port (input/inout without default) that is absent
//! is an error.

use super::{is_valid_port_name, suggest, Code, Cx, Diagnostic, Severity, RESERVED_ATTRS};
use crate::manifest::PortDirection;

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    for (v, model) in cx.modelled_nodes() {
        let n = v.node;
        let declared: Vec<&str> = model.ports.iter().map(|p| p.name.as_str()).collect();
        for a in &n.attrs {
            if RESERVED_ATTRS.contains(&a.name.as_str()) || model.port(&a.name).is_some() {
                continue;
            }
            if is_valid_port_name(&a.name) {
                let mut d = cx.diag(
                    v,
                    Code::UnknownPort,
                    Severity::Error,
                    Some(&a.name),
                    format!("port `{}` is not declared by `{}`", a.name, n.id),
                );
                d.suggestion = Some(match suggest::closest(&a.name, declared.iter().copied()) {
                    Some(c) => format!(
                        "did you mean `{c}`? declared: {}",
                        suggest::list(declared.iter().copied())
                    ),
                    None => format!("declared: {}", suggest::list(declared.iter().copied())),
                });
                out.push(d);
            } else if !a.name.starts_with('_') {
                let mut d = cx.diag(
                    v,
                    Code::IgnoredAttribute,
                    Severity::Warning,
                    Some(&a.name),
                    format!(
                        "attribute `{}` is not a valid port name and is ignored",
                        a.name
                    ),
                );
                d.suggestion = suggest::closest(&a.name, declared.iter().copied())
                    .map(|c| format!("did you mean `{c}`?"));
                out.push(d);
            }
        }
        for p in &model.ports {
            let required = matches!(p.direction, PortDirection::Input | PortDirection::InOut)
                && p.default.is_none();
            if required && n.attr(&p.name).is_none() {
                let mut d = cx.diag(
                    v,
                    Code::MissingPort,
                    Severity::Error,
                    Some(&p.name),
                    format!(
                        "`{}` needs port `{}`{}",
                        n.id,
                        p.name,
                        if p.type_name.is_empty() {
                            String::new()
                        } else {
                            format!(" ({})", p.type_name)
                        }
                    ),
                );
                let similar = n
                    .attrs
                    .iter()
                    .map(|a| a.name.as_str())
                    .find(|a| suggest::closest(a, [p.name.as_str()]).is_some());
                d.suggestion = Some(match similar {
                    Some(a) => format!("rename `{a}` to `{}`", p.name),
                    None => {
                        let mut s = format!("add {}=\"…\"", p.name);
                        if let Some(f) = &p.format {
                            s.push_str(&format!(" (format `{f}`)"));
                        }
                        if !p.description.is_empty() {
                            s.push_str(&format!(": {}", p.description));
                        }
                        s
                    }
                });
                out.push(d);
            }
        }
    }
}
