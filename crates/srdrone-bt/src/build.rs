//! Instantiating a [`Document`] into a [`Tree`]: main-tree resolution,
//! port binding and type checks, script compilation, SubTree expansion with
//! remapping, recursion detection and size limits.

use std::collections::{HashMap, HashSet};
use std::rc::Rc;

use crate::blackboard::{Blackboards, Slot, ROOT};
use crate::document::{Document, Pos, TreeDef, XmlNode};
use crate::error::{BuildError, BuildErrorKind};
use crate::factory::{Ctor, Factory, NodeInit};
use crate::manifest::{NodeKind, PortDirection};
use crate::node::{Bind, Conds, Node, NodeInfo, PortBinding};
use crate::nodes::decorators::sub_tree::SubTreeNode;
use crate::port::NodeDecl;
use crate::script::{self, Program};
use crate::tree::Tree;
use crate::value::Value;
use crate::{BuildOptions, Mode};

/// Names of the pre/post-condition attributes, in BT.CPP's order.
pub const CONDITION_ATTRS: [&str; 8] = [
    "_failureIf",
    "_successIf",
    "_skipIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_post",
    "_onHalted",
];

/// What a built-in constructor sees of the node it creates.
pub(crate) struct NodeSite<'a> {
    pub xml: &'a XmlNode,
    pub opts: &'a BuildOptions,
    pub ports: &'a [PortBinding],
    pub bbs: &'a mut Blackboards,
    pub board: u32,
    pub enums: &'a HashMap<String, i64>,
}

impl NodeSite<'_> {
    pub fn mode(&self) -> Mode {
        self.opts.mode
    }

    pub fn strict(&self) -> bool {
        self.opts.mode == Mode::Strict
    }

    pub fn child_count(&self) -> usize {
        self.xml.children.len()
    }

    pub fn literal(&self, port: &str) -> Option<&str> {
        self.ports
            .iter()
            .find(|p| &*p.name == port)
            .and_then(|p| match &p.bind {
                Bind::Literal(t) => Some(&**t),
                _ => None,
            })
    }

    pub fn slot(&self, port: &str) -> Option<Slot> {
        self.ports
            .iter()
            .find(|p| &*p.name == port)
            .and_then(|p| match &p.bind {
                Bind::Entry(s) => Some(*s),
                _ => None,
            })
    }

    /// The blackboard key named by a port that holds a key (literal name or
    /// `{key}`), resolved to a slot.
    pub fn key_slot(&mut self, port: &str) -> Option<Slot> {
        if let Some(s) = self.slot(port) {
            return Some(s);
        }
        let lit = self.literal(port)?.trim().to_string();
        if lit.is_empty() {
            return None;
        }
        Some(self.bbs.resolve(self.board, &lit))
    }

    pub fn compile(&mut self, port: &str, code: &str) -> Result<Program, BuildErrorKind> {
        script::compile(code, self.strict(), self.bbs, self.board, self.enums).map_err(|error| {
            BuildErrorKind::Script {
                attr: port.to_string(),
                error,
            }
        })
    }

    pub fn child_count_error(&self, expected: &str) -> BuildErrorKind {
        BuildErrorKind::ChildCount {
            id: self.xml.id.clone(),
            expected: expected.to_string(),
            found: self.child_count(),
        }
    }
}

/// `{key}` → `Some(key)`; `{=}` and `=` → the port name; otherwise `None`
/// (a literal).
pub fn blackboard_key<'a>(value: &'a str, port: &'a str) -> Option<&'a str> {
    let t = value.trim();
    if t == "=" {
        return Some(port);
    }
    if t.len() >= 3 && t.starts_with('{') && t.ends_with('}') {
        let inner = t[1..t.len() - 1].trim();
        if inner == "=" {
            return Some(port);
        }
        if !inner.is_empty() && !inner.contains(['{', '}']) {
            return Some(inner);
        }
    }
    None
}

/// `parent/ID[index]` without the formatting machinery.
fn child_path(parent: &str, id: &str, index: usize) -> String {
    let mut s = String::with_capacity(parent.len() + id.len() + 6);
    s.push_str(parent);
    s.push('/');
    s.push_str(id);
    s.push('[');
    push_decimal(&mut s, index as u64);
    s.push(']');
    s
}

fn push_decimal(s: &mut String, mut v: u64) {
    let mut buf = [0u8; 20];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    s.push_str(std::str::from_utf8(&buf[i..]).unwrap_or("0"));
}

