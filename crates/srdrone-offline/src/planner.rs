//! The tree builder: [`MissionIntent`] + [`SceneKnowledge`] + the profile's
//! [`Manifest`] → a BehaviorTree.CPP v4 tree with a comment on every step.
//!
//! Only nodes the manifest declares are used; ports are found by name where
//! the reference node library fixes it (`takeoff_target`, `coordinates`,
//! `MoveForward_distance`, `turn_attitude`, `yaw`, `classtype`) and by type
//! otherwise (a detector's `Position3D` output is bound to
//! `{<class>_position}`, e.g. `{frame_position}`; a required input is bound to
//! an earlier output of the same type). A mission that needs a node the
//! profile lacks gives [`OfflineError::CannotPlan`] naming it.

use std::collections::BTreeMap;

use srdrone_bt::document::XmlNode;
use srdrone_bt::manifest::{Manifest, NodeModel, PortDirection};
use srdrone_msg::geometry::{wrap_180, Vec3};
use srdrone_msg::scene::Shape;

use crate::error::OfflineError;
use crate::geometry::{box_footprint, circle_footprint, shortest_safe_path, P2};
use crate::intent::{
    parse_instruction, Camera, Direction, MissionIntent, PathShape, PointRef, Step,
};
use crate::knowledge::{f, SceneKnowledge};
use crate::xml::{node, parent, with_comment, write_document};

/// Tunable planning parameters (all have sensible defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Cruise altitude when the instruction states none, m.
    pub cruise_altitude: f64,
    /// Clearance kept from no-fly zones (drone radius + safety), m.
    pub nfz_margin: f64,
    /// Clearance kept from obstacles, m.
    pub obstacle_margin: f64,
    /// Yaw step of a scan sweep, degrees.
    pub sweep_step_deg: f64,
    /// Spacing of a down-camera lawn-mower grid, m.
    pub down_grid_spacing: f64,
    /// Altitude of a down-camera search, m.
    pub down_search_altitude: f64,
    /// Distance flown past a frame's plane to cross it, m.
    pub cross_distance: f64,
    /// A settle pause before every detection, ms (`None`: no pause).
    pub settle_ms: Option<u64>,
    /// Wall margin for search waypoints, m.
    pub wall_margin: f64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            cruise_altitude: 1.5,
            nfz_margin: 0.45,
            obstacle_margin: 0.45,
            sweep_step_deg: 45.0,
            down_grid_spacing: 1.5,
            down_search_altitude: 1.5,
            cross_distance: 1.0,
            settle_ms: None,
            wall_margin: 0.8,
        }
    }
}

/// A planned tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The v4 XML document.
    pub xml: String,
    /// The root node (a `Sequence`).
    pub root: XmlNode,
    /// One line per step: what the plan does and why.
    pub rationale: String,
    /// The parsed mission.
    pub intent: MissionIntent,
}

/// Plans `instruction` in the scene described by `knowledge` with the nodes
/// of `manifest`.
pub fn plan(
    instruction: &str,
    knowledge: &SceneKnowledge,
    manifest: &Manifest,
    options: &PlanOptions,
) -> Result<Plan, OfflineError> {
    let intent = parse_instruction(instruction)?;
    let mut b = Builder::new(manifest, knowledge, options, &intent);
    b.beyond_hint = knowledge.hints.iter().any(|h| h == "beyond_zone");
    b.build()?;
    let root = parent("Sequence", &[], b.children);
    Ok(Plan {
        xml: write_document(&root),
        root,
        rationale: b.notes.join("\n"),
        intent,
    })
}

/// Engine built-ins assumed present when a manifest lists none.
const BUILTINS: [&str; 14] = [
    "Sequence",
    "Fallback",
    "ReactiveSequence",
    "ReactiveFallback",
    "RetryUntilSuccessful",
    "Repeat",
    "ForceFailure",
    "ForceSuccess",
    "Inverter",
    "AlwaysFailure",
    "AlwaysSuccess",
    "Sleep",
    "Delay",
    "Script",
];

/// True when `id` may be used with `manifest`.
pub fn usable(manifest: &Manifest, id: &str) -> bool {
    manifest.node(id).is_some()
        || (!manifest.nodes.iter().any(|n| n.builtin) && BUILTINS.contains(&id))
}

/// The blackboard key a detector's position of `class` is written to.
pub fn position_key(class: &str) -> String {
    format!("{class}_position")
}

/// Where a found object is known.
#[derive(Debug, Clone, PartialEq)]
enum Known {
    /// In a blackboard key (found at run time).
    Key(String),
}

pub(crate) struct Builder<'a> {
    m: &'a Manifest,
    k: &'a SceneKnowledge,
    o: &'a PlanOptions,
    intent: &'a MissionIntent,
    pub(crate) pos: Vec3,
    yaw: f64,
    /// False after a sweep: the heading is not known at plan time.
    yaw_known: bool,
    /// False after a search with waypoints: the position is not known.
    pos_known: bool,
    airborne: bool,
    alt: f64,
    pub(crate) children: Vec<XmlNode>,
    pub(crate) notes: Vec<String>,
    known: BTreeMap<String, Known>,
    /// Outputs produced so far: type name → blackboard key.
    outputs: BTreeMap<String, String>,
    step_no: usize,
    /// The briefing says the object lies beyond the zones.
    pub(crate) beyond_hint: bool,
}

impl<'a> Builder<'a> {
    pub(crate) fn new(
        m: &'a Manifest,
        k: &'a SceneKnowledge,
        o: &'a PlanOptions,
        intent: &'a MissionIntent,
    ) -> Self {
        let alt = intent
            .altitude
            .unwrap_or(o.cruise_altitude)
            .clamp(0.4, (k.room.max.z - 0.4).max(0.5));
        Builder {
            m,
            k,
            o,
            intent,
            pos: k.start.position,
            yaw: k.start.yaw_deg,
            yaw_known: true,
            pos_known: true,
            airborne: false,
            alt,
            children: Vec::new(),
            notes: Vec::new(),
            known: BTreeMap::new(),
            outputs: BTreeMap::new(),
            step_no: 0,
            beyond_hint: false,
        }
    }

