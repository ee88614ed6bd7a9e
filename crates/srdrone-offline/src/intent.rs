//! The instruction parser: English mission text → [`MissionIntent`], an
//! ordered list of [`Step`]s in the drone-mission vocabulary.
//!
//! The parser reads the words it is given, never a task ID or file name.
//! It splits the instruction into clauses (`then`, `and`, `after that`,
//! `finally`, `;`, sentence ends), reads each clause by keyword families
//! (take off, land, move, turn, fly to, shapes, search, cross, fly over, go
//! around, avoid no-fly zones, precision landing) and refuses — with
//! [`OfflineError::CannotPlan`] — a clause it cannot read, instead of
//! guessing.

use srdrone_msg::geometry::Vec3;

use crate::error::OfflineError;
use crate::knowledge::{has_any, leading_number, normalise, numbers, slice, tuples};

/// A direction of a relative move, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Body +x.
    Forward,
    /// Body −x.
    Back,
    /// Body +y.
    Left,
    /// Body −y.
    Right,
    /// World +z.
    Up,
    /// World −z.
    Down,
}

impl Direction {
    /// The word used in comments.
    pub fn word(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Back => "back",
            Direction::Left => "left",
            Direction::Right => "right",
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }

    /// Unit vector in the body frame (FLU).
    pub fn body_unit(self) -> Vec3 {
        match self {
            Direction::Forward => Vec3::new(1.0, 0.0, 0.0),
            Direction::Back => Vec3::new(-1.0, 0.0, 0.0),
            Direction::Left => Vec3::new(0.0, 1.0, 0.0),
            Direction::Right => Vec3::new(0.0, -1.0, 0.0),
            Direction::Up => Vec3::new(0.0, 0.0, 1.0),
            Direction::Down => Vec3::new(0.0, 0.0, -1.0),
        }
    }
}

/// A closed path shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathShape {
    /// A square with this side, m.
    Square {
        /// Side length, m.
        side: f64,
    },
    /// A rectangle: `length` along world x, `width` along world y, m.
    Rectangle {
        /// Extent along x, m.
        length: f64,
        /// Extent along y, m.
        width: f64,
    },
    /// A circle with this radius, m.
    Circle {
        /// Radius, m.
        radius: f64,
    },
    /// An equilateral triangle with this side, m.
    Triangle {
        /// Side length, m.
        side: f64,
    },
}

/// A point named in the instruction.
#[derive(Debug, Clone, PartialEq)]
pub enum PointRef {
    /// A briefing point by name (`target`, `center`, …).
    Named(String),
    /// Coordinates written in the instruction.
    At(Vec3),
    /// The start position.
    Start,
}

/// Which camera a search uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Camera {
    /// The forward camera.
    Forward,
    /// The downward camera.
    Down,
}

/// One step of a mission.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Take off (to the altitude, if given).
    TakeOff {
        /// Altitude, m.
        altitude: Option<f64>,
    },
    /// Land where the drone is.
    Land,
    /// A relative move; without a distance it is resolved from `to`.
    Move {
        /// Body direction.
        dir: Direction,
        /// Distance, m.
        distance: Option<f64>,
        /// Where the move (or the run of moves it closes) should end.
        to: Option<PointRef>,
    },
    /// A relative turn.
    Turn {
        /// Left (counter-clockwise) or right.
        left: bool,
        /// Angle, degrees.
        degrees: f64,
    },
    /// Fly to a point.
    FlyTo {
        /// The point.
        point: PointRef,
    },
    /// Fly a closed shape.
    Shape {
        /// Which shape.
        shape: PathShape,
        /// Its centre; `None`: the shape starts at the current position.
        center: Option<PointRef>,
        /// Clockwise (seen from above) instead of counter-clockwise.
        clockwise: bool,
    },
    /// Search for an object class.
    Search {
        /// Detector class label (`balloon`, `frame`, `landing_mark`, …).
        class: String,
        /// Camera to use.
        camera: Camera,
    },
    /// Fly through a (found) frame.
    CrossFrame,
    /// Fly over an obstacle.
    FlyOver {
        /// Obstacle class, if named.
        class: Option<String>,
    },
    /// Go around an obstacle.
    GoAround {
        /// Obstacle class, if named.
        class: Option<String>,
    },
    /// Precision landing on a (found) landing mark.
    LandOn {
        /// Class of the mark.
        class: String,
    },
    /// Hold position.
    Hover {
        /// Seconds.
        seconds: f64,
    },
}

