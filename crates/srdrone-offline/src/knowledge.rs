//! What the planner knows about the scene, read from a briefing.
//!
//! A briefing reaches a reasoner as text ([`PlanRequest`'s `briefing`] in the
//! reasoners crate). [`SceneKnowledge::from_briefing_text`] reads three forms:
//!
//! 1. JSON: a `srdrone_msg::task::Briefing` object (`text`, `objects`,
//!    `points`), optionally embedded in other text;
//! 2. the canonical lines [`render_briefing`] writes (`Point target: (4, 1, 0).`,
//!    `Object nfz-1: no-fly zone polygon [(1, 0), (2, 0), (2, 3), (1, 3)].`, …);
//! 3. free English sentences such as "The target point is at (4, 1)." or
//!    "A no-fly zone covers x ∈ [1, 2], y ∈ [0, 3].", read by keywords.
//!
//! Nothing here ever sees hidden truth: only what the text says.
//!
//! [`PlanRequest`'s `briefing`]: https://example.invalid/srdrone

use srdrone_msg::geometry::Vec3;
use srdrone_msg::scene::{Room, SceneObject, Shape};
use srdrone_msg::task::{Briefing, NamedPoint, Start};

/// The planner's knowledge of the scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneKnowledge {
    /// Start pose (landed).
    pub start: Start,
    /// The room (flight volume).
    pub room: Room,
    /// Named points (`target`, `center`, …).
    pub points: Vec<NamedPoint>,
    /// Known objects: no-fly zones, obstacles, briefed frames or marks.
    pub objects: Vec<SceneObject>,
    /// Qualitative hints read from the text (`beyond_zone`: a hidden
    /// object lies past the no-fly zones).
    pub hints: Vec<String>,
}

impl SceneKnowledge {
    /// Knowledge from a structured briefing.
    pub fn from_briefing(b: &Briefing, start: Start, room: Room) -> Self {
        let mut k = SceneKnowledge {
            start,
            room,
            points: b.points.clone(),
            objects: b.objects.clone(),
            hints: Vec::new(),
        };
        if !b.text.is_empty() {
            k.merge_text(&b.text);
        }
        k
    }

    /// Reads a briefing given as text (JSON, canonical lines or prose).
    pub fn from_briefing_text(text: &str) -> Self {
        let mut k = SceneKnowledge::default();
        if let Some(b) = embedded_json_briefing(text) {
            k.points = b.points;
            k.objects = b.objects;
            let rest = b.text;
            k.merge_text(&rest);
        }
        k.merge_text(text);
        k
    }

    /// The named point `name` (exact, then prefix match), if known.
    pub fn point(&self, name: &str) -> Option<Vec3> {
        self.points
            .iter()
            .find(|p| p.name == name)
            .or_else(|| self.points.iter().find(|p| p.name.starts_with(name)))
            .map(|p| p.position)
    }

    /// Every briefed no-fly-zone polygon.
    pub fn no_fly_zones(&self) -> Vec<(&str, &[[f64; 2]])> {
        self.objects
            .iter()
            .filter_map(|o| match &o.shape {
                Shape::NoFlyZone { polygon, .. } => Some((o.id.as_str(), polygon.as_slice())),
                _ => None,
            })
            .collect()
    }

