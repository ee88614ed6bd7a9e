//! Flat plans — LLM-Planner's comma-separated subgoals and REFLECT's
//! numbered action tuples — over the shared node set: parsing with
//! nearest-name matching, compiling to one `Sequence`, the training pool's
//! gold flat plans and deterministic TF-IDF kNN retrieval.
//!
//! A subgoal is `NodeId arg1 arg2 …` (LLM-Planner, e.g.
//! `FlyToCoordinates 3;0;1.5`) or `(NodeId, arg1, …)` (REFLECT). Arguments
//! fill the node's input ports in declaration order (`timeout_s` keeps its
//! default). Every position output of a node is bound to the blackboard
//! key of its snake-case name (`FrameExit` → `{frame_exit}`), which later
//! subgoals may pass as an argument.
//!
//! *Departure*: LLM-Planner and REFLECT map unknown actions with a sentence
//! embedder (cosine ≥ 0.8 / 0.6); no model weights are available offline,
//! so names are matched by normalised edit-distance similarity ≥ 0.6 and
//! unmatched subgoals are dropped (counted in `skipped`).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde::{Deserialize, Serialize};
use srdrone_bt::manifest::{Manifest, NodeKind, PortDirection};
use srdrone_msg::{ActionStatus, FlightLog};

use crate::chatfly::skills::snake;
use crate::error::BenchError;

/// One subgoal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Subgoal {
    /// Node ID (matched to the manifest).
    pub node: String,
    /// Arguments in input-port order.
    pub args: Vec<String>,
}

impl Subgoal {
    /// `NodeId a b` (LLM-Planner's form).
    pub fn text(&self) -> String {
        if self.args.is_empty() {
            self.node.clone()
        } else {
            format!("{} {}", self.node, self.args.join(" "))
        }
    }
}

/// A parsed flat plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlatPlan {
    /// Subgoals in order.
    pub subgoals: Vec<Subgoal>,
    /// Subgoals dropped because no node matched their action name.
    pub skipped: Vec<String>,
}

/// The input ports a subgoal's arguments fill, in order.
pub fn arg_ports(manifest: &Manifest, node: &str) -> Vec<String> {
    manifest
        .node(node)
        .map(|n| {
            n.ports
                .iter()
                .filter(|p| p.direction == PortDirection::Input && p.name != "timeout_s")
                .map(|p| p.name.clone())
                .collect()
        })
        .unwrap_or_default()
}

fn norm(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let c = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + c);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Similarity threshold of nearest-name matching.
pub const MATCH_THRESHOLD: f64 = 0.6;

/// The manifest's application action/condition node nearest to `name`
/// (normalised edit-distance similarity ≥ [`MATCH_THRESHOLD`]).
pub fn match_node(manifest: &Manifest, name: &str) -> Option<String> {
    let n = norm(name);
    if n.is_empty() {
        return None;
    }
    let mut best: Option<(f64, &str)> = None;
    for m in manifest
        .application_nodes()
        .filter(|m| matches!(m.kind, NodeKind::Action | NodeKind::Condition))
    {
        let id = norm(&m.id);
        let sim = if id == n {
            1.0
        } else {
            1.0 - levenshtein(&id, &n) as f64 / id.len().max(n.len()) as f64
        };
        if best.is_none_or(|(b, _)| sim > b) {
            best = Some((sim, &m.id));
        }
    }
    best.filter(|(s, _)| *s >= MATCH_THRESHOLD)
        .map(|(_, id)| id.to_string())
}

fn parse_one(manifest: &Manifest, raw: &str, out: &mut FlatPlan) {
    let mut t = raw.trim();
    // Numbered lines: `1. …`, `2) …`.
    if let Some(i) = t.find(['.', ')']) {
        if i > 0 && t[..i].chars().all(|c| c.is_ascii_digit()) {
            t = t[i + 1..].trim();
        }
    }
    let t = t.trim_end_matches(['.', ',']).trim();
    if t.is_empty() {
        return;
    }
    let parts: Vec<String> = if t.starts_with('(') {
        t.trim_start_matches('(')
            .trim_end_matches(')')
            .split(',')
            .map(|p| p.trim().trim_matches(['\'', '"']).to_string())
            .filter(|p| !p.is_empty())
            .collect()
    } else {
        t.split_whitespace()
            .map(|p| p.trim_matches(['\'', '"']).to_string())
            .collect()
    };
    let Some((name, args)) = parts.split_first() else {
        return;
    };
    match match_node(manifest, name) {
        Some(node) => out.subgoals.push(Subgoal {
            node,
            args: args.to_vec(),
        }),
        None => out.skipped.push(t.to_string()),
    }
}