    fn model(&self, id: &str, why: &str) -> Result<&'a NodeModel, OfflineError> {
        self.m.node(id).ok_or_else(|| {
            OfflineError::cannot_plan(format!("the profile has no {id} node, needed to {why}"))
        })
    }

    fn usable(&self, id: &str) -> bool {
        usable(self.m, id)
    }

    fn need(&self, id: &str, why: &str) -> Result<(), OfflineError> {
        if self.usable(id) {
            Ok(())
        } else {
            Err(OfflineError::cannot_plan(format!(
                "the profile has no {id} node, needed to {why}"
            )))
        }
    }

    /// Appends a step with its comment.
    fn push(&mut self, n: XmlNode, comment: String) {
        self.step_no += 1;
        self.notes.push(format!("{}. {comment}", self.step_no));
        self.children.push(with_comment(n, comment));
    }

    pub(crate) fn build(&mut self) -> Result<(), OfflineError> {
        let steps = self.intent.steps.clone();
        let needs_air = steps
            .iter()
            .any(|s| !matches!(s, Step::TakeOff { .. } | Step::Land));
        if needs_air && !matches!(steps.first(), Some(Step::TakeOff { .. })) {
            let alt = self.takeoff_altitude(&steps);
            self.takeoff(alt)?;
        }
        let mut i = 0;
        while i < steps.len() {
            // A run of distance-less moves closed by a move "to" a point.
            if let Step::Move { distance: None, .. } = &steps[i] {
                let mut j = i;
                while j < steps.len() {
                    match &steps[j] {
                        Step::Move {
                            distance: None,
                            to: None,
                            ..
                        } => j += 1,
                        Step::Move {
                            distance: None,
                            to: Some(_),
                            ..
                        } => break,
                        _ => {
                            j = steps.len();
                        }
                    }
                }
                if j < steps.len() {
                    self.resolved_moves(&steps[i..=j])?;
                    i = j + 1;
                    continue;
                }
                return Err(OfflineError::cannot_plan(
                    "a move has no distance and no point it should end at",
                ));
            }
            self.step(&steps[i], steps.get(i + 1))?;
            i += 1;
        }
        if self.airborne {
            self.land()?;
        }
        Ok(())
    }

    fn takeoff_altitude(&self, steps: &[Step]) -> f64 {
        let first_search_down = steps.iter().any(|s| {
            matches!(
                s,
                Step::Search {
                    camera: Camera::Down,
                    ..
                } | Step::LandOn { .. }
            )
        });
        if self.intent.altitude.is_none() && first_search_down {
            self.o.down_search_altitude
        } else {
            self.alt
        }
    }

    fn step(&mut self, s: &Step, next: Option<&Step>) -> Result<(), OfflineError> {
        match s {
            Step::TakeOff { altitude } => {
                if self.airborne {
                    return Ok(());
                }
                let alt = altitude.unwrap_or(self.alt);
                self.alt = alt;
                self.takeoff(alt)
            }
            Step::Land => self.land(),
            Step::Move {
                dir,
                distance: Some(d),
                ..
            } => self.move_rel(*dir, *d),
            Step::Move { .. } => Ok(()),
            Step::Turn { left, degrees } => self.turn(*left, *degrees),
            Step::FlyTo { point } => {
                let p = self.resolve(point)?;
                let z = if point_has_z(point) { p.z } else { self.alt };
                let target = Vec3::new(p.x, p.y, z);
                self.fly_path(target, &format!("Fly to {}", pt(target)))
            }
            Step::Shape {
                shape,
                center,
                clockwise,
            } => self.shape(*shape, center.as_ref(), *clockwise),
            Step::Search { class, camera } => {
                let continuation = matches!(next, Some(Step::LandOn { .. }))
                    && self.avoiding()
                    && *camera == Camera::Down;
                self.search(class, *camera, continuation)
            }
            Step::CrossFrame => self.cross_frame(),
            Step::FlyOver { class } => self.fly_over(class.as_deref()),
            Step::GoAround { class } => self.go_around(class.as_deref()),
            Step::LandOn { class } => self.land_on(class),
            Step::Hover { seconds } => {
                self.need("Sleep", "hover")?;
                let ms = (seconds * 1000.0).round().max(0.0) as u64;
                self.push(
                    node("Sleep", &[("msec", ms.to_string())]),
                    format!("Hover for {} s", f(*seconds)),
                );
                Ok(())
            }
        }
    }

    fn resolve(&self, p: &PointRef) -> Result<Vec3, OfflineError> {
        match p {
            PointRef::At(v) => Ok(*v),
            PointRef::Start => Ok(self.k.start.position),
            PointRef::Named(name) => self.k.point(name).ok_or_else(|| {
                OfflineError::cannot_plan(format!(
                    "the instruction names the {name} point but the briefing gives no coordinates for it"
                ))
            }),
        }
    }

    fn avoiding(&self) -> bool {
        self.intent.avoid_no_fly_zones && !self.k.no_fly_zones().is_empty()
    }

    fn zones(&self) -> Vec<Vec<P2>> {
        if !self.intent.avoid_no_fly_zones {
            return Vec::new();
        }
        self.k
            .no_fly_zones()
            .iter()
            .map(|(_, p)| p.to_vec())
            .collect()
    }

    fn bounds(&self) -> Option<[P2; 2]> {
        let r = &self.k.room;
        let m = 0.3;
        Some([[r.min.x + m, r.min.y + m], [r.max.x - m, r.max.y - m]])
    }

    fn takeoff(&mut self, alt: f64) -> Result<(), OfflineError> {
        let m = self.model("TakeOff", "take off")?;
        let port = m
            .port("takeoff_target")
            .map(|p| p.name.clone())
            .or_else(|| first_input(m))
            .unwrap_or_else(|| "takeoff_target".into());
        let target = Vec3::new(self.pos.x, self.pos.y, alt);
        self.push(
            node("TakeOff", &[(port.as_str(), coord(target))]),
            format!("Take off to {} m above the start point", f(alt)),
        );
        self.pos = target;
        self.alt = alt;
        self.airborne = true;
        Ok(())
    }

    fn land(&mut self) -> Result<(), OfflineError> {
        if !self.airborne {
            return Ok(());
        }
        self.model("Land", "land")?;
        self.push(node("Land", &[]), "Land".into());
        self.airborne = false;
        Ok(())
    }

    /// A FlyToCoordinates node (no comment, no state update).
    fn fly_node(&self, p: Vec3) -> Result<XmlNode, OfflineError> {
        let m = self.model("FlyToCoordinates", "fly to a point")?;
        let port = m
            .port("coordinates")
            .map(|p| p.name.clone())
            .or_else(|| first_input(m))
            .unwrap_or_else(|| "coordinates".into());
        Ok(node("FlyToCoordinates", &[(port.as_str(), coord(p))]))
    }

    /// FlyToCoordinates legs from `from` to `to`, with detours around the
    /// no-fly zones when the mission avoids them.
    fn legs(&self, from: Vec3, to: Vec3) -> Result<Vec<Vec3>, OfflineError> {
        let zones = self.zones();
        if zones.is_empty() {
            return Ok(vec![to]);
        }
        let path = shortest_safe_path(
            [from.x, from.y],
            [to.x, to.y],
            &zones,
            self.o.nfz_margin,
            self.bounds(),
        )
        .ok_or_else(|| {
            OfflineError::cannot_plan(format!(
                "no safe path from {} to {} outside the no-fly zones",
                pt(from),
                pt(to)
            ))
        })?;
        let n = path.len();
        Ok(path
            .into_iter()
            .enumerate()
            .map(|(i, p)| {
                Vec3::new(
                    p[0],
                    p[1],
                    if i + 1 == n {
                        to.z
                    } else {
                        self.alt.max(to.z.min(self.alt))
                    },
                )
            })
            .collect())
    }

    /// Flies to `to` (via detours when needed), one commented step per leg.
    fn fly_path(&mut self, to: Vec3, comment: &str) -> Result<(), OfflineError> {
        let legs = self.legs(self.pos, to)?;
        let n = legs.len();
        for (i, p) in legs.into_iter().enumerate() {
            let c = if i + 1 == n {
                comment.to_string()
            } else {
                format!(
                    "Detour corner {} of the shortest path around the no-fly zones: {}",
                    i + 1,
                    pt(p)
                )
            };
            let nd = self.fly_node(p)?;
            self.push(nd, c);
            self.pos = p;
        }
        Ok(())
    }

    fn move_rel(&mut self, dir: Direction, d: f64) -> Result<(), OfflineError> {
        let id = match dir {
            Direction::Forward => "MoveForward",
            Direction::Back => "MoveBack",
            Direction::Left => "MoveLeft",
            Direction::Right => "MoveRight",
            Direction::Up => "MoveUp",
            Direction::Down => "MoveDown",
        };
        let world = dir
            .body_unit()
            .scale(d)
            .body_to_world(self.yaw.to_radians());
        let target = self.pos + world;
        if !self.k.room.contains(target) {
            return Err(OfflineError::cannot_plan(format!(
                "moving {} {} m would leave the room (to {})",
                dir.word(),
                f(d),
                pt(target)
            )));
        }
        if let Some(m) = self
            .m
            .node(id)
            .filter(|_| self.yaw_known || matches!(dir, Direction::Up | Direction::Down))
        {
            let port = m
                .port(&format!("{id}_distance"))
                .map(|p| p.name.clone())
                .or_else(|| first_input(m))
                .unwrap_or_else(|| format!("{id}_distance"));
            self.push(
                node(id, &[(port.as_str(), f(d))]),
                format!("Move {} {} m (to about {})", dir.word(), f(d), pt(target)),
            );
            self.pos = target;
            if matches!(dir, Direction::Up | Direction::Down) {
                self.alt = target.z;
            }
            Ok(())
        } else {
            self.fly_path(
                target,
                &format!("Move {} {} m to {}", dir.word(), f(d), pt(target)),
            )
        }
    }

    /// A run of moves without distances that ends at a point: each move
    /// takes the component of the remaining displacement along its axis.
    fn resolved_moves(&mut self, run: &[Step]) -> Result<(), OfflineError> {
        let Some(Step::Move { to: Some(to), .. }) = run.last() else {
            return Ok(());
        };
        let goal = self.resolve(to)?;
        let goal = Vec3::new(goal.x, goal.y, if goal.z > 0.0 { goal.z } else { self.alt });
        let mut cur = self.pos;
        for (i, s) in run.iter().enumerate() {
            let Step::Move { dir, .. } = s else { continue };
            let unit = dir.body_unit().body_to_world(self.yaw.to_radians());
            let comp = (goal - cur).dot(unit);
            let next = if i + 1 == run.len() {
                goal
            } else {
                cur + unit.scale(comp)
            };
            if comp < -0.05 {
                self.notes.push(format!(
                    "note: moving {} reaches {} only by going backwards ({} m)",
                    dir.word(),
                    pt(goal),
                    f(comp)
                ));
            }
            let nd = self.fly_node(next)?;
            self.push(
                nd,
                format!("Fly {} {} m to {}", dir.word(), f(comp.abs()), pt(next)),
            );
            cur = next;
        }
        self.pos = cur;
        Ok(())
    }

    fn turn(&mut self, left: bool, deg: f64) -> Result<(), OfflineError> {
        let id = if left { "TurnLeft" } else { "TurnRight" };
        if let Some(m) = self.m.node(id) {
            let port = m
                .port("turn_attitude")
                .map(|p| p.name.clone())
                .or_else(|| first_input(m))
                .unwrap_or_else(|| "turn_attitude".into());
            self.push(
                node(id, &[(port.as_str(), f(deg))]),
                format!(
                    "Turn {} {} degrees",
                    if left { "left" } else { "right" },
                    f(deg)
                ),
            );
        } else {
            let target = wrap_180(self.yaw + if left { deg } else { -deg });
            self.set_yaw(target)?;
            return Ok(());
        }
        self.yaw = wrap_180(self.yaw + if left { deg } else { -deg });
        Ok(())
    }

    fn set_yaw(&mut self, yaw: f64) -> Result<(), OfflineError> {
        let m = self.model("SetYawAngle", "turn to a heading")?;
        let port = m
            .port("yaw")
            .map(|p| p.name.clone())
            .or_else(|| first_input(m))
            .unwrap_or_else(|| "yaw".into());
        let yaw = wrap_180(yaw);
        self.push(
            node("SetYawAngle", &[(port.as_str(), f(yaw.round()))]),
            format!("Face heading {} degrees", f(yaw.round())),
        );
        self.yaw = yaw.round();
        self.yaw_known = true;
        Ok(())
    }

    fn shape(
        &mut self,
        shape: PathShape,
        center: Option<&PointRef>,
        clockwise: bool,
    ) -> Result<(), OfflineError> {
        let c = match center {
            Some(p) => {
                let v = self.resolve(p)?;
                Some([v.x, v.y])
            }
            None => None,
        };
        // Corners counter-clockwise around the centre, as offsets.
        let offsets: Vec<P2> = match shape {
            PathShape::Square { side } => rect(side, side),
            PathShape::Rectangle { length, width } => rect(length, width),
            PathShape::Circle { radius } => {
                let n = ((std::f64::consts::TAU * radius / 0.6).ceil() as usize).clamp(8, 24);
                (0..n)
                    .map(|k| {
                        let a = std::f64::consts::PI + k as f64 * std::f64::consts::TAU / n as f64;
                        [radius * a.cos(), radius * a.sin()]
                    })
                    .collect()
            }
            PathShape::Triangle { side } => {
                let r = side / 3f64.sqrt();
                (0..3)
                    .map(|k| {
                        let a = std::f64::consts::PI + k as f64 * std::f64::consts::TAU / 3.0;
                        [r * a.cos(), r * a.sin()]
                    })
                    .collect()
            }
        };
        let mut offsets = offsets;
        if clockwise {
            offsets.reverse();
        }
        let (cx, cy) = match c {
            Some(c) => (c[0], c[1]),
            // No centre: the shape's first corner is the current position.
            None => (self.pos.x - offsets[0][0], self.pos.y - offsets[0][1]),
        };
        let pts: Vec<Vec3> = offsets
            .iter()
            .map(|o| Vec3::new(cx + o[0], cy + o[1], self.alt))
            .collect();
        for p in &pts {
            if !self.k.room.contains(*p) {
                return Err(OfflineError::cannot_plan(format!(
                    "the shape's corner {} lies outside the room",
                    pt(*p)
                )));
            }
        }
        // Start at the corner nearest the drone.
        let first = (0..pts.len())
            .min_by(|&a, &b| {
                pts[a]
                    .dist_xy(self.pos)
                    .total_cmp(&pts[b].dist_xy(self.pos))
            })
            .unwrap_or(0);
        let kind = match shape {
            PathShape::Square { side } => format!("{} m square", f(side)),
            PathShape::Rectangle { length, width } => {
                format!("{} x {} m rectangle", f(length), f(width))
            }
            PathShape::Circle { radius } => format!("circle of radius {} m", f(radius)),
            PathShape::Triangle { side } => format!("triangle with {} m sides", f(side)),
        };
        let n = pts.len();
        let label = |k: usize| {
            if matches!(shape, PathShape::Circle { .. }) {
                "point"
            } else {
                "corner"
            }
            .to_string()
                + &format!(" {}", k + 1)
        };
        for k in 0..=n {
            let p = pts[(first + k) % n];
            let c = if k == 0 {
                format!(
                    "Go to the first {} of the {kind} around ({}, {}): {}",
                    label(0),
                    f(cx),
                    f(cy),
                    pt(p)
                )
            } else if k == n {
                format!("Close the {kind}: back to {}", pt(p))
            } else {
                format!("{} of the {kind}: {}", capital(&label(k)), pt(p))
            };
            self.fly_path(p, &c)?;
        }
        Ok(())
    }

    /// The detector node for `class` on `camera`, with its outputs bound;
    /// returns the node and the position key (if it outputs a position).
    fn detector(
        &mut self,
        class: &str,
        camera: Camera,
    ) -> Result<(XmlNode, Option<String>), OfflineError> {
        let candidates: Vec<&str> = match (class, camera) {
            ("frame", Camera::Forward) => vec!["ForwardDetectFrame", "ForwardDetect2D"],
            ("balloon", Camera::Forward) => vec!["ForwardDetectBalloon", "ForwardDetect2D"],
            (_, Camera::Forward) => vec!["ForwardDetect2D"],
            (_, Camera::Down) => vec!["DownDetect2D"],
        };
        let Some(m) = candidates.iter().find_map(|id| self.m.node(id)) else {
            return Err(OfflineError::cannot_plan(format!(
                "the profile has no {} detector for a {} ({} needed)",
                match camera {
                    Camera::Forward => "forward-camera",
                    Camera::Down => "down-camera",
                },
                class.replace('_', " "),
                candidates.join(" or ")
            )));
        };
        let mut n = XmlNode::new(m.id.clone());
        let mut pos_key = None;
        for p in &m.ports {
            match p.direction {
                PortDirection::Input if p.name == "classtype" => {
                    n.set_attr("classtype", class.to_string());
                }
                PortDirection::Output | PortDirection::InOut => {
                    let key = if p.type_name.contains("Position3D") && pos_key.is_none() {
                        let k = position_key(class);
                        pos_key = Some(k.clone());
                        k
                    } else {
                        format!("{class}_{}", snake(&p.name))
                    };
                    n.set_attr(&p.name, format!("{{{key}}}"));
                    self.outputs.insert(p.type_name.clone(), key);
                }
                _ => {}
            }
        }
        if let Some(k) = &pos_key {
            self.known.insert(class.to_string(), Known::Key(k.clone()));
        }
        Ok((n, pos_key))
    }

    fn with_settle(&self, d: XmlNode) -> XmlNode {
        match self.o.settle_ms {
            Some(ms) if self.usable("Sleep") => parent(
                "Sequence",
                &[],
                vec![node("Sleep", &[("msec", ms.to_string())]), d],
            ),
            _ => d,
        }
    }

    /// A yaw sweep: retry { detect, else turn one step and fail }.
    fn sweep(&self, d: XmlNode) -> Result<XmlNode, OfflineError> {
        let step = self.o.sweep_step_deg.clamp(10.0, 180.0);
        let attempts = (360.0 / step).ceil() as u32 + 1;
        let turn = if self.usable("TurnLeft") {
            let m = self.model("TurnLeft", "sweep")?;
            let port = m
                .port("turn_attitude")
                .map(|p| p.name.clone())
                .or_else(|| first_input(m))
                .unwrap_or_else(|| "turn_attitude".into());
            node("TurnLeft", &[(port.as_str(), f(step))])
        } else {
            return Ok(parent(
                "RetryUntilSuccessful",
                &[("num_attempts", "3".into())],
                vec![d],
            ));
        };
        let fail_turn = if self.usable("ForceFailure") {
            parent("ForceFailure", &[], vec![turn])
        } else if self.usable("AlwaysFailure") {
            parent("Sequence", &[], vec![turn, node("AlwaysFailure", &[])])
        } else {
            return Ok(parent(
                "RetryUntilSuccessful",
                &[("num_attempts", "3".into())],
                vec![d],
            ));
        };
        let d = self.with_settle(d);
        Ok(parent(
            "RetryUntilSuccessful",
            &[("num_attempts", attempts.to_string())],
            vec![parent("Fallback", &[], vec![d, fail_turn])],
        ))
    }

    fn search_points_forward(&self) -> Vec<Vec3> {
        let r = &self.k.room;
        let (x0, x1, y0, y1) = (r.min.x, r.max.x, r.min.y, r.max.y);
        let mut pts = Vec::new();
        for fx in [0.25, 0.75] {
            for fy in [0.25, 0.75] {
                pts.push(Vec3::new(
                    x0 + fx * (x1 - x0),
                    y0 + fy * (y1 - y0),
                    self.alt,
                ));
            }
        }
        self.order_and_filter(pts)
    }

    fn search_points_down(&self) -> Vec<Vec3> {
        let r = &self.k.room;
        let m = self.o.wall_margin;
        let s = self.o.down_grid_spacing.max(0.5);
        let mut pts = Vec::new();
        let nx = ((r.max.x - r.min.x - 2.0 * m) / s).floor() as i32;
        let ny = ((r.max.y - r.min.y - 2.0 * m) / s).floor() as i32;
        for i in 0..=nx.max(0) {
            for j in 0..=ny.max(0) {
                pts.push(Vec3::new(
                    r.min.x + m + i as f64 * s,
                    r.min.y + m + j as f64 * s,
                    self.alt,
                ));
            }
        }
        self.order_and_filter(pts)
    }

    /// Drops points in grown no-fly zones; orders nearest-neighbour from the drone.
    fn order_and_filter(&self, pts: Vec<Vec3>) -> Vec<Vec3> {
        let zones: Vec<Vec<P2>> = self
            .zones()
            .iter()
            .map(|z| crate::geometry::grow(z, self.o.nfz_margin + 0.1))
            .collect();
        let mut left: Vec<Vec3> = pts
            .into_iter()
            .filter(|p| {
                !zones
                    .iter()
                    .any(|z| crate::geometry::inside_convex(z, [p.x, p.y]))
            })
            .filter(|p| p.dist_xy(self.pos) > 0.5)
            .collect();
        // "Beyond the zone": points past the far side of the briefed zones
        // (seen from the drone) come first.
        let beyond = self.k_mentions_beyond();
        let far: Option<(Vec3, f64)> = if beyond {
            let zs = self.k.no_fly_zones();
            let pts: Vec<P2> = zs.iter().flat_map(|(_, p)| p.iter().copied()).collect();
            if pts.is_empty() {
                None
            } else {
                let n = pts.len() as f64;
                let c = Vec3::new(
                    pts.iter().map(|p| p[0]).sum::<f64>() / n,
                    pts.iter().map(|p| p[1]).sum::<f64>() / n,
                    0.0,
                );
                let d = Vec3::new(c.x - self.pos.x, c.y - self.pos.y, 0.0);
                let len = d.norm_xy().max(1e-6);
                let u = d.scale(1.0 / len);
                let reach = pts
                    .iter()
                    .map(|p| (p[0] - self.pos.x) * u.x + (p[1] - self.pos.y) * u.y)
                    .fold(f64::MIN, f64::max);
                Some((u, reach))
            }
        } else {
            None
        };
        let is_far = |p: &Vec3| match far {
            Some((u, reach)) => (p.x - self.pos.x) * u.x + (p.y - self.pos.y) * u.y > reach,
            None => false,
        };
        let start = self.pos;
        let mut out = Vec::new();
        let mut cur = self.pos;
        while !left.is_empty() {
            let any_far = left.iter().any(is_far);
            // Nearest next point, biased to stay close to the start (a
            // spiral rather than a dash to the far wall).
            let cost = |p: &Vec3| {
                p.dist_xy(cur)
                    + 0.6 * p.dist_xy(start)
                    + if any_far && !is_far(p) { 1000.0 } else { 0.0 }
            };
            let (i, _) = left
                .iter()
                .enumerate()
                .min_by(|a, b| cost(a.1).total_cmp(&cost(b.1)))
                .expect("non-empty");
            let p = left.swap_remove(i);
            cur = p;
            out.push(p);
        }
        out
    }

    fn k_mentions_beyond(&self) -> bool {
        self.intent.avoid_no_fly_zones && self.beyond_hint
    }

    /// Legs from `from` to `to` as FlyToCoordinates nodes.
    fn leg_nodes(&self, from: Vec3, to: Vec3) -> Result<Vec<XmlNode>, OfflineError> {
        self.legs(from, to)?
            .into_iter()
            .map(|p| self.fly_node(p))
            .collect()
    }

    fn search(
        &mut self,
        class: &str,
        camera: Camera,
        continuation: bool,
    ) -> Result<(), OfflineError> {
        if !self.airborne {
            let alt = self.alt;
            self.takeoff(alt)?;
        }
        if camera == Camera::Down
            && (self.alt - self.o.down_search_altitude).abs() > 0.05
            && self.intent.altitude.is_none()
        {
            let p = Vec3::new(self.pos.x, self.pos.y, self.o.down_search_altitude);
            self.fly_path(
                p,
                &format!("Climb to {} m for the down-camera search", f(p.z)),
            )?;
            self.alt = p.z;
        }
        let what = class.replace('_', " ");
        let (d, key) = self.detector(class, camera)?;
        let detector_id = d.id.clone();
        let briefed = self
            .k
            .objects_of(class)
            .next()
            .map(|o| o.shape.center())
            .or_else(|| {
                self.k
                    .points
                    .iter()
                    .find(|p| p.name == class)
                    .map(|p| p.position)
            });
        match camera {
            Camera::Forward => {
                if let Some(c) = briefed {
                    // Known roughly where: face it, detect, sweep if needed.
                    let bearing = (c.y - self.pos.y).atan2(c.x - self.pos.x).to_degrees();
                    if self.usable("SetYawAngle") && (wrap_180(bearing - self.yaw)).abs() > 5.0 {
                        self.set_yaw(bearing)?;
                    }
                    let retry = parent(
                        "RetryUntilSuccessful",
                        &[("num_attempts", "3".into())],
                        vec![self.with_settle(d.clone())],
                    );
                    let sweep = self.sweep(d)?;
                    self.push(
                        parent("Fallback", &[], vec![retry, sweep]),
                        format!("Detect the {what} ahead (briefed near {}); if not seen, sweep the heading", pt(c)),
                    );
                    self.yaw_known = false;
                } else {
                    let mut options = vec![self.sweep(d.clone())?];
                    let mut cur = self.pos;
                    for p in self.search_points_forward() {
                        let mut seq = self.leg_nodes(cur, p)?;
                        seq.push(self.sweep(d.clone())?);
                        options.push(parent("Sequence", &[], seq));
                        cur = p;
                    }
                    let n = options.len() - 1;
                    self.push(
                        parent("Fallback", &[], options),
                        format!(
                            "Search for the {what}: a full yaw sweep in {} degree steps here, then the same sweep at {n} waypoints across the room until it is detected",
                            f(self.o.sweep_step_deg)
                        ),
                    );
                    self.yaw_known = false;
                    if n > 0 {
                        self.pos_known = false;
                    }
                }
            }
            Camera::Down => {
                let pts = self.search_points_down();
                let mut options = Vec::new();
                let here = self.with_settle(d.clone());
                let cont: Vec<XmlNode> = if continuation {
                    self.land_on_nodes_from(class, self.pos)?
                } else {
                    Vec::new()
                };
                let mut first = vec![here];
                first.extend(cont.iter().cloned());
                options.push(if first.len() == 1 {
                    first.pop().expect("one")
                } else {
                    parent("Sequence", &[], first)
                });
                let mut cur = self.pos;
                for p in &pts {
                    let mut seq = self.leg_nodes(cur, *p)?;
                    seq.push(self.with_settle(d.clone()));
                    if continuation {
                        seq.extend(self.land_on_nodes_from(class, *p)?);
                    }
                    options.push(parent("Sequence", &[], seq));
                    cur = *p;
                }
                self.push(
                    parent("Fallback", &[], options),
                    format!(
                        "Search for the {what} with the down camera: look here, then fly a lawn-mower grid ({} waypoints, {} m apart, nearest first{}) until it is detected{}",
                        pts.len(),
                        f(self.o.down_grid_spacing),
                        if self.zones().is_empty() { "" } else { ", outside the no-fly zones" },
                        if continuation { ", then land on it from there" } else { "" }
                    ),
                );
                if !pts.is_empty() {
                    self.pos_known = false;
                }
                if continuation {
                    self.airborne = false;
                    self.known
                        .insert(format!("{class}:landed"), Known::Key(String::new()));
                }
            }
        }
        if key.is_none() {
            self.notes.push(format!(
                "note: the {} detector outputs no position, so later steps cannot fly to the {what}",
                detector_id
            ));
        }
        Ok(())
    }

    fn cross_frame(&mut self) -> Result<(), OfflineError> {
        if !self.known.contains_key("frame") {
            // Align in front of a briefed frame first (closer = better detection).
            if let Some(Shape::Frame {
                center, yaw_deg, ..
            }) = self.k.objects_of("frame").next().map(|o| o.shape.clone())
            {
                let n = Vec3::new(yaw_deg.to_radians().cos(), yaw_deg.to_radians().sin(), 0.0);
                // The side of the frame the drone is on.
                let side = if (self.pos - center).dot(n) >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                let approach = center + n.scale(side * 1.2);
                let approach = Vec3::new(approach.x, approach.y, self.alt);
                if approach.dist_xy(self.pos) > 0.3 {
                    self.fly_path(
                        approach,
                        &format!("Align in front of the briefed frame: {}", pt(approach)),
                    )?;
                }
            }
            self.search("frame", Camera::Forward, false)?;
        }
        let key = match self.known.get("frame") {
            Some(Known::Key(k)) => k.clone(),
            None => {
                return Err(OfflineError::cannot_plan(
                    "crossing a frame needs a frame detector with a position output",
                ))
            }
        };
        let m = self.model("FlyToCoordinates", "fly to the frame")?;
        let port = m
            .port("coordinates")
            .map(|p| p.name.clone())
            .or_else(|| first_input(m))
            .unwrap_or_else(|| "coordinates".into());
        // A detector that estimates the opening's normal gives points before
        // and past the opening: line up on the normal and cross head-on.
        let oriented = self
            .m
            .node("ForwardDetectFrame")
            .filter(|d| d.port("FrameApproach").is_some() && d.port("FrameExit").is_some())
            .cloned();
        if let Some(det) = oriented {
            let approach = format!("{{frame_{}}}", snake("FrameApproach"));
            let exit = format!("{{frame_{}}}", snake("FrameExit"));
            self.push(
                node("FlyToCoordinates", &[(port.as_str(), approach.clone())]),
                format!("Line up 1 m before the opening on the frame's normal {approach}"),
            );
            let mut again = XmlNode::new(det.id.clone());
            for p in &det.ports {
                if matches!(p.direction, PortDirection::Output | PortDirection::InOut) {
                    let key = if p.name == "FramePosition" {
                        key.clone()
                    } else {
                        format!("frame_{}", snake(&p.name))
                    };
                    again.set_attr(&p.name, format!("{{{key}}}"));
                }
            }
            if self.usable("ForceSuccess") && self.usable("Sequence") {
                let look = parent(
                    "ForceSuccess",
                    &[],
                    vec![parent(
                        "Sequence",
                        &[],
                        vec![
                            again,
                            node("FlyToCoordinates", &[(port.as_str(), approach.clone())]),
                        ],
                    )],
                );
                self.push(
                    look,
                    "Look again from close by and refine the line-up (optional)".to_string(),
                );
            }
            self.push(
                node("FlyToCoordinates", &[(port.as_str(), exit.clone())]),
                format!("Cross head-on to 1 m past the opening {exit}"),
            );
            self.pos_known = false;
            return Ok(());
        }
        self.push(
            node("FlyToCoordinates", &[(port.as_str(), format!("{{{key}}}"))]),
            format!("Fly to the detected frame centre {{{key}}} (its height sets the altitude)"),
        );
        let d = self.o.cross_distance;
        if self.m.node("MoveForward").is_some() {
            let mm = self.model("MoveForward", "cross the frame")?;
            let p = mm
                .port("MoveForward_distance")
                .map(|p| p.name.clone())
                .or_else(|| first_input(mm))
                .unwrap_or_else(|| "MoveForward_distance".into());
            self.push(
                node("MoveForward", &[(p.as_str(), f(d))]),
                format!("Continue {} m forward through the opening", f(d)),
            );
        } else {
            return Err(OfflineError::cannot_plan(
                "crossing a frame needs MoveForward to continue through it",
            ));
        }
        self.pos_known = false;
        Ok(())
    }

    fn obstacle(&self, class: Option<&str>) -> Result<Shape, OfflineError> {
        let found = match class {
            Some(c) => self.k.objects_of(c).next(),
            None => self
                .k
                .objects
                .iter()
                .find(|o| matches!(o.shape, Shape::Box { .. } | Shape::Cylinder { .. })),
        };
        found.map(|o| o.shape.clone()).ok_or_else(|| {
            OfflineError::cannot_plan(format!(
                "the briefing gives no position for the {}",
                class.unwrap_or("obstacle")
            ))
        })
    }

    fn fly_over(&mut self, class: Option<&str>) -> Result<(), OfflineError> {
        let s = self.obstacle(class)?;
        let (c, r, top) = match &s {
            Shape::Cylinder {
                center,
                radius,
                height,
            } => (*center, *radius, center.z + height),
            Shape::Box { center, size, .. } => {
                (*center, 0.5 * size.x.hypot(size.y), center.z + size.z / 2.0)
            }
            _ => {
                return Err(OfflineError::cannot_plan(
                    "that obstacle cannot be flown over",
                ))
            }
        };
        let alt = self.intent.altitude.unwrap_or(top + 0.6);
        if alt < top + 0.15 {
            return Err(OfflineError::cannot_plan(format!(
                "flying over at {} m would hit the {} (top at {} m)",
                f(alt),
                s.class_name(),
                f(top)
            )));
        }
        if alt > self.k.room.max.z - 0.3 {
            return Err(OfflineError::cannot_plan(format!(
                "{} m is too close to the ceiling ({} m)",
                f(alt),
                f(self.k.room.max.z)
            )));
        }
        let mut dir = Vec3::new(c.x - self.pos.x, c.y - self.pos.y, 0.0);
        if dir.norm_xy() < 0.2 {
            dir = Vec3::new(1.0, 0.0, 0.0).body_to_world(self.yaw.to_radians());
        }
        let dir = dir.scale(1.0 / dir.norm_xy());
        let off = r + self.o.obstacle_margin + 0.4;
        let approach = Vec3::new(c.x - dir.x * off, c.y - dir.y * off, alt);
        let over = Vec3::new(c.x, c.y, alt);
        let exit = Vec3::new(c.x + dir.x * off, c.y + dir.y * off, alt);
        if self.pos.dist_xy(approach) > 0.2 || (self.pos.z - alt).abs() > 0.05 {
            self.fly_path(
                approach,
                &format!(
                    "Line up before the {} at {} m height: {}",
                    s.class_name(),
                    f(alt),
                    pt(approach)
                ),
            )?;
        }
        self.fly_path(
            over,
            &format!(
                "Pass over the {} at {} m: {}",
                s.class_name(),
                f(alt),
                pt(over)
            ),
        )?;
        self.fly_path(exit, &format!("Continue past it: {}", pt(exit)))?;
        self.alt = alt;
        Ok(())
    }

    fn go_around(&mut self, class: Option<&str>) -> Result<(), OfflineError> {
        let s = self.obstacle(class)?;
        let (c, foot, extent) = match &s {
            Shape::Cylinder { center, radius, .. } => (
                *center,
                circle_footprint(center.x, center.y, *radius),
                *radius,
            ),
            Shape::Box {
                center,
                size,
                yaw_deg,
            } => (
                *center,
                box_footprint(center.x, center.y, size.x, size.y, *yaw_deg),
                0.5 * size.x.hypot(size.y),
            ),
            _ => {
                return Err(OfflineError::cannot_plan(
                    "that obstacle cannot be flown around",
                ))
            }
        };
        let mut dir = Vec3::new(c.x - self.pos.x, c.y - self.pos.y, 0.0);
        if dir.norm_xy() < 0.2 {
            dir = Vec3::new(1.0, 0.0, 0.0).body_to_world(self.yaw.to_radians());
        }
        let dir = dir.scale(1.0 / dir.norm_xy());
        let beyond = extent + self.o.obstacle_margin + 0.8;
        let goal = Vec3::new(c.x + dir.x * beyond, c.y + dir.y * beyond, self.alt);
        let mut polys = vec![foot];
        polys.extend(self.zones());
        let path = shortest_safe_path(
            [self.pos.x, self.pos.y],
            [goal.x, goal.y],
            &polys,
            self.o.obstacle_margin,
            self.bounds(),
        )
        .ok_or_else(|| {
            OfflineError::cannot_plan(format!("no safe way around the {}", s.class_name()))
        })?;
        let n = path.len();
        for (i, p) in path.into_iter().enumerate() {
            let v = Vec3::new(p[0], p[1], self.alt);
            let c = if i + 1 == n {
                format!("Past the {}: {}", s.class_name(), pt(v))
            } else {
                format!(
                    "Go around the {} with {} m clearance: {}",
                    s.class_name(),
                    f(self.o.obstacle_margin),
                    pt(v)
                )
            };
            let nd = self.fly_node(v)?;
            self.push(nd, c);
            self.pos = v;
        }
        Ok(())
    }

    /// The steps that land on a found `class`, each with its comment. The
    /// profile's `HLand` (which centres over the mark below and lands on
    /// it) is used when it exists; otherwise fly above the detected
    /// position, detect again from there, re-centre and land.
    fn land_on_nodes(&mut self, class: &str) -> Result<Vec<(XmlNode, String)>, OfflineError> {
        let what = class.replace('_', " ");
        if let Some(h) = self.hland(class) {
            return Ok(vec![(
                parent("RetryUntilSuccessful", &[("num_attempts", "2".into())], vec![h]),
                format!("Precision landing on the {what} just detected below (HLand centres over it, then lands)"),
            )]);
        }
        let key = match self.known.get(class) {
            Some(Known::Key(k)) => k.clone(),
            None => {
                return Err(OfflineError::cannot_plan(format!(
                    "landing on the {what} needs a detector that outputs its position"
                )))
            }
        };
        let above = self.above_node(&key)?;
        let (d, _) = self.detector(class, Camera::Down)?;
        self.model("Land", "land")?;
        Ok(vec![
            (above.clone(), format!("Fly above the detected {what}")),
            (
                parent(
                    "RetryUntilSuccessful",
                    &[("num_attempts", "3".into())],
                    vec![self.with_settle(d)],
                ),
                format!("Detect the {what} again from straight above (closer, more precise)"),
            ),
            (above, format!("Centre over the refined {what} position")),
            (node("Land", &[]), format!("Land on the {what}")),
        ])
    }

    fn land_on_nodes_from(
        &mut self,
        class: &str,
        _from: Vec3,
    ) -> Result<Vec<XmlNode>, OfflineError> {
        Ok(self
            .land_on_nodes(class)?
            .into_iter()
            .map(|(n, _)| n)
            .collect())
    }

    /// A node that flies above the position in `key` at the search altitude.
    fn above_node(&self, key: &str) -> Result<XmlNode, OfflineError> {
        let m = self.model("FlyToCoordinates", "fly above the mark")?;
        let coord_port = m
            .port("coordinates")
            .map(|p| p.name.clone())
            .or_else(|| first_input(m))
            .unwrap_or_else(|| "coordinates".into());
        let alt_port = m.ports.iter().find(|p| {
            p.direction == PortDirection::Input
                && p.name != coord_port
                && ["alt", "height", "z"]
                    .iter()
                    .any(|w| p.name.to_lowercase().contains(w))
        });
        let alt = (self.alt).max(0.8);
        if let Some(ap) = alt_port {
            return Ok(node(
                "FlyToCoordinates",
                &[
                    (coord_port.as_str(), format!("{{{key}}}")),
                    (ap.name.as_str(), f(alt)),
                ],
            ));
        }
        // A dedicated node: an input position plus an altitude.
        for n in self.m.application_nodes() {
            let idl = n.id.to_lowercase();
            if (idl.contains("above") || idl.contains("over") || idl.contains("approach"))
                && n.ports.iter().any(|p| {
                    p.direction == PortDirection::Input && p.type_name.contains("Position3D")
                })
            {
                let mut x = XmlNode::new(n.id.clone());
                for p in &n.ports {
                    if p.direction != PortDirection::Input {
                        continue;
                    }
                    if p.type_name.contains("Position3D") {
                        x.set_attr(&p.name, format!("{{{key}}}"));
                    } else if ["alt", "height", "z"]
                        .iter()
                        .any(|w| p.name.to_lowercase().contains(w))
                    {
                        x.set_attr(&p.name, f(alt));
                    }
                }
                return Ok(x);
            }
        }
        Err(OfflineError::cannot_plan(
            "the profile has no way to fly above a detected position (FlyToCoordinates without an altitude port and no approach node)",
        ))
    }

    /// HLand with its inputs bound, when the profile has it: `classtype`
    /// set to the class, other required inputs bound to earlier outputs of
    /// the same type.
    fn hland(&self, class: &str) -> Option<XmlNode> {
        let m = self.m.node("HLand")?;
        let mut x = XmlNode::new("HLand");
        for p in m
            .ports
            .iter()
            .filter(|p| p.direction == PortDirection::Input)
        {
            if p.name == "classtype" {
                x.set_attr("classtype", class.to_string());
                continue;
            }
            if p.default.is_some() {
                continue;
            }
            let key = self.outputs.get(&p.type_name)?;
            x.set_attr(&p.name, format!("{{{key}}}"));
        }
        Some(x)
    }

    fn land_on(&mut self, class: &str) -> Result<(), OfflineError> {
        if self.known.contains_key(&format!("{class}:landed")) {
            return Ok(());
        }
        if !self.known.contains_key(class) {
            let cont = self.avoiding();
            self.search(class, Camera::Down, cont)?;
            if cont {
                return Ok(());
            }
        }
        for (n, c) in self.land_on_nodes(class)? {
            self.push(n, c);
        }
        self.airborne = false;
        Ok(())
    }
}

fn rect(l: f64, w: f64) -> Vec<P2> {
    let (a, b) = (l / 2.0, w / 2.0);
    vec![[-a, -b], [a, -b], [a, b], [-a, b]]
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(h) => h.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

fn point_has_z(p: &PointRef) -> bool {
    matches!(p, PointRef::At(v) if v.z > 0.0)
}

fn first_input(m: &NodeModel) -> Option<String> {
    m.ports
        .iter()
        .find(|p| p.direction == PortDirection::Input)
        .map(|p| p.name.clone())
}

/// `"x;y;z"` with compact numbers.
pub fn coord(p: Vec3) -> String {
    format!("{};{};{}", f(p.x), f(p.y), f(p.z))
}

/// `(x, y, z)` for comments.
pub fn pt(p: Vec3) -> String {
    format!("({}, {}, {})", f(p.x), f(p.y), f(p.z))
}

fn snake(s: &str) -> String {
    let mut o = String::new();
    for (i, c) in s.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                o.push('_');
            }
            o.extend(c.to_lowercase());
        } else {
            o.push(c);
        }
    }
    o
}