    /// Briefed objects of detector class `class`.
    pub fn objects_of(&self, class: &str) -> impl Iterator<Item = &SceneObject> + '_ {
        let class = class.to_string();
        self.objects
            .iter()
            .filter(move |o| o.shape.class_name() == class)
    }

    fn add_point(&mut self, name: &str, p: Vec3) {
        if self.points.iter().any(|q| q.name == name) {
            return;
        }
        self.points.push(NamedPoint {
            name: name.to_string(),
            position: p,
        });
    }

    fn add_object(&mut self, prefix: &str, shape: Shape) {
        let dup = self
            .objects
            .iter()
            .any(|o| o.shape.class_name() == shape.class_name() && same_place(&o.shape, &shape));
        if dup {
            return;
        }
        let n = self
            .objects
            .iter()
            .filter(|o| o.shape.class_name() == shape.class_name())
            .count();
        self.objects.push(SceneObject {
            id: format!("{prefix}-{}", n + 1),
            shape,
        });
    }

    /// Adds whatever the sentences of `text` state.
    fn merge_text(&mut self, text: &str) {
        for sentence in sentences(text) {
            self.read_sentence(&sentence);
        }
    }

    fn read_sentence(&mut self, raw: &str) {
        let s = normalise(raw);
        if has_any(
            &s,
            &[
                "beyond the zone",
                "beyond the no-fly",
                "past the zone",
                "behind the zone",
                "beyond it",
                "far side of the zone",
                "other side of the zone",
            ],
        ) && !self.hints.iter().any(|h| h == "beyond_zone")
        {
            self.hints.push("beyond_zone".into());
        }
        let tuples = tuples(&s);
        let ranges = axis_ranges(&s);
        // Canonical and prose forms share the keyword tests below.
        let about_start = s.starts_with("start")
            || s.contains("drone starts")
            || s.contains("starts landed")
            || s.contains("start pose");
        if about_start && (s.contains("yaw") || s.contains("facing") || s.contains("landed")) {
            if let Some(p) = tuples.first() {
                self.start.position = Vec3::new(p.x, p.y, 0.0);
            }
            if let Some(y) = number_after(&s, "yaw") {
                self.start.yaw_deg = y;
            } else if let Some(i) = s.find("facing ") {
                let w = &s[i + 7..];
                self.start.yaw_deg = if w.starts_with("+y") || w.starts_with("y") {
                    90.0
                } else if w.starts_with("-x") {
                    180.0
                } else if w.starts_with("-y") {
                    -90.0
                } else {
                    0.0
                };
            }
            return;
        }
        if s.starts_with("room") || (s.contains("room") && ranges.x.is_some() && ranges.y.is_some())
        {
            if let (Some(x), Some(y)) = (ranges.x, ranges.y) {
                let ceiling =
                    number_after(&s, "ceiling at").or_else(|| number_after(&s, "ceiling"));
                let (z0, z1) = ranges
                    .z
                    .unwrap_or((self.room.min.z, ceiling.unwrap_or(self.room.max.z)));
                self.room = Room {
                    min: Vec3::new(x.0, y.0, z0),
                    max: Vec3::new(x.1, y.1, z1),
                };
            }
            return;
        }
        let zone_like = ranges.x.is_some()
            && ranges.y.is_some()
            && !s.contains("room")
            && has_any(
                &s,
                &["covers", "other", "second", "another", "zone", "area"],
            );
        if zone_like
            || has_any(
                &s,
                &[
                    "no-fly",
                    "no fly",
                    "nofly",
                    "nfz",
                    "restricted",
                    "forbidden",
                    "keep-out",
                    "keep out",
                ],
            )
        {
            let polygon = polygon_list(&s).or_else(|| match (ranges.x, ranges.y) {
                (Some(x), Some(y)) => Some(vec![[x.0, y.0], [x.1, y.0], [x.1, y.1], [x.0, y.1]]),
                _ => None,
            });
            if let Some(polygon) = polygon {
                if polygon.len() >= 3 {
                    self.add_object(
                        "nfz",
                        Shape::NoFlyZone {
                            polygon,
                            z_min: None,
                            z_max: None,
                        },
                    );
                }
            }
            // A sentence about zones may also name the target point.
            if !has_any(&s, &["target", "goal", "destination"]) {
                return;
            }
        }
        if has_any(&s, &["cylinder", "pillar", "column", "pole"]) {
            if let Some(c) = tuples.first() {
                let radius = number_after_any(&s, &["radius", "r "]).unwrap_or_else(|| {
                    number_after_any(&s, &["diameter"])
                        .map(|d| d / 2.0)
                        .unwrap_or(0.25)
                });
                let height = number_after_any(&s, &["height", "tall", "h "]).unwrap_or(1.0);
                self.add_object(
                    "cylinder",
                    Shape::Cylinder {
                        center: Vec3::new(c.x, c.y, 0.0),
                        radius,
                        height,
                    },
                );
            }
            return;
        }
        if has_any(
            &s,
            &[
                "box",
                "rectangular obstacle",
                "cuboid",
                "block",
                "crate",
                "wall",
            ],
        ) {
            if let Some(c) = tuples.first() {
                let (sx, sy, sz) = size_triple(&s)
                    .or_else(|| {
                        let dx =
                            number_before_any(&s, &[" m deep", " m long", "m deep", "m long"])?;
                        let dy = number_before_any(&s, &[" m wide", "m wide"])?;
                        let dz = number_before_any(&s, &[" m tall", " m high", "m tall", "m high"])
                            .unwrap_or(0.0);
                        Some((dx, dy, dz))
                    })
                    .unwrap_or((0.6, 1.0, self.room.max.z));
                let sz = if sz <= 0.0 { self.room.max.z } else { sz };
                let yaw = number_after(&s, "yaw").unwrap_or(0.0);
                self.add_object(
                    "box",
                    Shape::Box {
                        center: Vec3::new(c.x, c.y, if c.z > 0.0 { c.z } else { sz / 2.0 }),
                        size: Vec3::new(sx, sy, sz),
                        yaw_deg: yaw,
                    },
                );
            }
            return;
        }
        if has_any(&s, &["frame", "gate", "hoop", "ring"]) {
            if let Some(c) = tuples.first() {
                let opening =
                    number_after_any(&s, &["opening", "side", "wide", "width"]).unwrap_or(1.0);
                let yaw = number_after(&s, "yaw").unwrap_or_else(|| {
                    // "facing the start": its normal points back at the start.
                    let d = Vec3::new(c.x, c.y, 0.0) - self.start.position;
                    d.y.atan2(d.x).to_degrees()
                });
                self.add_object(
                    "frame",
                    Shape::Frame {
                        center: *c,
                        yaw_deg: yaw,
                        opening,
                        bar: number_after(&s, "bar").unwrap_or(0.05),
                    },
                );
            }
            return;
        }
        if has_any(
            &s,
            &[
                "landing mark",
                "landing pad",
                "helipad",
                "landing marker",
                "landing target",
            ],
        ) {
            if let Some(c) = tuples.first() {
                let size = number_after_any(&s, &["size", "side"]).unwrap_or(0.5);
                self.add_object(
                    "mark",
                    Shape::LandingMark {
                        center: Vec3::new(c.x, c.y, 0.0),
                        size,
                    },
                );
            }
            return;
        }
        if s.contains("balloon") {
            if let Some(c) = tuples.first() {
                self.add_object(
                    "balloon",
                    Shape::Balloon {
                        center: *c,
                        radius: number_after(&s, "radius").unwrap_or(0.2),
                    },
                );
            }
            return;
        }
        // Named points: "Point target: (4, 1, 0)", "the target point is at (4,1)",
        // "center point (1, 1)".
        if let Some(rest) = s.strip_prefix("point ") {
            if let (Some(name), Some(p)) = (rest.split(':').next(), tuples.first()) {
                self.add_point(name.trim(), *p);
            }
            return;
        }
        const NAMES: [(&str, &[&str]); 3] = [
            ("target", &["target", "goal", "destination"]),
            ("center", &["center", "centre", "middle"]),
            ("waypoint", &["waypoint", "checkpoint"]),
        ];
        for (name, words) in NAMES {
            if has_any(&s, words) {
                if let Some(p) = tuples.first() {
                    self.add_point(name, *p);
                    return;
                }
            }
        }
    }
}