/// Parses LLM-Planner's comma-separated subgoals (line breaks also
/// separate). Text before a `Next Plans:` header is ignored.
pub fn parse_flat(manifest: &Manifest, text: &str) -> FlatPlan {
    let body = match text.rfind("Next Plans:") {
        Some(i) => &text[i + "Next Plans:".len()..],
        None => text,
    };
    let mut out = FlatPlan::default();
    for line in body.lines() {
        for part in line.split(',') {
            parse_one(manifest, part, &mut out);
        }
    }
    out
}

/// Parses REFLECT's numbered action tuples, one per line.
pub fn parse_tuples(manifest: &Manifest, text: &str) -> FlatPlan {
    let mut out = FlatPlan::default();
    for line in text.lines() {
        parse_one(manifest, line, &mut out);
    }
    out
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Compiles subgoals to one `Sequence` tree (BT XML). Extra arguments are
/// an error (the plan is invalid); missing ones leave the port to its
/// default (validation rejects a missing required port).
pub fn compile(manifest: &Manifest, subgoals: &[Subgoal]) -> Result<String, String> {
    if subgoals.is_empty() {
        return Err("the plan has no subgoal".into());
    }
    let mut body = String::new();
    for (i, s) in subgoals.iter().enumerate() {
        let ports = arg_ports(manifest, &s.node);
        if s.args.len() > ports.len() {
            return Err(format!(
                "subgoal {} `{}`: {} takes {} argument(s) ({}), got {}",
                i + 1,
                s.text(),
                s.node,
                ports.len(),
                ports.join(", "),
                s.args.len()
            ));
        }
        let mut attrs = String::new();
        for (p, a) in ports.iter().zip(&s.args) {
            attrs.push_str(&format!(" {p}=\"{}\"", esc(a)));
        }
        if let Some(m) = manifest.node(&s.node) {
            for p in m
                .ports
                .iter()
                .filter(|p| p.direction != PortDirection::Input && p.type_name == "Position3D")
            {
                attrs.push_str(&format!(" {}=\"{{{}}}\"", p.name, snake(&p.name)));
            }
        }
        body.push_str(&format!("<{}{attrs}/>", s.node));
    }
    Ok(format!(
        "<root BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\"><BehaviorTree ID=\"MainTree\"><Sequence>{body}</Sequence></BehaviorTree></root>"
    ))
}

/// The subgoals a flight completed: its successful action records in
/// order, with the port values as resolved (`{key}` inputs become the
/// values they had).
pub fn completed_subgoals(manifest: &Manifest, log: &FlightLog) -> Vec<Subgoal> {
    log.actions
        .iter()
        .filter(|a| a.status == ActionStatus::Success)
        .filter(|a| manifest.node(&a.node_id).is_some())
        .map(|a| {
            let ports = arg_ports(manifest, &a.node_id);
            let mut args: Vec<String> = Vec::new();
            let mut pending = Vec::new();
            for p in ports {
                match a.ports.get(&p) {
                    Some(v) => {
                        args.append(&mut pending);
                        args.push(v.replace(' ', ""));
                    }
                    None => pending.push(
                        manifest
                            .node(&a.node_id)
                            .and_then(|m| m.port(&p))
                            .and_then(|pm| pm.default.clone())
                            .unwrap_or_default(),
                    ),
                }
            }
            Subgoal {
                node: a.node_id.clone(),
                args,
            }
        })
        .collect()
}

/// Object classes the flight's perception nodes saw (LLM-Planner's
/// "visible objects", the union over the flight).
pub fn seen_objects(log: &FlightLog) -> Vec<String> {
    let mut v: Vec<String> = log
        .actions
        .iter()
        .flat_map(|a| a.observations.iter())
        .map(|o| o.class_name.clone())
        .collect();
    v.sort();
    v.dedup();
    v
}

/// One training task with its gold flat plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoolEntry {
    /// Training task id.
    pub id: String,
    /// Instruction.
    pub instruction: String,
    /// Briefing text.
    pub briefing: String,
    /// Gold flat plan: the subgoals the gold plan's flight completed.
    pub plan: Vec<Subgoal>,
    /// Object classes seen along the gold flight.
    pub seen: Vec<String>,
}

