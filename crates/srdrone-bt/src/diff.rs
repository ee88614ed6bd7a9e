//! Structural diff of two [`Document`]s: trees and nodes added, removed,
//! moved, replaced, and ports changed, by node path (the format of
//! [`crate::edit`]). Positions, comments, the element form (compact or
//! explicit) and attribute order are not differences.
//!
//! Algorithm: trees are matched by ID and their roots are always paired. At
//! each pair of matched nodes the children are aligned by a longest common
//! subsequence over (ID, `name`); within each gap between aligned children,
//! a control/decorator is paired with one that has mostly the same children
//! (so `Sequence` → `Fallback` reads as one node whose ID changed). Children
//! left over are removed or added; a removed subtree that reappears unchanged
//! elsewhere (also inside an added wrapper, or out of a removed one) is
//! reported as moved.
//!
//! Old paths are paths in the first document, new paths in the second.
//!
//! ```
//! use srdrone_bt::{diff::diff, parse::parse_str};
//! let a = parse_str(r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><A x="1"/><B/></Sequence></BehaviorTree></root>"#).unwrap();
//! let b = parse_str(r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><A x="2"/></Sequence></BehaviorTree></root>"#).unwrap();
//! let d = diff(&a, &b);
//! assert_eq!(d.to_string(), "~ T/Sequence[0]/A[0]: x: \"1\" -> \"2\"\n- T/Sequence[0]/B[1] (B)\n");
//! ```

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::document::{Document, XmlNode};
use crate::edit::child_path;

/// One difference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "change", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Change {
    /// `main_tree_to_execute` changed.
    MainTreeChanged {
        /// Before.
        old: Option<String>,
        /// After.
        new: Option<String>,
    },
    /// A tree exists only in the second document.
    TreeAdded {
        /// Tree ID.
        tree: String,
    },
    /// A tree exists only in the first document.
    TreeRemoved {
        /// Tree ID.
        tree: String,
    },
    /// A node (with its subtree) exists only in the second document.
    NodeAdded {
        /// New path.
        path: String,
        /// Node ID.
        id: String,
        /// Number of nodes in the added subtree.
        size: usize,
    },
    /// A node (with its subtree) exists only in the first document.
    NodeRemoved {
        /// Old path.
        path: String,
        /// Node ID.
        id: String,
        /// Number of nodes in the removed subtree.
        size: usize,
    },
    /// An unchanged subtree at another place.
    NodeMoved {
        /// Old path.
        from: String,
        /// New path.
        to: String,
        /// Node ID.
        id: String,
    },
    /// A node kept its place (and children) but changed its ID.
    NodeIdChanged {
        /// Old path.
        old_path: String,
        /// New path.
        path: String,
        /// Old ID.
        old_id: String,
        /// New ID.
        new_id: String,
    },
    /// An attribute (port, `name`, pre/post condition) was added.
    PortAdded {
        /// New path of the node.
        path: String,
        /// Attribute name.
        port: String,
        /// Value.
        value: String,
    },
    /// An attribute was removed.
    PortRemoved {
        /// New path of the node.
        path: String,
        /// Attribute name.
        port: String,
        /// Old value.
        value: String,
    },
    /// An attribute's value changed.
    PortChanged {
        /// New path of the node.
        path: String,
        /// Attribute name.
        port: String,
        /// Old value.
        old: String,
        /// New value.
        new: String,
    },
    /// A model of `<TreeNodesModel>` was added, removed or changed.
    ModelChanged {
        /// Model ID.
        id: String,
        /// `added`, `removed` or `changed`.
        what: String,
    },
}

/// The differences between two documents.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Diff {
    /// Changes, tree by tree in document order, then models.
    pub changes: Vec<Change>,
}

impl Diff {
    /// True when the documents are structurally equal.
    pub fn is_empty(&self) -> bool {
        self.changes.is_empty()
    }

    /// Number of changes.
    pub fn len(&self) -> usize {
        self.changes.len()
    }
}

impl fmt::Display for Change {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let o = |v: &Option<String>| v.clone().unwrap_or_else(|| "(none)".into());
        match self {
            Change::MainTreeChanged { old, new } => {
                write!(f, "~ main_tree_to_execute: {} -> {}", o(old), o(new))
            }
            Change::TreeAdded { tree } => write!(f, "+ tree {tree}"),
            Change::TreeRemoved { tree } => write!(f, "- tree {tree}"),
            Change::NodeAdded { path, id, size } => {
                write!(f, "+ {path} ({id}")?;
                if *size > 1 {
                    write!(f, ", {size} nodes")?;
                }
                write!(f, ")")
            }
            Change::NodeRemoved { path, id, size } => {
                write!(f, "- {path} ({id}")?;
                if *size > 1 {
                    write!(f, ", {size} nodes")?;
                }
                write!(f, ")")
            }
            Change::NodeMoved { from, to, .. } => write!(f, "> {from} -> {to}"),
            Change::NodeIdChanged {
                path,
                old_id,
                new_id,
                ..
            } => write!(f, "~ {path}: {old_id} -> {new_id}"),
            Change::PortAdded { path, port, value } => write!(f, "~ {path}: +{port}={value:?}"),
            Change::PortRemoved { path, port, value } => {
                write!(f, "~ {path}: -{port} (was {value:?})")
            }
            Change::PortChanged {
                path,
                port,
                old,
                new,
            } => write!(f, "~ {path}: {port}: {old:?} -> {new:?}"),
            Change::ModelChanged { id, what } => write!(f, "~ model {id} {what}"),
        }
    }
}