fn same_place(a: &Shape, b: &Shape) -> bool {
    match (a, b) {
        (Shape::NoFlyZone { polygon: p, .. }, Shape::NoFlyZone { polygon: q, .. }) => {
            p.len() == q.len()
                && p.iter()
                    .zip(q)
                    .all(|(u, v)| (u[0] - v[0]).abs() < 1e-6 && (u[1] - v[1]).abs() < 1e-6)
        }
        _ => a.center().dist_xy(b.center()) < 1e-6,
    }
}

/// Renders a structured briefing in the canonical line form this module reads
/// back exactly (so a refinement loop can pass any briefing as text).
pub fn render_briefing(b: &Briefing, start: Start, room: Room) -> String {
    let mut out = String::new();
    if !b.text.trim().is_empty() {
        out.push_str(b.text.trim());
        out.push('\n');
    }
    out.push_str(&format!(
        "Start: landed at NWU({}, {}, {}), yaw {} deg.\n",
        f(start.position.x),
        f(start.position.y),
        f(start.position.z),
        f(start.yaw_deg)
    ));
    out.push_str(&format!(
        "Room: x in [{}, {}], y in [{}, {}], z in [{}, {}].\n",
        f(room.min.x),
        f(room.max.x),
        f(room.min.y),
        f(room.max.y),
        f(room.min.z),
        f(room.max.z)
    ));
    for p in &b.points {
        out.push_str(&format!(
            "Point {}: ({}, {}, {}).\n",
            p.name,
            f(p.position.x),
            f(p.position.y),
            f(p.position.z)
        ));
    }
    for o in &b.objects {
        out.push_str(&format!("Object {}: {}.\n", o.id, describe_shape(&o.shape)));
    }
    out
}

