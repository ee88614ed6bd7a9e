//! Behaviour tree → MiniSpec, for the **offline adaptation** of ChatFly:
//! the offline reasoner writes no MiniSpec, so its tree is translated
//! deterministically and the program runs through the same parser, checker
//! and interpreter as an LLM's.
//!
//! Every node `n` becomes statements that leave its status in a flag
//! variable `f(n)` (`True` = SUCCESS):
//!
//! | node | MiniSpec |
//! |---|---|
//! | action / condition with a skill | `_v=abbr(args);_f=_v!=False` (outputs bound to `{key}` are copied to the key's variable on success) |
//! | `Sequence` (all kinds) | `T(c1);_s=f(c1);?_s{T(c2);_s=f(c2)};…` |
//! | `Fallback` (all kinds) | `T(c1);_s=f(c1);?_s==False{T(c2);_s=f(c2)};…` |
//! | `RetryUntilSuccessful n` | `_s=False;n{?_s==False{T(c);_s=f(c)}}` |
//! | `Repeat n` | `_s=True;n{?_s{T(c);_s=f(c)}}` |
//! | `ForceSuccess` / `ForceFailure` / `Inverter` | `T(c);_s=True` / `_s=False` / `_s=f(c)==False` |
//! | `AlwaysSuccess` / `AlwaysFailure` | `_s=True` / `_s=False` |
//!
//! The program ends with `->f(root)`. Nodes with no MiniSpec counterpart
//! (parallel and reactive timing, scripts, sub-trees, delays, timeouts)
//! make the translation fail: the episode then counts an invalid plan.
//! Blackboard reads (`{key}`) become the variable the key's writer
//! filled; a key read before any writer is a translation error.

use std::collections::HashMap;

use srdrone_bt::document::XmlNode;
use srdrone_bt::Document;

use super::parse::MAX_LOOP;
use super::skills::{Catalogue, SkillKind};

/// Why a tree has no MiniSpec translation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no MiniSpec translation: {0}")]
pub struct TranslateError(pub String);

struct Tr<'a> {
    cat: &'a Catalogue,
    next: u32,
    keys: HashMap<String, u32>,
}