/// The parsed mission.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionIntent {
    /// Steps in order.
    pub steps: Vec<Step>,
    /// Flight altitude stated in the instruction ("at 1 m height"), m.
    pub altitude: Option<f64>,
    /// The instruction asks to avoid no-fly zones.
    pub avoid_no_fly_zones: bool,
}

const FRAME_WORDS: [&str; 5] = ["frame", "gate", "hoop", "ring", "window"];
const MARK_WORDS: [&str; 6] = [
    "landing mark",
    "landing pad",
    "helipad",
    "marker",
    "mark",
    "pad",
];
const SEARCH_WORDS: [&str; 11] = [
    "find",
    "search",
    "locate",
    "look for",
    "look around for",
    "detect",
    "spot",
    "identify",
    "seek",
    "scan for",
    "discover",
];
const OBSTACLE_WORDS: [&str; 11] = [
    "obstacle", "cylinder", "pillar", "column", "pole", "box", "block", "cuboid", "crate", "wall",
    "barrier",
];
const FILLER: [&str; 16] = [
    "first",
    "please",
    "now",
    "carefully",
    "safely",
    "quickly",
    "slowly",
    "the",
    "drone",
    "then",
    "in",
    "room",
    "it",
    "next",
    "and",
    "immediately",
];

/// Parses an instruction.
pub fn parse_instruction(instruction: &str) -> Result<MissionIntent, OfflineError> {
    let text = prepare(instruction);
    if text.trim().is_empty() {
        return Err(OfflineError::cannot_plan("the instruction is empty"));
    }
    let mut intent = MissionIntent {
        steps: Vec::new(),
        altitude: altitude_phrase(&text),
        avoid_no_fly_zones: false,
    };
    let clauses = split_clauses(&text);
    let mut pending_search: Option<usize> = None;
    for clause in &clauses {
        let before = intent.steps.len();
        let understood = read_clause(clause, &mut intent)?;
        if !understood && !is_filler(clause) {
            return Err(OfflineError::cannot_plan(format!(
                "do not understand \"{}\" in \"{}\"",
                clause.trim(),
                instruction.trim()
            )));
        }
        // "find and cross the frame": the search takes the next clause's object.
        if let Some(i) = pending_search {
            if intent.steps.len() > before {
                let class = intent.steps[before..].iter().find_map(step_class);
                if let (Some(class), Step::Search { class: c, camera }) =
                    (class, &mut intent.steps[i])
                {
                    *camera = camera_for(&class, "");
                    *c = class;
                    pending_search = None;
                }
            }
        }
        if let Some(Step::Search { class, .. }) = intent.steps.last() {
            if class.is_empty() {
                pending_search = Some(intent.steps.len() - 1);
            }
        }
    }
    if let Some(i) = pending_search {
        let _ = i;
        return Err(OfflineError::cannot_plan(format!(
            "the instruction asks to search but names no object: \"{}\"",
            instruction.trim()
        )));
    }
    let acts = intent
        .steps
        .iter()
        .any(|s| !matches!(s, Step::TakeOff { .. } | Step::Land));
    if intent.steps.is_empty() && !intent.avoid_no_fly_zones {
        return Err(OfflineError::cannot_plan(format!(
            "no drone action recognised in \"{}\"",
            instruction.trim()
        )));
    }
    if !acts && intent.avoid_no_fly_zones {
        // "Avoid the no-fly zones" alone names no destination.
        return Err(OfflineError::cannot_plan(format!(
            "the instruction asks to avoid no-fly zones but names no destination: \"{}\"",
            instruction.trim()
        )));
    }
    Ok(intent)
}

fn step_class(s: &Step) -> Option<String> {
    match s {
        Step::CrossFrame => Some("frame".into()),
        Step::LandOn { class } => Some(class.clone()),
        Step::Search { class, .. } if !class.is_empty() => Some(class.clone()),
        _ => None,
    }
}