/// One-line description of a shape in the canonical form.
pub fn describe_shape(s: &Shape) -> String {
    match s {
        Shape::NoFlyZone { polygon, .. } => {
            let pts: Vec<String> = polygon
                .iter()
                .map(|p| format!("({}, {})", f(p[0]), f(p[1])))
                .collect();
            format!("no-fly zone polygon [{}]", pts.join(", "))
        }
        Shape::Cylinder {
            center,
            radius,
            height,
        } => format!(
            "cylinder at ({}, {}, {}), radius {}, height {}",
            f(center.x),
            f(center.y),
            f(center.z),
            f(*radius),
            f(*height)
        ),
        Shape::Box {
            center,
            size,
            yaw_deg,
        } => format!(
            "box at ({}, {}, {}), size {} x {} x {}, yaw {}",
            f(center.x),
            f(center.y),
            f(center.z),
            f(size.x),
            f(size.y),
            f(size.z),
            f(*yaw_deg)
        ),
        Shape::Frame {
            center,
            yaw_deg,
            opening,
            bar,
        } => format!(
            "square frame at ({}, {}, {}), yaw {}, opening {}, bar {}",
            f(center.x),
            f(center.y),
            f(center.z),
            f(*yaw_deg),
            f(*opening),
            f(*bar)
        ),
        Shape::LandingMark { center, size } => format!(
            "landing mark at ({}, {}, {}), size {}",
            f(center.x),
            f(center.y),
            f(center.z),
            f(*size)
        ),
        Shape::Balloon { center, radius } => format!(
            "balloon at ({}, {}, {}), radius {}",
            f(center.x),
            f(center.y),
            f(center.z),
            f(*radius)
        ),
        _ => "object".to_string(),
    }
}

/// Formats a number compactly (no trailing zeros, at most 3 decimals).
pub(crate) fn f(x: f64) -> String {
    let x = if x.abs() < 5e-4 { 0.0 } else { x };
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn embedded_json_briefing(text: &str) -> Option<Briefing> {
    let start = text.find('{')?;
    let end = text.rfind('}')?;
    if end <= start {
        return None;
    }
    let v: serde_json::Value = serde_json::from_str(&text[start..=end]).ok()?;
    let v = v.get("briefing").cloned().unwrap_or(v);
    if v.get("objects").is_none() && v.get("points").is_none() {
        return None;
    }
    serde_json::from_value(v).ok()
}

/// Splits text into sentences: at newlines and at '.', '!' or ';' followed
/// by whitespace (so decimals survive).
pub(crate) fn sentences(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let chars: Vec<char> = text.chars().collect();
    let mut depth = 0i32;
    for (i, &c) in chars.iter().enumerate() {
        let next_ws = chars.get(i + 1).is_none_or(|n| n.is_whitespace());
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth = (depth - 1).max(0),
            _ => {}
        }
        let blank_line = c == '\n' && chars.get(i + 1) == Some(&'\n');
        if blank_line || ((c == '.' || c == '!' || c == '?' || (c == ';' && depth == 0)) && next_ws)
        {
            if !cur.trim().is_empty() {
                out.push(cur.trim().to_string());
            }
            cur.clear();
        } else {
            cur.push(if c == '\n' { ' ' } else { c });
        }
    }
    if !cur.trim().is_empty() {
        out.push(cur.trim().to_string());
    }
    out
}