/// Appends `::uid`; returns the number of bytes appended.
fn push_uid(s: &mut String, uid: u32) -> usize {
    let before = s.len();
    s.push_str("::");
    push_decimal(s, uid as u64);
    s.len() - before
}

/// A SubTree literal port keeps its numeric type (#1121).
fn typed_literal(s: &str) -> Value {
    if let Ok(i) = s.parse::<i64>() {
        return Value::Int(i);
    }
    if let Ok(d) = s.parse::<f64>() {
        if !s.trim().is_empty() && s.chars().all(|c| c.is_ascii_digit() || ".eE+-".contains(c)) {
            return Value::Double(d);
        }
    }
    Value::Str(s.to_string())
}

fn resolve_main<'d>(doc: &'d Document, id: Option<&str>) -> Result<&'d TreeDef, BuildError> {
    let available = || doc.trees.iter().map(|t| t.id.clone()).collect::<Vec<_>>();
    let err = |kind| BuildError {
        kind: Box::new(kind),
        path: String::new(),
        pos: Pos::default(),
    };
    if doc.trees.is_empty() {
        return Err(err(BuildErrorKind::NoTrees));
    }
    let want = id.or(doc.main_tree.as_deref());
    if let Some(w) = want {
        return doc.trees.iter().find(|t| t.id == w).ok_or_else(|| {
            err(BuildErrorKind::TreeNotFound {
                id: w.to_string(),
                available: available(),
            })
        });
    }
    let own: Vec<&TreeDef> = doc.trees.iter().filter(|t| t.source.is_none()).collect();
    if own.len() == 1 {
        return Ok(own[0]);
    }
    if doc.trees.len() == 1 {
        return Ok(&doc.trees[0]);
    }
    Err(err(BuildErrorKind::MainTreeNotSpecified {
        available: available(),
    }))
}

struct Builder<'a> {
    f: &'a Factory,
    doc: &'a Document,
    opts: &'a BuildOptions,
    bbs: Blackboards,
    infos: Vec<NodeInfo>,
    text: String,
    ids: crate::factory::NameMap<Rc<str>>,
    stack: Vec<String>,
    sub_paths: HashSet<String>,
    count: usize,
    warnings: Vec<String>,
}

pub(crate) fn build(
    f: &Factory,
    doc: &Document,
    tree_id: Option<&str>,
    opts: &BuildOptions,
) -> Result<Tree, BuildError> {
    let mut warnings = Vec::new();
    match doc.format.as_deref().map(str::trim) {
        None => warnings.push("the <root> element has no BTCPP_format attribute".to_string()),
        Some("4") | Some("3") => {}
        Some(other) => {
            if opts.mode == Mode::Strict {
                return Err(BuildError {
                    kind: Box::new(BuildErrorKind::Format(other.to_string())),
                    path: String::new(),
                    pos: Pos::default(),
                });
            }
            warnings.push(format!("unsupported BTCPP_format `{other}`"));
        }
    }
    let main = resolve_main(doc, tree_id)?;
    let mut b = Builder {
        f,
        doc,
        opts,
        bbs: Blackboards::new(),
        infos: Vec::new(),
        text: String::new(),
        ids: Default::default(),
        stack: vec![main.id.clone()],
        sub_paths: HashSet::new(),
        count: 0,
        warnings,
    };
    let root = b.node(&main.root, ROOT, "", &main.id, 0, 1)?;
    b.text.shrink_to_fit();
    b.infos.shrink_to_fit();
    b.bbs.entries.shrink_to_fit();
    Ok(Tree::new(
        root,
        b.bbs,
        b.infos,
        b.text,
        b.warnings,
        f.enums.clone(),
        opts,
    ))
}

fn suggest<'a>(want: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = levenshtein(&want.to_lowercase(), &c.to_lowercase());
        if d <= (want.len() / 3).max(2) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c.to_string())
}

fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

impl<'a> Builder<'a> {
    fn push_str(&mut self, s: &str) -> (u32, u32) {
        let start = self.text.len() as u32;
        self.text.push_str(s);
        (start, s.len() as u32)
    }

    fn intern(&mut self, id: &str) -> Rc<str> {
        if let Some(r) = self.ids.get(id) {
            return r.clone();
        }
        let r: Rc<str> = id.into();
        self.ids.insert(id.to_string(), r.clone());
        r
    }

