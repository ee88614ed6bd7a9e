//! SubTrees that (directly or indirectly) include themselves, and SubTree
//! chains deeper than 256 (§13).

use std::collections::{HashMap, HashSet};

use super::{Code, Cx, Diagnostic, Severity};

/// Maximum SubTree nesting.
pub const MAX_SUBTREE_DEPTH: usize = 256;

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    // Edges tree -> called trees.
    let mut edges: HashMap<&str, Vec<&str>> = HashMap::new();
    for v in cx.nodes() {
        if let Some(t) = v.node.subtree_target() {
            if cx.doc.tree(t).is_some() {
                edges.entry(v.tree.id.as_str()).or_default().push(t);
            }
        }
    }
    // Path from `from` to `to` (tree IDs), if any.
    let path_to = |from: &str, to: &str| -> Option<Vec<String>> {
        let mut prev: HashMap<&str, &str> = HashMap::new();
        let mut queue = std::collections::VecDeque::from([from]);
        let mut seen = HashSet::from([from]);
        while let Some(x) = queue.pop_front() {
            if x == to {
                let mut p = vec![x.to_string()];
                let mut cur = x;
                while let Some(&q) = prev.get(cur) {
                    p.push(q.to_string());
                    cur = q;
                }
                p.reverse();
                return Some(p);
            }
            for &y in edges.get(x).map(Vec::as_slice).unwrap_or(&[]) {
                if seen.insert(y) {
                    prev.insert(y, x);
                    queue.push_back(y);
                }
            }
        }
        None
    };
    if !has_cycle(&edges) {
        check_depth(cx, &edges, out);
        return;
    }
    let mut reported = 0;
    for v in cx.nodes() {
        let Some(target) = v.node.subtree_target() else {
            continue;
        };
        if cx.doc.tree(target).is_none() {
            continue;
        }
        if let Some(cycle) = path_to(target, &v.tree.id) {
            let mut chain = vec![v.tree.id.clone()];
            chain.extend(cycle);
            let mut d = cx.diag(
                v,
                Code::RecursiveSubtree,
                Severity::Error,
                Some("ID"),
                format!("recursive SubTree: {}", chain.join(" -> ")),
            );
            d.suggestion =
                Some("a tree must not call itself, directly or through other trees".into());
            out.push(d);
            reported += 1;
            if reported >= 32 {
                break;
            }
        }
    }
}

/// Iterative three-colour DFS.
fn has_cycle(edges: &HashMap<&str, Vec<&str>>) -> bool {
    let mut colour: HashMap<&str, u8> = HashMap::new(); // 1 grey, 2 black
    for &start in edges.keys() {
        if colour.contains_key(start) {
            continue;
        }
        let mut stack: Vec<(&str, usize)> = vec![(start, 0)];
        colour.insert(start, 1);
        while let Some(&mut (x, ref mut i)) = stack.last_mut() {
            let next = edges.get(x).and_then(|v| v.get(*i)).copied();
            *i += 1;
            match next {
                None => {
                    colour.insert(x, 2);
                    stack.pop();
                }
                Some(y) => match colour.get(y) {
                    Some(1) => return true,
                    Some(_) => {}
                    None => {
                        colour.insert(y, 1);
                        stack.push((y, 0));
                    }
                },
            }
        }
    }
    false
}

/// Longest SubTree chain (the graph is acyclic here); recursion is cut at
/// the limit so deep input cannot exhaust the stack.
fn check_depth(cx: &Cx<'_>, edges: &HashMap<&str, Vec<&str>>, out: &mut Vec<Diagnostic>) {
    fn depth<'a>(
        t: &'a str,
        level: usize,
        edges: &HashMap<&'a str, Vec<&'a str>>,
        memo: &mut HashMap<&'a str, usize>,
    ) -> usize {
        if level > MAX_SUBTREE_DEPTH {
            return MAX_SUBTREE_DEPTH + 1;
        }
        if let Some(&d) = memo.get(t) {
            return d;
        }
        let mut d = 1;
        for c in edges.get(t).map(Vec::as_slice).unwrap_or(&[]) {
            d = d.max(1 + depth(c, level + 1, edges, memo));
            if d > MAX_SUBTREE_DEPTH {
                return d;
            }
        }
        memo.insert(t, d);
        d
    }
    let mut memo = HashMap::new();
    for t in &cx.doc.trees {
        let d = depth(&t.id, 1, edges, &mut memo);
        if d > MAX_SUBTREE_DEPTH {
            out.push(cx.tree_diag(
                t,
                Code::SubtreeTooDeep,
                Severity::Error,
                format!(
                    "SubTrees nest more than {MAX_SUBTREE_DEPTH} deep from `{}`",
                    t.id
                ),
            ));
            break;
        }
    }
}