/// Lower-cases and maps look-alike characters to ASCII.
pub(crate) fn normalise(s: &str) -> String {
    s.to_lowercase()
        .replace(['×', '*'], " x ")
        .replace('∈', " in ")
        .replace(['−', '–', '—'], "-")
        .replace('，', ",")
        .replace('（', "(")
        .replace('）', ")")
        .replace('°', " deg ")
}

/// `&s[a..b]` widened to char boundaries (never panics).
pub(crate) fn slice(s: &str, a: usize, b: usize) -> &str {
    let mut a = a.min(s.len());
    while !s.is_char_boundary(a) {
        a -= 1;
    }
    let mut b = b.min(s.len()).max(a);
    while !s.is_char_boundary(b) {
        b += 1;
    }
    &s[a..b]
}

pub(crate) fn has_any(s: &str, words: &[&str]) -> bool {
    words.iter().any(|w| s.contains(w))
}

/// Parses a float at the start of `s`, returning it and the bytes consumed.
pub(crate) fn leading_number(s: &str) -> Option<(f64, usize)> {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
        i += 1;
    }
    let digits_start = i;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i == digits_start {
        return None;
    }
    // A trailing '.' ends a sentence, not the number.
    let mut j = i;
    while j > digits_start && b[j - 1] == b'.' {
        j -= 1;
    }
    s[..j].parse::<f64>().ok().map(|v| (v, j))
}

/// All numbers in `s`, with their byte offsets.
pub(crate) fn numbers(s: &str) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (b[i] == b'-' && i + 1 < b.len() && (b[i + 1].is_ascii_digit() || b[i + 1] == b'.'))
            || (b[i] == b'.' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        let prev_alnum = i > 0 && (b[i - 1].is_ascii_alphabetic() || b[i - 1] == b'_');
        if starts && !prev_alnum {
            if let Some((v, n)) = leading_number(&s[i..]) {
                out.push((i, v));
                i += n.max(1);
                continue;
            }
        }
        i += 1;
    }
    out
}

/// Tuples written `(a, b)` or `(a, b, c)` (separators `,` or `;`); 2-tuples
/// get z = 0.
pub(crate) fn tuples(s: &str) -> Vec<Vec3> {
    tuples_at(s).into_iter().map(|(_, v)| v).collect()
}

/// Tuples with their byte offsets.
pub(crate) fn tuples_at(s: &str) -> Vec<(usize, Vec3)> {
    let mut out = Vec::new();
    let mut rest = s;
    let mut base = 0;
    while let Some(open) = rest.find('(') {
        let after = &rest[open + 1..];
        let Some(close) = after.find(')') else { break };
        let inner = &after[..close];
        let parts: Vec<&str> = inner
            .split([',', ';'])
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .collect();
        let vals: Vec<f64> = parts.iter().filter_map(|p| p.parse::<f64>().ok()).collect();
        if (vals.len() == 2 || vals.len() == 3) && vals.len() == parts.len() {
            let z = vals.get(2).copied().unwrap_or(0.0);
            out.push((base + open, Vec3::new(vals[0], vals[1], z)));
        }
        base += open + 1 + close + 1;
        rest = &after[close + 1..];
    }
    out
}

/// A polygon written as a list of 2-D tuples (at least three).
fn polygon_list(s: &str) -> Option<Vec<[f64; 2]>> {
    let t = tuples(s);
    (t.len() >= 3).then(|| t.iter().map(|p| [p.x, p.y]).collect())
}

#[derive(Default)]
struct AxisRanges {
    x: Option<(f64, f64)>,
    y: Option<(f64, f64)>,
    z: Option<(f64, f64)>,
}