/// One change per line (`+` added, `-` removed, `>` moved, `~` changed);
/// empty when there are no changes.
impl fmt::Display for Diff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in &self.changes {
            writeln!(f, "{c}")?;
        }
        Ok(())
    }
}

/// The structural differences from `a` to `b`.
pub fn diff(a: &Document, b: &Document) -> Diff {
    let mut changes = Vec::new();
    if a.main_tree != b.main_tree {
        changes.push(Change::MainTreeChanged {
            old: a.main_tree.clone(),
            new: b.main_tree.clone(),
        });
    }
    for ta in &a.trees {
        if b.tree(&ta.id).is_none() {
            changes.push(Change::TreeRemoved {
                tree: ta.id.clone(),
            });
        }
    }
    for tb in &b.trees {
        let Some(ta) = a.tree(&tb.id) else {
            changes.push(Change::TreeAdded {
                tree: tb.id.clone(),
            });
            continue;
        };
        let mut st = State::default();
        let pa = child_path(&ta.id, &ta.root.id, 0);
        let pb = child_path(&tb.id, &tb.root.id, 0);
        st.matched(&ta.root, &tb.root, &pa, &pb);
        st.finish(&mut changes);
    }
    for ma in &a.models {
        match b.models.iter().find(|m| m.id == ma.id) {
            None => changes.push(Change::ModelChanged {
                id: ma.id.clone(),
                what: "removed".into(),
            }),
            Some(mb) if mb != ma => changes.push(Change::ModelChanged {
                id: ma.id.clone(),
                what: "changed".into(),
            }),
            Some(_) => {}
        }
    }
    for mb in &b.models {
        if !a.models.iter().any(|m| m.id == mb.id) {
            changes.push(Change::ModelChanged {
                id: mb.id.clone(),
                what: "added".into(),
            });
        }
    }
    Diff { changes }
}

/// A canonical text of a subtree's content (ID, sorted attributes,
/// children), for equality modulo positions, form and attribute order.
fn key(n: &XmlNode) -> String {
    let mut s = String::new();
    key_into(n, &mut s);
    s
}

fn key_into(n: &XmlNode, s: &mut String) {
    s.push_str(&n.id);
    let attrs: BTreeMap<&str, &str> = n
        .attrs
        .iter()
        .map(|a| (a.name.as_str(), a.value.as_str()))
        .collect();
    s.push('{');
    for (k, v) in attrs {
        s.push_str(&format!("{}:{k}={}:{v};", k.len(), v.len()));
    }
    s.push('(');
    for c in &n.children {
        key_into(c, s);
        s.push(',');
    }
    s.push_str(")}");
}

struct Side<'a> {
    node: &'a XmlNode,
    path: String,
    key: String,
}

#[derive(Default)]
struct State<'a> {
    /// Changes found while matching, in order.
    changes: Vec<Change>,
    /// Unmatched subtrees of the old tree.
    removed: Vec<Side<'a>>,
    /// Unmatched subtrees of the new tree.
    added: Vec<Side<'a>>,
}

fn same_label(a: &XmlNode, b: &XmlNode) -> bool {
    a.id == b.id && a.attr("name") == b.attr("name")
}

/// Controls/decorators whose children mostly coincide.
fn similar(a: &XmlNode, b: &XmlNode) -> bool {
    if a.children.is_empty() || b.children.is_empty() {
        return false;
    }
    let ka: Vec<String> = a.children.iter().map(key).collect();
    let common = b.children.iter().filter(|c| ka.contains(&key(c))).count();
    2 * common >= a.children.len().max(b.children.len())
}

