//! The MiniSpec skill catalogue, made from the task profile's manifest.
//!
//! Every application node of the manifest (the shared action set, §3 of
//! `baselines.md`) is one **low-level skill**: its name is the node ID in
//! snake case (`MoveForward` → `move_forward`), its abbreviation follows
//! TypeFly's rule — the first letters of the `_`-separated words, two
//! characters (a one-word name gives its first two letters), and on a
//! collision three initials, then a digit — and its arguments are the
//! node's input ports in declaration order (without `timeout_s`, which
//! keeps the node's default). Descriptions are the manifest's, the same
//! wording SRDrone's own prompt shows.
//!
//! A skill returns the node's first position output (`ForwardObjPosition`,
//! `FramePosition`, …) on SUCCESS, or `True` when the node has no position
//! output; on FAILURE it returns `False`. A node's further position outputs
//! (`FrameApproach`, `FrameExit`) are **accessor skills**
//! (`frame_approach`, `fa`) returning the value of the last successful
//! call, in the spirit of TypeFly's `object_x(obj)` accessors.
//!
//! One **high-level skill** (TypeFly's `sweeping`, a stored MiniSpec macro
//! in terms of the primitives above) is added when its primitives exist:
//! `sweep(classtype)` turns left in 45° steps, at most 8 times, until the
//! forward camera sees the object, and returns its position or `False`.
//! Built-in: `log(text)` records a note and returns `True`.

use srdrone_bt::manifest::{Manifest, NodeKind, PortDirection};

/// One argument of a skill.
#[derive(Debug, Clone, PartialEq)]
pub struct SkillArg {
    /// Port name.
    pub port: String,
    /// Type name (`double`, `Distance`, `Position3D`, `std::string`).
    pub type_name: String,
    /// Default (optional argument) if any.
    pub default: Option<String>,
    /// Unit.
    pub unit: Option<String>,
    /// Range.
    pub range: Option<(f64, f64)>,
}

/// What a skill does when called.
#[derive(Debug, Clone, PartialEq)]
pub enum SkillKind {
    /// Runs the node `node` (one node, one tree, on the session's vehicle).
    Node {
        /// Node ID.
        node: String,
        /// The port whose value the call returns (first position output).
        returns: Option<String>,
        /// Every output port (written to the session's blackboard).
        outputs: Vec<String>,
    },
    /// Returns the last value of an output port of a node.
    Accessor {
        /// The node.
        node: String,
        /// The port.
        port: String,
    },
    /// A stored MiniSpec program with `$k` parameters.
    Macro(String),
    /// `log(text)`.
    Log,
}

/// One skill.
#[derive(Debug, Clone, PartialEq)]
pub struct Skill {
    /// Full name (`move_forward`).
    pub name: String,
    /// Abbreviation (`mf`).
    pub abbr: String,
    /// Arguments.
    pub args: Vec<SkillArg>,
    /// Description (the manifest's).
    pub description: String,
    /// True for high-level skills.
    pub high_level: bool,
    /// What it does.
    pub kind: SkillKind,
}

impl Skill {
    /// Arguments without a default.
    pub fn required_args(&self) -> usize {
        self.args.iter().filter(|a| a.default.is_none()).count()
    }

    /// The TypeFly catalogue line: `abbr:…,name:…,args:[…],description:…`.
    pub fn catalogue_line(&self) -> String {
        let args: Vec<String> = self
            .args
            .iter()
            .map(|a| {
                let ty = match a.type_name.as_str() {
                    "Position3D" => "point x;y;z",
                    "double" | "Distance" | "float" | "int" => "float",
                    "bool" => "bool",
                    _ => "str",
                };
                let mut s = format!("{}:{ty}", a.port);
                if let Some(u) = &a.unit {
                    s.push_str(&format!(" {u}"));
                }
                if let Some((lo, hi)) = a.range {
                    s.push_str(&format!(" in [{lo}, {hi}]"));
                }
                if let Some(d) = &a.default {
                    s.push_str(&format!(" (optional, default {d})"));
                }
                s
            })
            .collect();
        format!(
            "abbr:{},name:{},args:[{}],description:{}",
            self.abbr,
            self.name,
            args.join(","),
            self.description.replace('\n', " ")
        )
    }
}