/// Axis ranges such as `x in [1, 2]`, `x ∈ [1,2]`, `x from 1 to 2`,
/// `1 <= x <= 2`, `x between 1 and 2`.
fn axis_ranges(s: &str) -> AxisRanges {
    let mut r = AxisRanges::default();
    let b = s.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        if !(c == b'x' || c == b'y' || c == b'z') {
            continue;
        }
        let word_start = i == 0 || !b[i - 1].is_ascii_alphanumeric();
        let word_end = i + 1 >= b.len() || !b[i + 1].is_ascii_alphanumeric();
        if !(word_start && word_end) {
            continue;
        }
        let tail = &s[i + 1..];
        let nums = numbers(tail);
        // The two numbers must follow within a short window.
        let window: Vec<f64> = nums
            .iter()
            .take_while(|(off, _)| *off < 24)
            .map(|(_, v)| *v)
            .collect();
        let lead = tail.trim_start();
        let ok = lead.starts_with("in")
            || lead.starts_with('[')
            || lead.starts_with("from")
            || lead.starts_with("between")
            || lead.starts_with('=')
            || lead.starts_with(':')
            || lead.starts_with("range");
        let range = if ok && window.len() >= 2 {
            Some((window[0].min(window[1]), window[0].max(window[1])))
        } else {
            // "1 <= x <= 2"
            let head = &s[..i];
            let before = numbers(head);
            match (before.last(), nums.first()) {
                (Some((off, lo)), Some((o2, hi)))
                    if head[*off..].contains('<') && tail[..*o2].contains('<') =>
                {
                    Some((lo.min(*hi), lo.max(*hi)))
                }
                _ => None,
            }
        };
        if let Some(rg) = range {
            match c {
                b'x' if r.x.is_none() => r.x = Some(rg),
                b'y' if r.y.is_none() => r.y = Some(rg),
                b'z' if r.z.is_none() => r.z = Some(rg),
                _ => {}
            }
        }
    }
    r
}

/// The first number after `word`, if it follows within a few characters.
pub(crate) fn number_after(s: &str, word: &str) -> Option<f64> {
    let i = s.find(word)?;
    let tail = &s[i + word.len()..];
    numbers(tail)
        .into_iter()
        .find(|(off, _)| *off < 12)
        .map(|(_, v)| v)
}

/// The last number shortly before `word`.
fn number_before(s: &str, word: &str) -> Option<f64> {
    let i = s.find(word)?;
    let head = slice(s, i.saturating_sub(10), i);
    numbers(head).last().map(|(_, v)| *v)
}

fn number_before_any(s: &str, words: &[&str]) -> Option<f64> {
    words.iter().find_map(|w| number_before(s, w))
}

fn number_after_any(s: &str, words: &[&str]) -> Option<f64> {
    words.iter().find_map(|w| number_after(s, w))
}

