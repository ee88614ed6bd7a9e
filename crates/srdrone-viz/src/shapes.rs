//! Scene objects as flat polygons for the top (x-y) and side (x-z) views.

use plotters::style::RGBAColor;
use srdrone_msg::{Room, Scene, Shape, Vec3};

/// Which projection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum View {
    /// Looking down: x to the right, y (west) up.
    Top,
    /// Looking from the south-east side: x to the right, z up.
    Side,
}

/// A filled, outlined polygon with an optional label.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Patch {
    pub pts: Vec<(f64, f64)>,
    pub fill: RGBAColor,
    pub stroke: RGBAColor,
    pub label: Option<String>,
}

pub(crate) const BALLOON: RGBAColor = RGBAColor(120, 190, 245, 0.7);
pub(crate) const BALLOON_EDGE: RGBAColor = RGBAColor(30, 90, 180, 1.0);
pub(crate) const FRAME: RGBAColor = RGBAColor(140, 75, 25, 0.95);
pub(crate) const OPENING: RGBAColor = RGBAColor(250, 205, 150, 1.0);
pub(crate) const MARK: RGBAColor = RGBAColor(255, 215, 0, 0.8);
pub(crate) const SOLID: RGBAColor = RGBAColor(150, 150, 150, 0.85);
pub(crate) const SOLID_EDGE: RGBAColor = RGBAColor(70, 70, 70, 1.0);
pub(crate) const NFZ: RGBAColor = RGBAColor(230, 40, 40, 0.18);
pub(crate) const NFZ_EDGE: RGBAColor = RGBAColor(200, 30, 30, 1.0);
pub(crate) const BLACK: RGBAColor = RGBAColor(0, 0, 0, 1.0);