/// Reads a pool file (JSON lines; missing file: empty pool).
pub fn read_pool(path: &Path) -> Result<Vec<PoolEntry>, BenchError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(BenchError::io(path, e)),
    };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| BenchError::Store {
                path: path.to_path_buf(),
                line: i + 1,
                message: e.to_string(),
            })
        })
        .collect()
}

fn tokens(s: &str) -> Vec<String> {
    s.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| w.len() > 1)
        .map(|w| w.to_ascii_lowercase())
        .collect()
}

/// The `k` pool entries nearest to `instruction` by TF-IDF cosine over
/// instruction words (ties: pool order). LLM-Planner uses a sentence
/// embedder (MiniLM); this deterministic retriever stands in for it.
pub fn knn<'p>(pool: &'p [PoolEntry], instruction: &str, k: usize) -> Vec<&'p PoolEntry> {
    let docs: Vec<Vec<String>> = pool.iter().map(|p| tokens(&p.instruction)).collect();
    let n = docs.len() as f64;
    let mut df: HashMap<&str, f64> = HashMap::new();
    for d in &docs {
        let mut seen: Vec<&str> = d.iter().map(String::as_str).collect();
        seen.sort();
        seen.dedup();
        for w in seen {
            *df.entry(w).or_default() += 1.0;
        }
    }
    let vec = |toks: &[String]| -> BTreeMap<String, f64> {
        let mut v = BTreeMap::new();
        for t in toks {
            *v.entry(t.clone()).or_insert(0.0) += 1.0;
        }
        for (w, x) in v.iter_mut() {
            let idf = ((n + 1.0) / (df.get(w.as_str()).copied().unwrap_or(0.0) + 1.0)).ln() + 1.0;
            *x *= idf;
        }
        v
    };
    let cos = |a: &BTreeMap<String, f64>, b: &BTreeMap<String, f64>| {
        let dot: f64 = a.iter().map(|(w, x)| x * b.get(w).unwrap_or(&0.0)).sum();
        let na = a.values().map(|x| x * x).sum::<f64>().sqrt();
        let nb = b.values().map(|x| x * x).sum::<f64>().sqrt();
        if na == 0.0 || nb == 0.0 {
            0.0
        } else {
            dot / (na * nb)
        }
    };
    let q = vec(&tokens(instruction));
    let mut scored: Vec<(f64, usize)> = docs
        .iter()
        .enumerate()
        .map(|(i, d)| (cos(&q, &vec(d)), i))
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    scored.into_iter().take(k).map(|(_, i)| &pool[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest() -> Manifest {
        let p = srdrone_drone::Profile::resolve("indoor-px4", None).unwrap();
        srdrone_drone::profile_manifest(&p)
    }

    #[test]
    fn parses_both_forms_with_nearest_names_and_compiles() {
        let m = manifest();
        let p = parse_flat(
            &m,
            "Next Plans: TakeOff 0;0;1.5, Move_Forward 2, FlyToCoordinate {frame_exit}, DanceWildly, Land",
        );
        let names: Vec<&str> = p.subgoals.iter().map(|s| s.node.as_str()).collect();
        assert_eq!(
            names,
            ["TakeOff", "MoveForward", "FlyToCoordinates", "Land"]
        );
        assert_eq!(p.skipped, ["DanceWildly"]);
        let t = parse_tuples(
            &m,
            "1. (TakeOff, 0;0;1.0)\n2. (ForwardDetectFrame)\n3. (Land)",
        );
        assert_eq!(t.subgoals.len(), 3);
        let xml = compile(&m, &t.subgoals).unwrap();
        assert!(
            xml.contains("<TakeOff takeoff_target=\"0;0;1.0\"/>"),
            "{xml}"
        );
        assert!(xml.contains("FrameExit=\"{frame_exit}\""), "{xml}");
        let e = compile(&m, &parse_flat(&m, "Land 1 2").subgoals).unwrap_err();
        assert!(e.contains("takes 0 argument"), "{e}");
    }

    #[test]
    fn knn_prefers_shared_rare_words() {
        let e = |id: &str, ins: &str| PoolEntry {
            id: id.into(),
            instruction: ins.into(),
            briefing: String::new(),
            plan: vec![],
            seen: vec![],
        };
        let pool = vec![
            e("a", "fly forward then land"),
            e("b", "find the red balloon and land"),
            e("c", "fly through the frame and land"),
        ];
        let hits = knn(&pool, "Pass through the square frame", 2);
        assert_eq!(hits[0].id, "c");
        assert_eq!(hits.len(), 2);
    }
}