impl<'a> State<'a> {
    fn matched(&mut self, a: &'a XmlNode, b: &'a XmlNode, pa: &str, pb: &str) {
        if a.id != b.id {
            self.changes.push(Change::NodeIdChanged {
                old_path: pa.to_string(),
                path: pb.to_string(),
                old_id: a.id.clone(),
                new_id: b.id.clone(),
            });
        }
        for at in &a.attrs {
            match b.attr(&at.name) {
                None => self.changes.push(Change::PortRemoved {
                    path: pb.to_string(),
                    port: at.name.clone(),
                    value: at.value.clone(),
                }),
                Some(v) if v != at.value => self.changes.push(Change::PortChanged {
                    path: pb.to_string(),
                    port: at.name.clone(),
                    old: at.value.clone(),
                    new: v.to_string(),
                }),
                Some(_) => {}
            }
        }
        for bt in &b.attrs {
            if a.attr(&bt.name).is_none() {
                self.changes.push(Change::PortAdded {
                    path: pb.to_string(),
                    port: bt.name.clone(),
                    value: bt.value.clone(),
                });
            }
        }
        // LCS over children labels.
        let (n, m) = (a.children.len(), b.children.len());
        let mut dp = vec![vec![0u32; m + 1]; n + 1];
        for i in (0..n).rev() {
            for j in (0..m).rev() {
                dp[i][j] = if same_label(&a.children[i], &b.children[j]) {
                    dp[i + 1][j + 1] + 1
                } else {
                    dp[i + 1][j].max(dp[i][j + 1])
                };
            }
        }
        let mut pairs = Vec::new();
        let (mut i, mut j) = (0, 0);
        while i < n && j < m {
            if same_label(&a.children[i], &b.children[j]) {
                pairs.push((i, j));
                i += 1;
                j += 1;
            } else if dp[i + 1][j] >= dp[i][j + 1] {
                i += 1;
            } else {
                j += 1;
            }
        }
        pairs.push((n, m)); // sentinel
        let (mut ai, mut bj) = (0, 0);
        for (pi, pj) in pairs {
            // Gap a[ai..pi], b[bj..pj].
            let mut used_b = vec![false; pj - bj];
            for x in ai..pi {
                let ca = &a.children[x];
                let path_a = child_path(pa, &ca.id, x);
                let found = (bj..pj).find(|&y| !used_b[y - bj] && similar(ca, &b.children[y]));
                match found {
                    Some(y) => {
                        used_b[y - bj] = true;
                        let cb = &b.children[y];
                        self.matched(ca, cb, &path_a, &child_path(pb, &cb.id, y));
                    }
                    None => self.removed.push(Side {
                        node: ca,
                        key: key(ca),
                        path: path_a,
                    }),
                }
            }
            for y in bj..pj {
                if !used_b[y - bj] {
                    let cb = &b.children[y];
                    self.added.push(Side {
                        node: cb,
                        key: key(cb),
                        path: child_path(pb, &cb.id, y),
                    });
                }
            }
            if pi < n && pj < m {
                let (ca, cb) = (&a.children[pi], &b.children[pj]);
                self.matched(
                    ca,
                    cb,
                    &child_path(pa, &ca.id, pi),
                    &child_path(pb, &cb.id, pj),
                );
            }
            ai = pi + 1;
            bj = pj + 1;
        }
    }

    fn finish(mut self, out: &mut Vec<Change>) {
        let mut moves = Vec::new();
        // Whole removed subtree reappearing as a whole added subtree.
        let mut ri = 0;
        while ri < self.removed.len() {
            if let Some(ai) = self
                .added
                .iter()
                .position(|s| s.key == self.removed[ri].key)
            {
                let r = self.removed.remove(ri);
                let a = self.added.remove(ai);
                moves.push(Change::NodeMoved {
                    from: r.path,
                    to: a.path,
                    id: r.node.id.clone(),
                });
            } else {
                ri += 1;
            }
        }
        // Removed subtree found inside an added one (wrapped), or an added
        // subtree found inside a removed one (unwrapped).
        let mut consumed_added: Vec<(usize, String)> = Vec::new();
        let mut consumed_removed: Vec<(usize, String)> = Vec::new();
        self.removed.retain(|r| {
            for (ai, a) in self.added.iter().enumerate() {
                if let Some(p) = find_inside(a.node, &a.path, &r.key) {
                    if consumed_added
                        .iter()
                        .any(|(i, q)| *i == ai && p.starts_with(q.as_str()))
                    {
                        continue;
                    }
                    consumed_added.push((ai, p.clone()));
                    moves.push(Change::NodeMoved {
                        from: r.path.clone(),
                        to: p,
                        id: r.node.id.clone(),
                    });
                    return false;
                }
            }
            true
        });
        let removed_ref = &self.removed;
        self.added.retain(|a| {
            for (ri, r) in removed_ref.iter().enumerate() {
                if let Some(p) = find_inside(r.node, &r.path, &a.key) {
                    if consumed_removed
                        .iter()
                        .any(|(i, q)| *i == ri && p.starts_with(q.as_str()))
                    {
                        continue;
                    }
                    consumed_removed.push((ri, p.clone()));
                    moves.push(Change::NodeMoved {
                        from: p,
                        to: a.path.clone(),
                        id: a.node.id.clone(),
                    });
                    return false;
                }
            }
            true
        });
        out.append(&mut self.changes);
        for r in self.removed {
            out.push(Change::NodeRemoved {
                path: r.path,
                id: r.node.id.clone(),
                size: r.node.count(),
            });
        }
        for a in self.added {
            out.push(Change::NodeAdded {
                path: a.path,
                id: a.node.id.clone(),
                size: a.node.count(),
            });
        }
        out.append(&mut moves);
    }
}

/// Path of a strict descendant of `n` whose content key is `k`.
fn find_inside(n: &XmlNode, path: &str, k: &str) -> Option<String> {
    for (i, c) in n.children.iter().enumerate() {
        let p = child_path(path, &c.id, i);
        if key(c) == k {
            return Some(p);
        }
        if let Some(found) = find_inside(c, &p, k) {
            return Some(found);
        }
    }
    None
}