fn circle(cx: f64, cy: f64, r: f64) -> Vec<(f64, f64)> {
    (0..40)
        .map(|i| {
            let a = i as f64 / 40.0 * std::f64::consts::TAU;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// Rectangle centred at `c` with half extents (hx, hy) rotated by `yaw` (top view).
fn rotated_rect(c: Vec3, hx: f64, hy: f64, yaw: f64) -> Vec<(f64, f64)> {
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|(sx, sy)| {
            let w = Vec3::new(sx * hx, sy * hy, 0.0).body_to_world(yaw);
            (c.x + w.x, c.y + w.y)
        })
        .collect()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<(f64, f64)> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

/// x-z rectangle of a box with half extents `half` rotated by `yaw` about z.
fn obb_side(c: Vec3, half: Vec3, yaw: f64) -> Vec<(f64, f64)> {
    let ex = yaw.cos().abs() * half.x + yaw.sin().abs() * half.y;
    rect(c.x - ex, c.z - half.z, c.x + ex, c.z + half.z)
}

fn patch(pts: Vec<(f64, f64)>, fill: RGBAColor, stroke: RGBAColor, label: Option<&str>) -> Patch {
    Patch {
        pts,
        fill,
        stroke,
        label: label.map(str::to_string),
    }
}

/// The patches of every object of `scene` in `view`, zones first (so
/// solids draw over them).
pub(crate) fn scene_patches(scene: &Scene, view: View) -> Vec<Patch> {
    let room: &Room = &scene.room;
    let mut zones = Vec::new();
    let mut out = Vec::new();
    for o in &scene.objects {
        let id = Some(o.id.as_str());
        match (&o.shape, view) {
            (Shape::Balloon { center, radius }, View::Top) => out.push(patch(
                circle(center.x, center.y, *radius),
                BALLOON,
                BALLOON_EDGE,
                id,
            )),
            (Shape::Balloon { center, radius }, View::Side) => out.push(patch(
                circle(center.x, center.z, *radius),
                BALLOON,
                BALLOON_EDGE,
                id,
            )),
            (
                Shape::Frame {
                    center,
                    yaw_deg,
                    opening,
                    bar,
                },
                View::Top,
            ) => {
                let yaw = yaw_deg.to_radians();
                let outer = opening / 2.0 + bar;
                out.push(patch(
                    rotated_rect(*center, bar / 2.0, outer, yaw),
                    FRAME,
                    FRAME,
                    id,
                ));
                out.push(patch(
                    rotated_rect(*center, bar / 2.0, opening / 2.0, yaw),
                    OPENING,
                    FRAME,
                    None,
                ));
            }
            (
                Shape::Frame {
                    center,
                    yaw_deg,
                    opening,
                    bar,
                },
                View::Side,
            ) => {
                let yaw = yaw_deg.to_radians();
                let ho = opening / 2.0;
                let hb = bar / 2.0;
                let outer = ho + bar;
                let lateral = Vec3::new(-yaw.sin(), yaw.cos(), 0.0);
                let mut first = true;
                for s in [1.0, -1.0] {
                    let top = *center + Vec3::new(0.0, 0.0, s * (ho + hb));
                    out.push(patch(
                        obb_side(top, Vec3::new(hb, outer, hb), yaw),
                        FRAME,
                        FRAME,
                        if first { id } else { None },
                    ));
                    first = false;
                    let side = *center + lateral * (s * (ho + hb));
                    out.push(patch(
                        obb_side(side, Vec3::new(hb, hb, ho), yaw),
                        FRAME,
                        FRAME,
                        None,
                    ));
                }
            }
            (Shape::LandingMark { center, size }, View::Top) => {
                let h = size / 2.0;
                out.push(patch(
                    rect(center.x - h, center.y - h, center.x + h, center.y + h),
                    MARK,
                    BLACK,
                    id,
                ));
            }
            (Shape::LandingMark { center, size }, View::Side) => {
                let h = size / 2.0;
                out.push(patch(
                    rect(center.x - h, center.z, center.x + h, center.z + 0.04),
                    MARK,
                    BLACK,
                    id,
                ));
            }
            (Shape::Cylinder { center, radius, .. }, View::Top) => out.push(patch(
                circle(center.x, center.y, *radius),
                SOLID,
                SOLID_EDGE,
                id,
            )),
            (
                Shape::Cylinder {
                    center,
                    radius,
                    height,
                },
                View::Side,
            ) => out.push(patch(
                rect(
                    center.x - radius,
                    center.z,
                    center.x + radius,
                    center.z + height,
                ),
                SOLID,
                SOLID_EDGE,
                id,
            )),
            (
                Shape::Box {
                    center,
                    size,
                    yaw_deg,
                },
                View::Top,
            ) => out.push(patch(
                rotated_rect(*center, size.x / 2.0, size.y / 2.0, yaw_deg.to_radians()),
                SOLID,
                SOLID_EDGE,
                id,
            )),
            (
                Shape::Box {
                    center,
                    size,
                    yaw_deg,
                },
                View::Side,
            ) => out.push(patch(
                obb_side(*center, *size * 0.5, yaw_deg.to_radians()),
                SOLID,
                SOLID_EDGE,
                id,
            )),
            (Shape::NoFlyZone { polygon, .. }, View::Top) => zones.push(patch(
                polygon.iter().map(|p| (p[0], p[1])).collect(),
                NFZ,
                NFZ_EDGE,
                id,
            )),
            (
                Shape::NoFlyZone {
                    polygon,
                    z_min,
                    z_max,
                },
                View::Side,
            ) => {
                let x0 = polygon.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
                let x1 = polygon
                    .iter()
                    .map(|p| p[0])
                    .fold(f64::NEG_INFINITY, f64::max);
                let z0 = z_min.unwrap_or(room.min.z).max(room.min.z);
                let z1 = z_max.unwrap_or(room.max.z).min(room.max.z);
                if x0.is_finite() && x1.is_finite() {
                    zones.push(patch(rect(x0, z0, x1, z1), NFZ, NFZ_EDGE, id));
                }
            }
            _ => {}
        }
    }
    zones.extend(out);
    zones
}

/// A point in `view` coordinates.
pub(crate) fn project(p: Vec3, view: View) -> (f64, f64) {
    match view {
        View::Top => (p.x, p.y),
        View::Side => (p.x, p.z),
    }
}