/// The skills of one profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Catalogue {
    /// Every skill: low-level first, then high-level.
    pub skills: Vec<Skill>,
}

/// `MoveForward` → `move_forward`, `ForwardDetect2D` →
/// `forward_detect_2d`, `HLand` → `h_land`.
pub fn snake(id: &str) -> String {
    let chars: Vec<char> = id.chars().collect();
    let mut out = String::new();
    for (i, &c) in chars.iter().enumerate() {
        let prev = if i > 0 { Some(chars[i - 1]) } else { None };
        let next = chars.get(i + 1).copied();
        let boundary = match prev {
            None => false,
            Some(p) => {
                (c.is_ascii_uppercase()
                    && (p.is_ascii_lowercase()
                        || (p.is_ascii_uppercase()
                            && next.is_some_and(|n| n.is_ascii_lowercase()))))
                    || (c.is_ascii_digit() && p.is_ascii_alphabetic())
            }
        };
        if boundary && !out.ends_with('_') {
            out.push('_');
        }
        if c == '_' {
            if !out.ends_with('_') {
                out.push('_');
            }
        } else {
            out.push(c.to_ascii_lowercase());
        }
    }
    out
}

fn abbreviation(name: &str, taken: &[String]) -> String {
    let words: Vec<&str> = name.split('_').filter(|w| !w.is_empty()).collect();
    let initials: String = words.iter().filter_map(|w| w.chars().next()).collect();
    let mut cands = Vec::new();
    if words.len() == 1 {
        cands.push(words[0].chars().take(2).collect::<String>());
    } else {
        cands.push(initials.chars().take(2).collect());
        if initials.len() > 2 {
            cands.push(initials.chars().take(3).collect());
        }
        if words.len() >= 2 {
            // First letter of the first word plus the first two of the last.
            let last: String = words[words.len() - 1].chars().take(2).collect();
            cands.push(format!("{}{last}", &initials[..1]));
        }
    }
    for c in &cands {
        if !taken.contains(c) && !is_reserved(c) {
            return c.clone();
        }
    }
    let base = cands[0].clone();
    (2..)
        .map(|n| format!("{base}{n}"))
        .find(|c| !taken.contains(c))
        .unwrap_or(base)
}

fn is_reserved(s: &str) -> bool {
    matches!(s, "true" | "false" | "True" | "False")
}