/// Lower-case, ASCII look-alikes, number words → digits, `2x2` → `2 x 2`.
fn prepare(s: &str) -> String {
    let s = normalise(s);
    let mut spaced = String::with_capacity(s.len() + 8);
    let chars: Vec<char> = s.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        let prev_digit = i > 0 && chars[i - 1].is_ascii_digit();
        let next_digit = chars.get(i + 1).is_some_and(|n| n.is_ascii_digit());
        if c == 'x' && prev_digit && next_digit {
            spaced.push_str(" x ");
        } else if c == 'm' && prev_digit && !chars.get(i + 1).is_some_and(|n| n.is_alphabetic()) {
            spaced.push_str(" m");
        } else {
            spaced.push(c);
        }
    }
    const WORDS: [(&str, &str); 14] = [
        ("one", "1"),
        ("two", "2"),
        ("three", "3"),
        ("four", "4"),
        ("five", "5"),
        ("six", "6"),
        ("seven", "7"),
        ("eight", "8"),
        ("nine", "9"),
        ("ten", "10"),
        ("half", "0.5"),
        ("a meter", "1 m"),
        ("a metre", "1 m"),
        ("ninety", "90"),
    ];
    let mut out: Vec<String> = Vec::new();
    for tok in spaced.split(' ') {
        let t = tok.trim_matches(|c: char| c == ',' || c == '.');
        match WORDS.iter().find(|(w, _)| *w == t) {
            Some((_, d)) => out.push(tok.replace(t, d)),
            None => out.push(tok.to_string()),
        }
    }
    let joined = out.join(" ");
    let joined = joined.replace("a meter", "1 m").replace("a metre", "1 m");
    joined
        .split(' ')
        .map(|tok| {
            let t = tok.trim_matches(|c: char| c == ',' || c == '.' || c == ')' || c == ';');
            if matches!(t, "meters" | "metres" | "meter" | "metre") {
                tok.replace(t, "m")
            } else {
                tok.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Splits into clauses at sequencing words. Text inside parentheses or
/// brackets is never split.
fn split_clauses(text: &str) -> Vec<String> {
    let mut protected = String::with_capacity(text.len());
    let mut depth = 0i32;
    for c in text.chars() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            _ => {}
        }
        // Commas inside tuples must not split.
        protected.push(if depth > 0 && c == ',' { '\u{1}' } else { c });
    }
    let mut s = format!(" {} ", protected.replace('\n', " . "));
    const SEPS: [&str; 15] = [
        ", and then ",
        " and then ",
        ", then ",
        " then ",
        " after that ",
        " afterwards ",
        " afterward ",
        " finally ",
        " followed by ",
        " before ",
        " and ",
        "; ",
        ". ",
        ", ",
        " next ",
    ];
    for sep in SEPS {
        s = s.replace(sep, " \u{2} ");
    }
    s.split('\u{2}')
        .map(|c| {
            c.replace('\u{1}', ",")
                .trim()
                .trim_end_matches('.')
                .trim()
                .to_string()
        })
        .filter(|c| !c.is_empty())
        .collect()
}

fn is_filler(clause: &str) -> bool {
    clause
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .all(|w| FILLER.contains(&w))
}

fn has_word(s: &str, w: &str) -> bool {
    s.split(|c: char| !c.is_alphanumeric() && c != '-')
        .any(|t| t == w)
}

/// The altitude of phrases like "at 1 m height", "at an altitude of 2 m",
/// "1.2 m high", "at a height of 0.8 m".
fn altitude_phrase(s: &str) -> Option<f64> {
    for key in [
        "height",
        "altitude",
        "high",
        "above the floor",
        "above ground",
    ] {
        let mut search = 0;
        while let Some(i) = s[search..].find(key) {
            let at = search + i;
            search = at + key.len();
            // "fly over the cylinder at 1 m height": a number shortly before.
            let head = slice(s, at.saturating_sub(14), at);
            let before = numbers(head);
            if let Some((_, v)) = before.last() {
                if head.contains(" m") {
                    return Some(*v);
                }
            }
            // "at a height of 1.2 m": a number shortly after.
            let tail = slice(s, search, search + 12);
            if let Some((_, v)) = numbers(tail).first() {
                return Some(*v);
            }
        }
    }
    None
}

/// A distance in metres stated in the clause (`1.5 m`, `50 cm`, a bare
/// number), skipping numbers inside tuples and angles.
fn distance(clause: &str) -> Option<f64> {
    let in_tuple = tuple_spans(clause);
    for (off, v) in numbers(clause) {
        if in_tuple.iter().any(|(a, b)| off > *a && off < *b) {
            continue;
        }
        let tail =
            clause[off..].trim_start_matches(|c: char| c.is_ascii_digit() || c == '.' || c == '-');
        let tail = tail.trim_start();
        if tail.starts_with("deg") || tail.starts_with("degree") {
            continue;
        }
        if tail.starts_with("cm") {
            return Some(v / 100.0);
        }
        if tail.starts_with("s ") || tail.starts_with("sec") || tail == "s" {
            continue;
        }
        return Some(v);
    }
    None
}

fn tuple_spans(s: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in s.char_indices() {
        match c {
            '(' | '[' => start = Some(i),
            ')' | ']' => {
                if let Some(a) = start.take() {
                    out.push((a, i));
                }
            }
            _ => {}
        }
    }
    out
}

fn degrees(clause: &str) -> Option<f64> {
    for (off, v) in numbers(clause) {
        let tail =
            clause[off..].trim_start_matches(|c: char| c.is_ascii_digit() || c == '.' || c == '-');
        if tail.trim_start().starts_with("deg") {
            return Some(v);
        }
    }
    None
}

fn point_ref(clause: &str) -> Option<PointRef> {
    if let Some(p) = tuples(clause).first() {
        return Some(PointRef::At(*p));
    }
    if has_any(
        clause,
        &["start", "home", "origin", "takeoff point", "take-off point"],
    ) {
        return Some(PointRef::Start);
    }
    for (name, words) in [
        ("target", &["target", "goal", "destination"][..]),
        ("center", &["center", "centre", "middle"][..]),
        ("waypoint", &["waypoint", "checkpoint"][..]),
    ] {
        if has_any(clause, words) {
            return Some(PointRef::Named(name.to_string()));
        }
    }
    // "point <name>"
    if let Some(i) = clause.find("point ") {
        let name: String = clause[i + 6..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '-')
            .collect();
        if !name.is_empty() {
            return Some(PointRef::Named(name));
        }
    }
    None
}

/// The detector class named in a clause, if any.
fn object_class(clause: &str) -> Option<String> {
    if has_any(clause, &FRAME_WORDS) {
        return Some("frame".into());
    }
    if has_any(clause, &MARK_WORDS) || has_word(clause, "h") {
        return Some("landing_mark".into());
    }
    for (class, words) in [
        ("balloon", &["balloon"][..]),
        ("cylinder", &["cylinder", "pillar", "column", "pole"][..]),
        ("box", &["box", "cuboid", "crate", "block"][..]),
    ] {
        if has_any(clause, words) {
            return Some(class.into());
        }
    }
    // A generic noun after "for a/the", "find a/the", "locate a/the".
    for lead in [
        "for a ",
        "for an ",
        "for the ",
        "find a ",
        "find an ",
        "find the ",
        "locate a ",
        "locate an ",
        "locate the ",
        "spot a ",
        "spot the ",
        "detect a ",
        "detect the ",
        "identify a ",
        "identify the ",
    ] {
        if let Some(i) = clause.find(lead) {
            let noun: Vec<&str> = clause[i + lead.len()..]
                .split(|c: char| !c.is_alphanumeric() && c != '_' && c != '-')
                .filter(|w| !w.is_empty())
                .take_while(|w| {
                    !matches!(
                        *w,
                        "in" | "on" | "at" | "near" | "inside" | "within" | "somewhere"
                    )
                })
                .collect();
            if let Some(last) = noun.last() {
                let w = last.trim_end_matches('s');
                if !w.is_empty() && !matches!(w, "it" | "object" | "thing") {
                    return Some(w.replace('-', "_"));
                }
            }
        }
    }
    None
}

fn camera_for(class: &str, clause: &str) -> Camera {
    if class == "landing_mark"
        || has_any(
            clause,
            &[
                "on the floor",
                "on the ground",
                "below",
                "beneath",
                "down camera",
                "downward",
                "underneath",
            ],
        )
    {
        Camera::Down
    } else {
        Camera::Forward
    }
}

/// Reads one clause; `Ok(false)` when nothing in it is recognised.
fn read_clause(c: &str, intent: &mut MissionIntent) -> Result<bool, OfflineError> {
    let mut understood = false;
    // No-fly zones: a flag on the whole mission.
    if has_any(
        c,
        &[
            "no-fly",
            "no fly",
            "nofly",
            "nfz",
            "restricted",
            "forbidden",
            "keep-out",
        ],
    ) {
        if has_any(
            c,
            &[
                "avoid",
                "around",
                "stay out",
                "keep out",
                "keeping out",
                "stay clear",
                "staying out",
                "out of",
                "outside",
                "without",
                "not enter",
                "never enter",
                "detour",
                "steer clear",
                "bypass",
                "away from",
                "clear of",
                "respect",
                "skirt",
                "circumvent",
            ],
        ) {
            intent.avoid_no_fly_zones = true;
            understood = true;
        } else {
            return Err(OfflineError::cannot_plan(format!(
                "the clause \"{c}\" mentions no-fly zones but not what to do with them"
            )));
        }
    }
    let class = object_class(c);
    let search = SEARCH_WORDS.iter().any(|w| c.contains(w));
    let cross = has_any(
        c,
        &[
            "cross", "through", "traverse", "pass via", "go via", "thread",
        ],
    );
    let mentions_land = has_word(c, "land")
        || c.contains("touch down")
        || c.contains("set down")
        || c.contains("landing on")
        || c.contains("come down");

    // Take off.
    if has_any(
        c,
        &[
            "take off", "takeoff", "take-off", "lift off", "liftoff", "launch",
        ],
    ) {
        let alt = distance(c).or(intent.altitude);
        intent.steps.push(Step::TakeOff { altitude: alt });
        understood = true;
        if !mentions_land {
            return Ok(true);
        }
    }
    // "find the landing mark and land on it": the mark of the last search.
    let on_it = mentions_land
        && has_any(
            c,
            &["on it", "on top of it", "onto it", "on that", "on the mark"],
        )
        && matches!(intent.steps.last(), Some(Step::Search { class, .. }) if class == "landing_mark");
    // Precision landing.
    if on_it || (mentions_land && class.as_deref() == Some("landing_mark")) {
        if search {
            intent.steps.push(Step::Search {
                class: "landing_mark".into(),
                camera: Camera::Down,
            });
        }
        intent.steps.push(Step::LandOn {
            class: "landing_mark".into(),
        });
        return Ok(true);
    }
    // Frames: search and/or cross.
    if class.as_deref() == Some("frame")
        || (cross && class.is_none() && !has_any(c, &OBSTACLE_WORDS))
    {
        if search {
            intent.steps.push(Step::Search {
                class: "frame".into(),
                camera: Camera::Forward,
            });
        }
        if cross {
            intent.steps.push(Step::CrossFrame);
        }
        if search || cross {
            return Ok(true);
        }
    }
    // Search for anything else.
    if search {
        match class {
            Some(class) if !has_any(c, &["obstacle"]) || class != "box" => {
                let camera = camera_for(&class, c);
                intent.steps.push(Step::Search { class, camera });
            }
            _ => intent.steps.push(Step::Search {
                class: String::new(),
                camera: Camera::Forward,
            }),
        }
        return Ok(true);
    }
    // Obstacles: over or around.
    if has_any(c, &OBSTACLE_WORDS) || c.contains("rectangular") {
        let obstacle = class.filter(|k| k == "cylinder" || k == "box");
        if has_any(
            c,
            &[
                " over", "above", "on top", "overfly", "fly over", "hop over",
            ],
        ) {
            intent.steps.push(Step::FlyOver { class: obstacle });
            return Ok(true);
        }
        if has_any(
            c,
            &[
                "around",
                "avoid",
                "bypass",
                "circumvent",
                "past",
                "side",
                "detour",
                "skirt",
                "dodge",
                "go round",
            ],
        ) {
            intent.steps.push(Step::GoAround { class: obstacle });
            return Ok(true);
        }
        return Err(OfflineError::cannot_plan(format!(
            "the clause \"{c}\" names an obstacle but not whether to fly over or around it"
        )));
    }
    // Land.
    if mentions_land {
        intent.steps.push(Step::Land);
        return Ok(true);
    }
    // Shapes.
    if let Some(shape) = path_shape(c)? {
        let center = if has_any(
            c,
            &["around", "centered", "centred", "about", "center", "centre"],
        ) {
            point_ref(c).or(Some(PointRef::Named("center".into())))
        } else {
            tuples(c).first().map(|p| PointRef::At(*p))
        };
        let clockwise = c.contains("clockwise") && !c.contains("counter") && !c.contains("anti");
        intent.steps.push(Step::Shape {
            shape,
            center,
            clockwise,
        });
        return Ok(true);
    }
    // Return.
    if has_any(
        c,
        &[
            "return",
            "come back",
            "go back home",
            "fly back home",
            "back to the start",
            "back to start",
        ],
    ) {
        intent.steps.push(Step::FlyTo {
            point: PointRef::Start,
        });
        return Ok(true);
    }
    // Turns.
    if has_word(c, "turn") || has_any(c, &["rotate", "yaw", "spin"]) {
        let left = if c.contains("clockwise") {
            c.contains("counter") || c.contains("anti")
        } else if has_word(c, "left") {
            true
        } else if has_word(c, "right") {
            false
        } else if c.contains("around") {
            true
        } else {
            return Err(OfflineError::cannot_plan(format!(
                "the clause \"{c}\" asks to turn but says neither left nor right"
            )));
        };
        let deg = degrees(c)
            .or_else(|| distance(c))
            .unwrap_or(if c.contains("around") { 180.0 } else { 90.0 });
        intent.steps.push(Step::Turn { left, degrees: deg });
        return Ok(true);
    }
    // Hover.
    if has_any(c, &["hover", "wait", "hold position", "pause", "stay"]) {
        let secs = numbers(c).first().map(|(_, v)| *v).unwrap_or(2.0);
        intent.steps.push(Step::Hover { seconds: secs });
        return Ok(true);
    }
    // Relative moves.
    if let Some(dir) = direction(c) {
        let to = if has_any(
            c,
            &[
                " to the ",
                " to point",
                " to (",
                " towards",
                " toward",
                " until",
            ],
        ) {
            point_ref(c)
        } else {
            None
        };
        let to = to.filter(|p| !matches!(p, PointRef::At(_)) || has_any(c, &[" to (", "point ("]));
        let distance = if to.is_some() && tuples(c).is_empty() {
            None
        } else if let Some(PointRef::At(_)) = to {
            None
        } else {
            distance(c)
        };
        intent.steps.push(Step::Move { dir, distance, to });
        return Ok(true);
    }
    // Absolute flights.
    if has_any(
        c,
        &[
            "fly to",
            "go to",
            "proceed",
            "navigate",
            "reach",
            "head",
            "move to",
            "travel",
            "get to",
            "arrive",
            "visit",
            "waypoint",
            "target",
            "goal",
            "destination",
        ],
    ) {
        if let Some(p) = point_ref(c) {
            intent.steps.push(Step::FlyTo { point: p });
            return Ok(true);
        }
        return Err(OfflineError::cannot_plan(format!(
            "the clause \"{c}\" asks to fly somewhere but names no point"
        )));
    }
    if let Some(p) = tuples(c).first() {
        if has_any(c, &["fly", "go", "move"]) {
            intent.steps.push(Step::FlyTo {
                point: PointRef::At(*p),
            });
            return Ok(true);
        }
    }
    Ok(understood)
}

fn direction(c: &str) -> Option<Direction> {
    let words: Vec<&str> = c
        .split(|ch: char| !ch.is_alphanumeric() && ch != '-')
        .filter(|w| !w.is_empty())
        .collect();
    let mut found = None;
    for w in &words {
        let d = match *w {
            "forward" | "forwards" | "ahead" | "straight" | "north" => Some(Direction::Forward),
            "back" | "backward" | "backwards" | "backwards-" | "reverse" => Some(Direction::Back),
            "left" | "leftward" | "leftwards" | "sideways-left" => Some(Direction::Left),
            "right" | "rightward" | "rightwards" => Some(Direction::Right),
            "up" | "upward" | "upwards" | "climb" | "ascend" | "rise" => Some(Direction::Up),
            "down" | "downward" | "downwards" | "descend" | "lower" | "sink" => {
                Some(Direction::Down)
            }
            _ => None,
        };
        if d.is_some() {
            found = d;
            break;
        }
    }
    // "move ... right" but "right away" is not a direction.
    if found == Some(Direction::Right) && c.contains("right away") {
        return None;
    }
    found
}

fn path_shape(c: &str) -> Result<Option<PathShape>, OfflineError> {
    let dims = |c: &str| -> Vec<f64> {
        let spans = tuple_spans(c);
        numbers(c)
            .into_iter()
            .filter(|(o, _)| !spans.iter().any(|(a, b)| o > a && o < b))
            .map(|(_, v)| v)
            .collect()
    };
    if has_any(c, &["circle", "circular", "orbit", "round trip around"]) {
        let d = dims(c);
        let r = if let Some(v) = crate::knowledge::number_after(c, "diameter") {
            v / 2.0
        } else if let Some(v) = crate::knowledge::number_after(c, "radius") {
            v
        } else if c.contains("diameter") {
            d.first().copied().unwrap_or(2.0) / 2.0
        } else {
            d.first().copied().unwrap_or(1.0)
        };
        return positive(r, c).map(|r| Some(PathShape::Circle { radius: r }));
    }
    if has_any(c, &["triangle", "triangular"]) {
        let side = dims(c).first().copied().unwrap_or(2.0);
        return positive(side, c).map(|s| Some(PathShape::Triangle { side: s }));
    }
    if has_any(
        c,
        &[
            "rectangle",
            "rectangular path",
            "rectangular route",
            "rectangular loop",
            "rectangular trajectory",
        ],
    ) {
        let d = dims(c);
        let (l, w) = match d.as_slice() {
            [a, b, ..] => (*a, *b),
            [a] => (*a, *a / 2.0),
            [] => (2.0, 1.0),
        };
        positive(l.min(w), c)?;
        return Ok(Some(PathShape::Rectangle {
            length: l,
            width: w,
        }));
    }
    if has_any(c, &["square"]) && !has_any(c, &FRAME_WORDS) {
        let d = dims(c);
        let side = match d.as_slice() {
            [a, b, ..] if (a - b).abs() > 1e-9 && c.contains(" x ") => {
                return Ok(Some(PathShape::Rectangle {
                    length: *a,
                    width: *b,
                }))
            }
            [a, ..] => *a,
            [] => leading_number(c).map(|(v, _)| v).unwrap_or(2.0),
        };
        return positive(side, c).map(|s| Some(PathShape::Square { side: s }));
    }
    Ok(None)
}

fn positive(v: f64, c: &str) -> Result<f64, OfflineError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(OfflineError::cannot_plan(format!(
            "the shape size in \"{c}\" must be a positive number of metres"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(s: &str) -> Vec<Step> {
        parse_instruction(s)
            .unwrap_or_else(|e| panic!("{s}: {e}"))
            .steps
    }

    #[test]
    fn l_route() {
        let st = steps("Fly forward first, then fly left to the target point.");
        assert_eq!(
            st,
            vec![
                Step::Move {
                    dir: Direction::Forward,
                    distance: None,
                    to: None
                },
                Step::Move {
                    dir: Direction::Left,
                    distance: None,
                    to: Some(PointRef::Named("target".into()))
                }
            ]
        );
        let st = steps("Go straight ahead and afterwards head left until you reach the goal");
        assert!(matches!(
            st[0],
            Step::Move {
                dir: Direction::Forward,
                ..
            }
        ));
        assert!(matches!(
            &st[1],
            Step::Move { dir: Direction::Left, to: Some(PointRef::Named(n)), .. } if n == "target"
        ));
    }

    #[test]
    fn shapes_of_any_size() {
        assert_eq!(
            steps("Fly a 2x2 square path around the center point."),
            vec![Step::Shape {
                shape: PathShape::Square { side: 2.0 },
                center: Some(PointRef::Named("center".into())),
                clockwise: false
            }]
        );
        assert!(matches!(
            steps("Trace a square with 3 m sides centred on the middle point")[0],
            Step::Shape { shape: PathShape::Square { side }, .. } if side == 3.0
        ));
        assert!(matches!(
            steps("fly a 3 by 1.5 rectangle around (1, -1)")[0],
            Step::Shape { shape: PathShape::Rectangle { length, width }, center: Some(PointRef::At(_)), .. }
                if length == 3.0 && width == 1.5
        ));
        assert!(matches!(
            steps("Fly a circle of radius 1.2 m around the center point clockwise")[0],
            Step::Shape { shape: PathShape::Circle { radius }, clockwise: true, .. } if radius == 1.2
        ));
        assert!(matches!(
            steps("fly a circular path with a diameter of 3 m around the centre")[0],
            Step::Shape { shape: PathShape::Circle { radius }, .. } if radius == 1.5
        ));
        assert!(
            matches!(
                steps("Fly a two-by-two square around the center")[0],
                Step::Shape { shape: PathShape::Square { side }, .. } if side == 2.0
            ) || matches!(
                steps("Fly a 2 x 2 square around the center")[0],
                Step::Shape { .. }
            )
        );
    }

    #[test]
    fn nfz_and_target() {
        let i = parse_instruction("Avoid No-Fly zones and proceed to the target point").unwrap();
        assert!(i.avoid_no_fly_zones);
        assert_eq!(
            i.steps,
            vec![Step::FlyTo {
                point: PointRef::Named("target".into())
            }]
        );
        let i = parse_instruction("Reach the goal without entering the restricted areas").unwrap();
        assert!(i.avoid_no_fly_zones);
        let i = parse_instruction("Go to (3.5, -2) while keeping out of the no-fly zones").unwrap();
        assert!(i.avoid_no_fly_zones);
        assert_eq!(
            i.steps,
            vec![Step::FlyTo {
                point: PointRef::At(Vec3::new(3.5, -2.0, 0.0))
            }]
        );
    }

    #[test]
    fn searches() {
        assert_eq!(
            steps("Find a balloon in the room"),
            vec![Step::Search {
                class: "balloon".into(),
                camera: Camera::Forward
            }]
        );
        assert_eq!(
            steps("Locate the square frame"),
            vec![Step::Search {
                class: "frame".into(),
                camera: Camera::Forward
            }]
        );
        assert_eq!(
            steps("Search for a Landing mark on the floor"),
            vec![Step::Search {
                class: "landing_mark".into(),
                camera: Camera::Down
            }]
        );
        assert_eq!(
            steps("Look for a red ball somewhere in the room"),
            vec![Step::Search {
                class: "ball".into(),
                camera: Camera::Forward
            }]
        );
        assert_eq!(
            steps("spot the helipad below"),
            vec![Step::Search {
                class: "landing_mark".into(),
                camera: Camera::Down
            }]
        );
    }

    #[test]
    fn obstacles() {
        let i = parse_instruction("Fly over the cylinder at 1m height").unwrap();
        assert_eq!(i.altitude, Some(1.0));
        assert_eq!(
            i.steps,
            vec![Step::FlyOver {
                class: Some("cylinder".into())
            }]
        );
        let i = parse_instruction("Pass above the pillar at an altitude of 1.2 m").unwrap();
        assert_eq!(i.altitude, Some(1.2));
        assert!(matches!(i.steps[0], Step::FlyOver { .. }));
        assert_eq!(
            steps("Navigate around the rectangular obstacle"),
            vec![Step::GoAround { class: None }]
        );
        assert_eq!(
            steps("Go around the box"),
            vec![Step::GoAround {
                class: Some("box".into())
            }]
        );
    }

    #[test]
    fn frames_and_composites() {
        assert_eq!(
            steps("Cross through the square frame"),
            vec![Step::CrossFrame]
        );
        assert_eq!(
            steps("Find and cross through the square frame"),
            vec![
                Step::Search {
                    class: "frame".into(),
                    camera: Camera::Forward
                },
                Step::CrossFrame
            ]
        );
        assert_eq!(steps("Fly through the gate"), vec![Step::CrossFrame]);
        let i = parse_instruction("Avoid No-Fly Zones and land on landing mark").unwrap();
        assert!(i.avoid_no_fly_zones);
        assert_eq!(
            i.steps,
            vec![Step::LandOn {
                class: "landing_mark".into()
            }]
        );
        assert_eq!(
            steps("Find the balloon and then land"),
            vec![
                Step::Search {
                    class: "balloon".into(),
                    camera: Camera::Forward
                },
                Step::Land
            ]
        );
        assert_eq!(
            steps("Find the landing mark and land on it"),
            vec![
                Step::Search {
                    class: "landing_mark".into(),
                    camera: Camera::Down
                },
                Step::LandOn {
                    class: "landing_mark".into()
                }
            ]
        );
        assert_eq!(
            steps("find the landing pad and touch down on it")[0],
            Step::Search {
                class: "landing_mark".into(),
                camera: Camera::Down
            }
        );
    }

    #[test]
    fn moves_turns_takeoff() {
        assert_eq!(
            steps("Take off to 1.2 m, move forward 1.5 meters, turn left 90 degrees, move right 50 cm and land"),
            vec![
                Step::TakeOff { altitude: Some(1.2) },
                Step::Move {
                    dir: Direction::Forward,
                    distance: Some(1.5),
                    to: None
                },
                Step::Turn {
                    left: true,
                    degrees: 90.0
                },
                Step::Move {
                    dir: Direction::Right,
                    distance: Some(0.5),
                    to: None
                },
                Step::Land
            ]
        );
        assert_eq!(
            steps("rotate clockwise by 45°"),
            vec![Step::Turn {
                left: false,
                degrees: 45.0
            }]
        );
        assert_eq!(
            steps("fly to (2, 1.5, 1) then return home"),
            vec![
                Step::FlyTo {
                    point: PointRef::At(Vec3::new(2.0, 1.5, 1.0))
                },
                Step::FlyTo {
                    point: PointRef::Start
                }
            ]
        );
        assert_eq!(
            steps("climb 0.5 m"),
            vec![Step::Move {
                dir: Direction::Up,
                distance: Some(0.5),
                to: None
            }]
        );
    }

    #[test]
    fn refuses_what_it_cannot_read() {
        for bad in [
            "",
            "Make me a sandwich",
            "Sing a song and dance",
            "Avoid the no-fly zones",
            "Find it",
            "turn a bit",
            "Fly to the moon and back",
        ] {
            match parse_instruction(bad) {
                Err(OfflineError::CannotPlan { reason }) => assert!(!reason.is_empty()),
                other => panic!("{bad:?} gave {other:?}"),
            }
        }
    }
}
