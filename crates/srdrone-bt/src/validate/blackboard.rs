//! Blackboard type conflicts across the whole document (§10.6 rule 7): the
//! same entry bound to ports of different strong types. Entries are
//! identified per tree definition and joined through SubTree remaps
//! (`port="{key}"`), `_autoremap` (every key not starting with `_`) and `@`
//! root keys. Generic ports connect to anything; `std::string` ports are
//! universal donors (a warning, not an error); two different numeric types
//! are a warning (BehaviorTree.CPP casts between them when safe).

use std::collections::{HashMap, HashSet};

use super::{is_any_type, is_string_type, port_value, Code, Cx, Diagnostic, PortValue, Severity};

/// Canonical type spelling for comparisons.
fn canon(t: &str) -> String {
    let t = t.trim();
    let s = t.trim_start_matches("std::");
    match s {
        "int" | "int32_t" | "signed" | "signed int" => "int".into(),
        "unsigned" | "unsigned int" | "uint32_t" => "unsigned".into(),
        "long" | "long long" | "int64_t" | "long int" => "int64".into(),
        "unsigned long" | "unsigned long long" | "uint64_t" | "size_t" => "uint64".into(),
        "float" => "float".into(),
        "double" => "double".into(),
        "bool" => "bool".into(),
        _ if is_string_type(t) => "std::string".into(),
        _ => t.to_string(),
    }
}

fn is_numeric(c: &str) -> bool {
    matches!(
        c,
        "int"
            | "unsigned"
            | "int64"
            | "uint64"
            | "float"
            | "double"
            | "int8_t"
            | "uint8_t"
            | "int16_t"
            | "uint16_t"
    )
}

struct Uf {
    parent: Vec<usize>,
}

impl Uf {
    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.parent[a] = b;
        }
    }
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    let mut ids: HashMap<(String, String), usize> = HashMap::new();
    let mut uf = Uf { parent: Vec::new() };
    let mut slot = |scope: &str, key: &str, uf: &mut Uf| -> usize {
        let (scope, key) = match key.strip_prefix('@') {
            Some(k) => ("@", k),
            None => (scope, key),
        };
        let n = ids.len();
        let id = *ids.entry((scope.to_string(), key.to_string())).or_insert(n);
        if id == uf.parent.len() {
            uf.parent.push(id);
        }
        id
    };
    // Bindings: (slot, type, visit, attribute).
    let mut bindings = Vec::new();
    // Keys referenced per tree (ports and SubTree remaps), for _autoremap.
    let mut refs: HashMap<&str, HashSet<String>> = HashMap::new();
    let mut autoremaps: Vec<(&str, &str)> = Vec::new(); // (parent tree, subtree)
    for v in cx.nodes() {
        let tree = v.tree.id.as_str();
        let n = v.node;
        if let Some(target) = n.subtree_target() {
            if cx.doc.tree(target).is_none() {
                continue;
            }
            for a in &n.attrs {
                if a.name == "ID" || a.name == "name" || a.name.starts_with('_') {
                    continue;
                }
                if let PortValue::Key(k) = port_value(&a.name, &a.value) {
                    let inner = slot(target, &a.name, &mut uf);
                    let outer = slot(tree, &k, &mut uf);
                    uf.union(inner, outer);
                    refs.entry(tree).or_default().insert(k);
                }
            }
            if n.attr("_autoremap")
                .is_some_and(|a| matches!(a.trim(), "true" | "TRUE" | "True" | "1"))
            {
                autoremaps.push((tree, target));
            }
            continue;
        }
        let Some(model) = cx.model(&n.id) else {
            continue;
        };
        for a in &n.attrs {
            let Some(p) = model.port(&a.name) else {
                continue;
            };
            if let PortValue::Key(k) = port_value(&a.name, &a.value) {
                let s = slot(tree, &k, &mut uf);
                refs.entry(tree).or_default().insert(k);
                if !is_any_type(&p.type_name) {
                    bindings.push((s, canon(&p.type_name), v, a.name.as_str()));
                }
            }
        }
    }
    // _autoremap: a subtree's keys (and those of its own autoremapped
    // subtrees) are the parent's, except `_private` ones. Iterate to a fixpoint.
    let mut changed = true;
    let mut rounds = 0;
    while changed && rounds < 64 {
        changed = false;
        rounds += 1;
        for &(parent, sub) in &autoremaps {
            let keys: Vec<String> = refs
                .get(sub)
                .map(|s| {
                    s.iter()
                        .filter(|k| !k.starts_with('_') && !k.starts_with('@'))
                        .cloned()
                        .collect()
                })
                .unwrap_or_default();
            for k in keys {
                let a = slot(sub, &k, &mut uf);
                let b = slot(parent, &k, &mut uf);
                uf.union(a, b);
                if refs.entry(parent).or_default().insert(k) {
                    changed = true;
                }
            }
        }
    }
    // Group and compare.
    let mut first: HashMap<usize, usize> = HashMap::new(); // root -> index of first strong binding
    let mut reported: HashSet<(usize, String)> = HashSet::new();
    for i in 0..bindings.len() {
        let root = uf.find(bindings[i].0);
        let Some(&j) = first.get(&root) else {
            first.insert(root, i);
            continue;
        };
        let (_, t1, v1, a1) = &bindings[j];
        let (_, t2, v2, a2) = &bindings[i];
        if t1 == t2 || !reported.insert((root, t2.clone())) {
            continue;
        }
        let key = v2.node.attr(a2).unwrap_or("").to_string();
        let (severity, why) = if t1 == "std::string" || t2 == "std::string" {
            (
                Severity::Warning,
                " (a string entry converts at run time and may fail)",
            )
        } else if is_numeric(t1) && is_numeric(t2) {
            (
                Severity::Warning,
                " (numeric types convert when the value fits)",
            )
        } else {
            (Severity::Error, "")
        };
        let mut d = cx.diag(
            v2,
            Code::BlackboardTypeConflict,
            severity,
            Some(a2),
            format!(
                "blackboard entry {key} is bound to `{}`.{a2} of type {t2}, but also to `{}`.{a1} of type {t1} at {}:{} ({}){why}",
                v2.node.id,
                v1.node.id,
                v1.node.attr_entry(a1).map(|x| x.pos.line).unwrap_or(0),
                v1.node.attr_entry(a1).map(|x| x.pos.col).unwrap_or(0),
                cx.path(v1),
            ),
        );
        d.suggestion =
            Some("use one entry per type, e.g. a different key for one of the ports".into());
        out.push(d);
    }
}