/// A size such as `0.6 x 1.0 m`, `0.6 x 1.0 x 3.0` or `size 0.6 by 1.0`.
fn size_triple(s: &str) -> Option<(f64, f64, f64)> {
    let s2 = s.replace(" by ", " x ");
    let nums = numbers(&s2);
    for w in nums.windows(2) {
        let (o1, a) = w[0];
        let (o2, b) = w[1];
        let between = &s2[o1..o2];
        if between.contains('x') && !between.contains('(') && !between.contains(')') {
            let third = nums
                .iter()
                .find(|(o, _)| *o > o2)
                .filter(|(o3, _)| s2[o2..*o3].contains('x'))
                .map(|(_, v)| *v)
                .unwrap_or(0.0);
            return Some((a, b, third));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prose_target_and_nfz_ranges() {
        let k = SceneKnowledge::from_briefing_text(
            "The target point is at (4, 1). A no-fly zone covers x ∈ [1, 2], y ∈ [0, 3].",
        );
        assert_eq!(k.point("target"), Some(Vec3::new(4.0, 1.0, 0.0)));
        let z = k.no_fly_zones();
        assert_eq!(z.len(), 1);
        assert_eq!(
            z[0].1,
            &[[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]][..]
        );
    }

    #[test]
    fn canonical_round_trip() {
        let b = Briefing {
            text: "Indoor flight.".into(),
            points: vec![NamedPoint {
                name: "target".into(),
                position: Vec3::new(4.0, 1.0, 0.0),
            }],
            objects: vec![
                SceneObject {
                    id: "nfz-1".into(),
                    shape: Shape::NoFlyZone {
                        polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
                        z_min: None,
                        z_max: None,
                    },
                },
                SceneObject {
                    id: "cylinder-1".into(),
                    shape: Shape::Cylinder {
                        center: Vec3::new(1.0, 1.0, 0.0),
                        radius: 0.25,
                        height: 0.6,
                    },
                },
                SceneObject {
                    id: "box-1".into(),
                    shape: Shape::Box {
                        center: Vec3::new(1.0, 0.0, 1.5),
                        size: Vec3::new(0.6, 1.0, 3.0),
                        yaw_deg: 0.0,
                    },
                },
            ],
        };
        let text = render_briefing(&b, Start::default(), Room::default());
        let k = SceneKnowledge::from_briefing_text(&text);
        assert_eq!(k.point("target"), Some(Vec3::new(4.0, 1.0, 0.0)));
        assert_eq!(k.objects.len(), 3, "{text}\n{:?}", k.objects);
        assert_eq!(k.objects[1].shape, b.objects[1].shape);
        assert_eq!(k.objects[2].shape, b.objects[2].shape);
        assert_eq!(k.room, Room::default());
    }

    #[test]
    fn json_briefing() {
        let b = Briefing {
            text: String::new(),
            points: vec![NamedPoint {
                name: "center".into(),
                position: Vec3::new(1.0, 1.0, 0.0),
            }],
            objects: vec![],
        };
        let text = format!("Scene: {}", serde_json::to_string(&b).unwrap());
        let k = SceneKnowledge::from_briefing_text(&text);
        assert_eq!(k.point("center"), Some(Vec3::new(1.0, 1.0, 0.0)));
    }

    #[test]
    fn prose_obstacles() {
        let k = SceneKnowledge::from_briefing_text(
            "A cylinder stands at (1, 1) with radius 0.25 m and height 0.6 m.\n\
             A rectangular obstacle (box) at (1, 0), 0.6 × 1.0 m, floor to ceiling.\n\
             A square frame stands at (1, 0) facing the start, opening 1.0 m.",
        );
        let kinds: Vec<&str> = k.objects.iter().map(|o| o.shape.class_name()).collect();
        assert_eq!(kinds, ["cylinder", "box", "frame"]);
        match &k.objects[1].shape {
            Shape::Box { size, .. } => {
                assert_eq!((size.x, size.y), (0.6, 1.0));
                assert_eq!(size.z, 3.0);
            }
            _ => unreachable!(),
        }
        match &k.objects[2].shape {
            Shape::Frame { yaw_deg, .. } => assert!(yaw_deg.abs() < 1e-9),
            _ => unreachable!(),
        }
    }

    #[test]
    fn numbers_and_decimals() {
        assert_eq!(sentences("Go to (1.5, 2). Then land.").len(), 2);
        assert_eq!(numbers("move -1.5 m then 2."), vec![(5, -1.5), (17, 2.0)]);
        assert_eq!(tuples("at (1; 2; 1.5) and (3,4)").len(), 2);
    }
}

#[cfg(test)]
mod more_tests {
    use super::*;

    #[test]
    fn two_zones_in_one_sentence_and_start_pose() {
        let k = SceneKnowledge::from_briefing_text(
            "The drone starts landed at (-1, -1, 0) facing +y.\nTwo no-fly zones: one covers x from 1 to 1.8 m and y from 0.5 to 3.5 m; the other covers x from 2.3 to 3 m and y from -1 to 1.2 m.",
        );
        assert_eq!(k.no_fly_zones().len(), 2);
        assert_eq!(k.start.yaw_deg, 90.0);
        assert_eq!(k.start.position, Vec3::new(-1.0, -1.0, 0.0));
    }
}