    /// Records a node; `name` is the tail of `path`, before `suffix_len`
    /// bytes (`::uid` of unnamed nodes).
    fn add_info(
        &mut self,
        id: &str,
        kind: NodeKind,
        name_len: usize,
        suffix_len: usize,
        path: &str,
        def_path: &str,
    ) -> u32 {
        let id = self.intern(id);
        let path = self.push_str(path);
        let name = (
            path.0 + path.1 - (name_len + suffix_len) as u32,
            name_len as u32,
        );
        let def_path = self.push_str(def_path);
        self.infos.push(NodeInfo {
            id,
            kind,
            name,
            path,
            def_path,
        });
        (self.infos.len() - 1) as u32
    }

    fn conds(
        &mut self,
        x: &XmlNode,
        board: u32,
        def_path: &str,
    ) -> Result<Option<Box<Conds>>, BuildError> {
        let mut c: Option<Box<Conds>> = None;
        for a in &x.attrs {
            let Some(i) = CONDITION_ATTRS.iter().position(|n| *n == a.name) else {
                continue;
            };
            let p = script::compile(
                &a.value,
                self.opts.mode == Mode::Strict,
                &mut self.bbs,
                board,
                &self.f.enums,
            )
            .map_err(|error| BuildError {
                kind: Box::new(BuildErrorKind::Script {
                    attr: a.name.clone(),
                    error,
                }),
                path: def_path.to_string(),
                pos: a.pos,
            })?;
            let cs = c.get_or_insert_with(Default::default);
            match i {
                0..=3 => cs.pre[i] = Some(p),
                4 => cs.on_success = Some(p),
                5 => cs.on_failure = Some(p),
                6 => cs.post = Some(p),
                _ => cs.on_halted = Some(p),
            }
        }
        Ok(c)
    }

    fn bind_ports(
        &mut self,
        x: &XmlNode,
        decl: &NodeDecl,
        board: u32,
        def_path: &str,
    ) -> Result<Box<[PortBinding]>, BuildError> {
        let err = |kind, pos| BuildError {
            kind: Box::new(kind),
            path: def_path.to_string(),
            pos,
        };
        for a in &x.attrs {
            let n = a.name.as_str();
            if n == "name" || n == "ID" || n.starts_with('_') {
                continue;
            }
            if !n.starts_with(|c: char| c.is_ascii_alphabetic()) {
                continue;
            }
            if decl.model.port(n).is_none() {
                return Err(err(
                    BuildErrorKind::UnknownPort {
                        id: x.id.clone(),
                        port: n.to_string(),
                        declared: decl.model.ports.iter().map(|p| p.name.clone()).collect(),
                    },
                    a.pos,
                ));
            }
        }
        let mut out = Vec::with_capacity(decl.model.ports.len());
        for (i, pm) in decl.model.ports.iter().enumerate() {
            let tag = decl.tags.get(i).copied().flatten();
            let attr = x.attrs.iter().find(|a| a.name == pm.name);
            let pos = attr.map(|a| a.pos).unwrap_or(x.pos);
            let (text, from_xml) = match attr {
                Some(a) => (Some(a.value.as_str()), true),
                None => match (&pm.default, pm.direction) {
                    (Some(d), PortDirection::Output) => {
                        if blackboard_key(d, &pm.name).is_some() {
                            (Some(d.as_str()), false)
                        } else {
                            (None, false)
                        }
                    }
                    (Some(d), _) => (Some(d.as_str()), false),
                    (None, _) => (None, false),
                },
            };
            let bind = match text {
                None => Bind::Absent,
                Some(t) => match blackboard_key(t, &pm.name) {
                    Some(key) => {
                        let slot = self.bbs.resolve(board, key);
                        if let Err(first) = self.bbs.declare(slot, tag) {
                            return Err(err(
                                BuildErrorKind::PortTypeConflict {
                                    key: key.to_string(),
                                    first: first.to_string(),
                                    second: tag.map(|t| t.name().to_string()).unwrap_or_default(),
                                    port: pm.name.clone(),
                                },
                                pos,
                            ));
                        }
                        Bind::Entry(slot)
                    }
                    None => {
                        if from_xml
                            && pm.direction == PortDirection::Output
                            && self.opts.mode == Mode::Strict
                        {
                            return Err(err(
                                BuildErrorKind::OutputToLiteral {
                                    port: pm.name.clone(),
                                    value: t.to_string(),
                                },
                                pos,
                            ));
                        }
                        if from_xml && pm.direction != PortDirection::Output {
                            if let Some(tag) = tag {
                                if let Err(reason) = (tag.parse)(t, self.opts.mode == Mode::Compat)
                                {
                                    return Err(err(
                                        BuildErrorKind::BadLiteral {
                                            port: pm.name.clone(),
                                            value: t.to_string(),
                                            type_name: tag.name().to_string(),
                                            reason,
                                        },
                                        pos,
                                    ));
                                }
                            }
                        }
                        Bind::Literal(t.into())
                    }
                },
            };
            out.push(PortBinding {
                name: self.intern(&pm.name),
                bind,
            });
        }
        Ok(out.into_boxed_slice())
    }