impl Tr<'_> {
    fn fresh(&mut self) -> u32 {
        self.next += 1;
        self.next
    }

    fn key_var(&mut self, key: &str) -> u32 {
        if let Some(v) = self.keys.get(key) {
            return *v;
        }
        let v = self.fresh();
        self.keys.insert(key.to_string(), v);
        v
    }

    fn node(&mut self, n: &XmlNode, out: &mut Vec<String>) -> Result<u32, TranslateError> {
        let id = n.id.as_str();
        let kids = &n.children;
        let one = |kids: &[XmlNode]| -> Result<(), TranslateError> {
            if kids.len() == 1 {
                Ok(())
            } else {
                Err(TranslateError(format!(
                    "{id} at line {} needs exactly one child",
                    n.pos.line
                )))
            }
        };
        match id {
            "Sequence" | "SequenceWithMemory" | "ReactiveSequence" | "Fallback"
            | "ReactiveFallback" | "FallbackWithMemory" => {
                let fallback = id.contains("Fallback");
                let s = self.fresh();
                let Some((first, rest)) = kids.split_first() else {
                    out.push(format!("_{s}={}", if fallback { "False" } else { "True" }));
                    return Ok(s);
                };
                let f = self.node(first, out)?;
                out.push(format!("_{s}=_{f}"));
                for c in rest {
                    let mut inner = Vec::new();
                    let f = self.node(c, &mut inner)?;
                    inner.push(format!("_{s}=_{f}"));
                    out.push(format!(
                        "?_{s}{}{{{}}}",
                        if fallback { "==False" } else { "" },
                        inner.join(";")
                    ));
                }
                Ok(s)
            }
            "RetryUntilSuccessful" | "Repeat" => {
                one(kids)?;
                let port = if id == "Repeat" {
                    "num_cycles"
                } else {
                    "num_attempts"
                };
                let n_raw = n.attr(port).unwrap_or("1").trim();
                let times: i64 = n_raw.parse().map_err(|_| {
                    TranslateError(format!("{id} {port}=\"{n_raw}\" is not a literal count"))
                })?;
                let times = if times < 0 {
                    MAX_LOOP
                } else {
                    (times as u32).min(MAX_LOOP)
                };
                let retry = id == "RetryUntilSuccessful";
                let s = self.fresh();
                out.push(format!("_{s}={}", if retry { "False" } else { "True" }));
                let mut inner = Vec::new();
                let f = self.node(&kids[0], &mut inner)?;
                inner.push(format!("_{s}=_{f}"));
                out.push(format!(
                    "{times}{{?_{s}{}{{{}}}}}",
                    if retry { "==False" } else { "" },
                    inner.join(";")
                ));
                Ok(s)
            }
            "ForceSuccess" | "ForceFailure" | "Inverter" => {
                one(kids)?;
                let f = self.node(&kids[0], out)?;
                let s = self.fresh();
                out.push(match id {
                    "ForceSuccess" => format!("_{s}=True"),
                    "ForceFailure" => format!("_{s}=False"),
                    _ => format!("_{s}=_{f}==False"),
                });
                Ok(s)
            }
            "AlwaysSuccess" | "AlwaysFailure" => {
                let s = self.fresh();
                out.push(format!(
                    "_{s}={}",
                    if id == "AlwaysSuccess" {
                        "True"
                    } else {
                        "False"
                    }
                ));
                Ok(s)
            }
            _ => self.leaf(n, out),
        }
    }

    fn leaf(&mut self, n: &XmlNode, out: &mut Vec<String>) -> Result<u32, TranslateError> {
        let Some(skill) = self.cat.for_node(&n.id) else {
            return Err(TranslateError(format!(
                "node {} (line {}) has no MiniSpec counterpart",
                n.id, n.pos.line
            )));
        };
        let SkillKind::Node {
            returns, outputs, ..
        } = &skill.kind
        else {
            unreachable!("for_node returns node skills");
        };
        // Arguments in port order; an omitted middle argument takes its
        // default, omitted trailing ones are left out.
        let mut args: Vec<String> = Vec::new();
        let mut pending: Vec<String> = Vec::new();
        for a in &skill.args {
            match n.attr(&a.port) {
                Some(v) => {
                    args.append(&mut pending);
                    args.push(self.arg_text(v, &a.type_name, &n.id)?);
                }
                None => match &a.default {
                    Some(d) => pending.push(self.arg_text(d, &a.type_name, &n.id)?),
                    None => {
                        return Err(TranslateError(format!(
                            "node {} (line {}) lacks its required port {}",
                            n.id, n.pos.line, a.port
                        )))
                    }
                },
            }
        }
        let v = self.fresh();
        out.push(format!("_{v}={}({})", skill.abbr, args.join(",")));
        let f = self.fresh();
        out.push(format!("_{f}=_{v}!=False"));
        // Outputs bound to blackboard keys: copy on success.
        let mut copies = Vec::new();
        for o in outputs {
            let Some(key) = n.attr(o).and_then(|val| srdrone_bt::blackboard_key(val, o)) else {
                continue;
            };
            let key = key.to_string();
            if returns.as_deref() == Some(o.as_str()) {
                let kv = self.key_var(&key);
                copies.push(format!("_{kv}=_{v}"));
            } else if let Some(acc) = self.cat.accessor(&n.id, o) {
                let kv = self.key_var(&key);
                copies.push(format!("_{kv}={}", acc.abbr));
            }
        }
        if !copies.is_empty() {
            out.push(format!("?_{f}{{{}}}", copies.join(";")));
        }
        Ok(f)
    }

    fn arg_text(&mut self, v: &str, ty: &str, node: &str) -> Result<String, TranslateError> {
        if let Some(key) = srdrone_bt::blackboard_key(v, "") {
            return match self.keys.get(key) {
                Some(k) => Ok(format!("_{k}")),
                None => Err(TranslateError(format!(
                    "{node} reads {{{key}}}, which no earlier translated node writes"
                ))),
            };
        }
        let t = v.trim();
        let numeric = matches!(ty, "double" | "Distance" | "float" | "int");
        if numeric && t.parse::<f64>().is_ok() {
            return Ok(t.to_string());
        }
        Ok(format!("'{}'", t.replace(['\'', '"'], "")))
    }
}

/// Translates the main tree of `doc` into one MiniSpec line.
pub fn translate(doc: &Document, cat: &Catalogue) -> Result<String, TranslateError> {
    let tree = match &doc.main_tree {
        Some(m) => doc.trees.iter().find(|t| &t.id == m),
        None => doc.trees.first(),
    }
    .ok_or_else(|| TranslateError("the document has no tree".into()))?;
    let mut tr = Tr {
        cat,
        next: 0,
        keys: HashMap::new(),
    };
    let mut out = Vec::new();
    let f = tr.node(&tree.root, &mut out)?;
    out.push(format!("->_{f}"));
    Ok(out.join(";"))
}