impl Catalogue {
    /// The catalogue for `manifest` (its application nodes).
    pub fn from_manifest(manifest: &Manifest) -> Catalogue {
        let mut skills: Vec<Skill> = Vec::new();
        let mut taken: Vec<String> = vec!["lo".into()];
        let mut accessors: Vec<(String, String)> = Vec::new();
        for n in manifest.application_nodes() {
            if !matches!(n.kind, NodeKind::Action | NodeKind::Condition) {
                continue;
            }
            let name = snake(&n.id);
            let abbr = abbreviation(&name, &taken);
            taken.push(abbr.clone());
            let args = n
                .ports
                .iter()
                .filter(|p| p.direction == PortDirection::Input && p.name != "timeout_s")
                .map(|p| SkillArg {
                    port: p.name.clone(),
                    type_name: p.type_name.clone(),
                    default: p.default.clone(),
                    unit: p.unit.clone(),
                    range: p.range,
                })
                .collect();
            let outputs: Vec<&srdrone_bt::manifest::PortModel> = n
                .ports
                .iter()
                .filter(|p| p.direction != PortDirection::Input)
                .collect();
            let positions: Vec<&str> = outputs
                .iter()
                .filter(|p| p.type_name == "Position3D")
                .map(|p| p.name.as_str())
                .collect();
            let returns = positions.first().map(|s| s.to_string());
            for p in positions.iter().skip(1) {
                accessors.push((n.id.clone(), p.to_string()));
            }
            let ret_doc = match &returns {
                Some(p) => format!(" Returns {p} (x;y;z) on success, False on failure."),
                None => " Returns True on success, False on failure.".into(),
            };
            skills.push(Skill {
                name,
                abbr,
                args,
                description: format!("{}{ret_doc}", n.description.trim()),
                high_level: false,
                kind: SkillKind::Node {
                    node: n.id.clone(),
                    returns,
                    outputs: outputs.iter().map(|p| p.name.clone()).collect(),
                },
            });
        }
        for (node, port) in accessors {
            let name = snake(&port);
            if skills.iter().any(|s| s.name == name) {
                continue;
            }
            let abbr = abbreviation(&name, &taken);
            taken.push(abbr.clone());
            skills.push(Skill {
                description: format!(
                    "The {port} output (x;y;z) of the last successful {} call, False if none.",
                    snake(&node)
                ),
                name,
                abbr,
                args: vec![],
                high_level: false,
                kind: SkillKind::Accessor { node, port },
            });
        }
        skills.push(Skill {
            name: "log".into(),
            abbr: "lo".into(),
            args: vec![SkillArg {
                port: "text".into(),
                type_name: "std::string".into(),
                default: None,
                unit: None,
                range: None,
            }],
            description: "Write a note to the flight record; returns True.".into(),
            high_level: false,
            kind: SkillKind::Log,
        });
        let has = |id: &str| manifest.node(id).is_some();
        if has("ForwardDetect2D") && has("TurnLeft") {
            let abbr = abbreviation("sweep", &taken);
            taken.push(abbr.clone());
            skills.push(Skill {
                name: "sweep".into(),
                abbr,
                args: vec![SkillArg {
                    port: "classtype".into(),
                    type_name: "std::string".into(),
                    default: None,
                    unit: None,
                    range: None,
                }],
                description:
                    "Look for an object of class `classtype` with the forward camera; if it \
                              is not in view turn left 45 degrees and look again, at most 8 times. \
                              Returns the object's position (x;y;z) or False."
                        .into(),
                high_level: true,
                kind: SkillKind::Macro(
                    "8{_1=forward_detect_2d($1);?_1!=False{->_1};turn_left(45)};->False".into(),
                ),
            });
        }
        Catalogue { skills }
    }

    /// The skill called `name` (full name or abbreviation).
    pub fn get(&self, name: &str) -> Option<&Skill> {
        self.skills
            .iter()
            .find(|s| s.abbr == name)
            .or_else(|| self.skills.iter().find(|s| s.name == name))
    }

    /// The skill that runs node `id`.
    pub fn for_node(&self, id: &str) -> Option<&Skill> {
        self.skills
            .iter()
            .find(|s| matches!(&s.kind, SkillKind::Node { node, .. } if node == id))
    }

    /// The accessor skill of `node`'s output `port`.
    pub fn accessor(&self, node_id: &str, port_name: &str) -> Option<&Skill> {
        self.skills.iter().find(|s| {
            matches!(&s.kind, SkillKind::Accessor { node, port } if node == node_id && port == port_name)
        })
    }

    /// Every name and abbreviation (for error messages).
    pub fn names(&self) -> Vec<String> {
        self.skills
            .iter()
            .map(|s| format!("{} ({})", s.abbr, s.name))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_case_and_typefly_abbreviations() {
        assert_eq!(snake("MoveForward"), "move_forward");
        assert_eq!(snake("ForwardDetect2D"), "forward_detect_2d");
        assert_eq!(snake("HLand"), "h_land");
        assert_eq!(snake("FramePosition"), "frame_position");
        let mut taken = vec![];
        for (n, want) in [
            ("move_forward", "mf"),
            ("forward_detect_2d", "fd"),
            ("forward_detect_frame", "fdf"),
            ("land", "la"),
            ("take_off", "to"),
        ] {
            let a = abbreviation(n, &taken);
            assert_eq!(a, want, "{n}");
            taken.push(a);
        }
    }
}