    fn lookup(&mut self, id: &str, def_path: &str) -> Option<&'a crate::factory::Registration> {
        if let Some(r) = self.f.registration(id) {
            return Some(r);
        }
        if self.opts.mode == Mode::Strict {
            let canonical = match id {
                "SequenceStar" => "SequenceWithMemory",
                "RetryUntilSuccesful" => "RetryUntilSuccessful",
                _ => return None,
            };
            self.warnings.push(format!(
                "{def_path}: `{id}` is a deprecated alias of `{canonical}`"
            ));
            return self.f.registration(canonical);
        }
        None
    }

    fn node(
        &mut self,
        x: &XmlNode,
        board: u32,
        prefix: &str,
        parent_def: &str,
        index: usize,
        depth: usize,
    ) -> Result<Node, BuildError> {
        let def_path = child_path(parent_def, &x.id, index);
        let err = |kind: BuildErrorKind, pos: Pos| BuildError {
            kind: Box::new(kind),
            path: def_path.clone(),
            pos,
        };
        if depth > self.opts.max_depth {
            return Err(err(BuildErrorKind::TooDeep(self.opts.max_depth), x.pos));
        }
        self.count += 1;
        if self.count > self.opts.max_nodes {
            return Err(err(
                BuildErrorKind::TooManyNodes(self.opts.max_nodes),
                x.pos,
            ));
        }
        if x.id == "SubTree" {
            return self.subtree(x, board, prefix, def_path, depth);
        }
        let Some(reg) = self.lookup(&x.id, &def_path) else {
            let suggestion = suggest(&x.id, self.f.ids());
            return Err(err(
                BuildErrorKind::UnknownNode {
                    id: x.id.clone(),
                    suggestion,
                },
                x.pos,
            ));
        };
        let model = &reg.decl.model;
        let kind = model.kind;
        let id = model.id.as_str();
        let uid = self.infos.len() as u32 + 1;
        let name = x.attr("name").unwrap_or(id);
        let mut path = String::with_capacity(prefix.len() + name.len() + 8);
        path.push_str(prefix);
        path.push_str(name);
        let suffix_len = if name == id {
            push_uid(&mut path, uid)
        } else {
            0
        };
        let idx = self.add_info(id, kind, name.len(), suffix_len, &path, &def_path);
        let conds = self.conds(x, board, &def_path)?;
        let ports = self.bind_ports(x, &reg.decl, board, &def_path)?;
        let n = x.children.len();
        let bad = match kind {
            NodeKind::Decorator | NodeKind::SubTree => (n != 1).then_some("exactly 1"),
            NodeKind::Control => (n == 0).then_some("at least 1"),
            NodeKind::Action | NodeKind::Condition => (n != 0).then_some("no"),
        };
        if let Some(expected) = bad {
            return Err(err(
                BuildErrorKind::ChildCount {
                    id: id.to_string(),
                    expected: expected.to_string(),
                    found: n,
                },
                x.pos,
            ));
        }
        let mut children = Vec::with_capacity(n);
        for (i, c) in x.children.iter().enumerate() {
            children.push(self.node(c, board, prefix, &def_path, i, depth + 1)?);
        }
        let behavior = match &reg.ctor {
            Ctor::Builtin(make) => {
                let mut site = NodeSite {
                    xml: x,
                    opts: self.opts,
                    ports: &ports,
                    bbs: &mut self.bbs,
                    board,
                    enums: &self.f.enums,
                };
                make(&mut site).map_err(|k| err(k, x.pos))?
            }
            Ctor::User(make) => make(&NodeInit {
                id,
                name,
                path: &path,
                def_path: &def_path,
            }),
        };
        Ok(Node {
            status: crate::NodeStatus::Idle,
            decorator: kind == NodeKind::Decorator,
            idx,
            board,
            ports,
            conds,
            behavior,
            children,
        })
    }

    fn subtree(
        &mut self,
        x: &XmlNode,
        board: u32,
        prefix: &str,
        def_path: String,
        depth: usize,
    ) -> Result<Node, BuildError> {
        let err = |kind: BuildErrorKind, pos: Pos| BuildError {
            kind: Box::new(kind),
            path: def_path.clone(),
            pos,
        };
        let Some(sub_id) = x.attr("ID") else {
            return Err(err(BuildErrorKind::SubTreeWithoutId, x.pos));
        };
        let Some(tree) = self.doc.trees.iter().find(|t| t.id == sub_id) else {
            return Err(err(
                BuildErrorKind::UnknownSubTree {
                    id: sub_id.to_string(),
                },
                x.pos,
            ));
        };
        if self.stack.iter().any(|s| s == sub_id) {
            let mut chain = self.stack.clone();
            chain.push(sub_id.to_string());
            return Err(err(BuildErrorKind::RecursiveSubTree { chain }, x.pos));
        }
        if self.stack.len() >= self.opts.max_subtree_depth {
            return Err(err(
                BuildErrorKind::TooDeep(self.opts.max_subtree_depth),
                x.pos,
            ));
        }
        if !x.children.is_empty() {
            return Err(err(
                BuildErrorKind::ChildCount {
                    id: "SubTree".into(),
                    expected: "no".into(),
                    found: x.children.len(),
                },
                x.pos,
            ));
        }
        let uid = self.infos.len() as u32 + 1;
        let name = x.attr("name");
        let inst_path = match name {
            Some(n) => format!("{prefix}{n}"),
            None => format!("{prefix}{sub_id}::{uid}"),
        };
        if !self.sub_paths.insert(inst_path.clone()) {
            return Err(err(
                BuildErrorKind::DuplicatePath { path: inst_path },
                x.pos,
            ));
        }
        let shown = name.unwrap_or(sub_id);
        let suffix_len = if name.is_some() {
            0
        } else {
            inst_path.len() - prefix.len() - sub_id.len()
        };
        let idx = self.add_info(
            "SubTree",
            NodeKind::SubTree,
            shown.len(),
            suffix_len,
            &inst_path,
            &def_path,
        );
        let conds = self.conds(x, board, &def_path)?;
        let autoremap = match x.attr("_autoremap").map(str::trim) {
            None | Some("false") | Some("0") | Some("FALSE") | Some("False") => false,
            Some("true") | Some("1") | Some("TRUE") | Some("True") => true,
            Some(other) => {
                return Err(err(
                    BuildErrorKind::Invalid(format!(
                        "_autoremap must be true or false, not `{other}`"
                    )),
                    x.pos,
                ))
            }
        };
        let mut remap = HashMap::new();
        let mut literals: Vec<(String, String)> = Vec::new();
        let mut classify = |port: &str, value: &str| match blackboard_key(value, port) {
            Some(k) => {
                remap.insert(port.to_string(), k.to_string());
            }
            None => literals.push((port.to_string(), value.to_string())),
        };
        for a in &x.attrs {
            let n = a.name.as_str();
            if n == "ID" || n == "name" || n.starts_with('_') {
                continue;
            }
            classify(n, &a.value);
        }
        if let Some(model) = self
            .doc
            .models
            .iter()
            .find(|m| m.kind == NodeKind::SubTree && m.id == sub_id)
        {
            for p in &model.ports {
                if x.attr(&p.name).is_some() {
                    continue;
                }
                match &p.default {
                    Some(d) => classify(&p.name, d),
                    None if !autoremap => {
                        return Err(err(
                            BuildErrorKind::SubTreePortNotRemapped {
                                id: sub_id.to_string(),
                                port: p.name.clone(),
                            },
                            x.pos,
                        ))
                    }
                    None => {}
                }
            }
        }
        let child_board = self.bbs.add_board(board, remap, autoremap);
        for (k, v) in literals {
            self.bbs.create_local(child_board, &k, typed_literal(&v));
        }
        self.stack.push(sub_id.to_string());
        let root = self.node(
            &tree.root,
            child_board,
            &format!("{inst_path}/"),
            &tree.id,
            0,
            depth + 1,
        );
        self.stack.pop();
        let root = root?;
        Ok(Node {
            status: crate::NodeStatus::Idle,
            decorator: true,
            idx,
            board,
            ports: Box::new([]),
            conds,
            behavior: Box::new(SubTreeNode),
            children: vec![root],
        })
    }
}
