//! Geometry shared by the oracles and CMSR: distances between a point (the
//! drone's centre) and scene objects, polygon tests, frame coordinates.
//!
//! All functions are pure. Positions are NWU metres; yaw in degrees as in
//! [`Shape`].

use srdrone_msg::{Shape, Vec3};

/// Horizontal distance from `p` to the segment `a`–`b`.
pub fn dist_point_segment_2d(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    dist2_point_segment_2d(p, a, b).sqrt()
}

fn dist2_point_segment_2d(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 <= f64::EPSILON {
        0.0
    } else {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    };
    let (cx, cy) = (a[0] + t * dx, a[1] + t * dy);
    (p[0] - cx).powi(2) + (p[1] - cy).powi(2)
}

/// Horizontal distance from `p` to a polyline (closed: the last vertex
/// joins the first). `f64::INFINITY` for an empty polyline.
pub fn dist_point_polyline_2d(p: [f64; 2], path: &[[f64; 2]], closed: bool) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => ((p[0] - only[0]).powi(2) + (p[1] - only[1]).powi(2)).sqrt(),
        _ => {
            // Squared distances, one square root at the end.
            let mut best = f64::INFINITY;
            for w in path.windows(2) {
                best = best.min(dist2_point_segment_2d(p, w[0], w[1]));
            }
            if closed {
                best = best.min(dist2_point_segment_2d(p, path[path.len() - 1], path[0]));
            }
            best.sqrt()
        }
    }
}

/// True when `p` lies inside the polygon (even-odd rule).
pub fn point_in_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = poly.len();
    if n < 3 {
        return false;
    }
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Signed horizontal distance from `p` to the polygon's boundary: negative
/// inside, positive outside.
pub fn signed_dist_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    let d = dist_point_polyline_2d(p, poly, true);
    if point_in_polygon(p, poly) {
        -d
    } else {
        d
    }
}

/// Z range of a no-fly zone, with the room's floor and ceiling as defaults.
pub fn nfz_z_range(z_min: Option<f64>, z_max: Option<f64>) -> (f64, f64) {
    (
        z_min.unwrap_or(f64::NEG_INFINITY),
        z_max.unwrap_or(f64::INFINITY),
    )
}

/// Signed distance from `p` to a no-fly zone (negative inside), taking its
/// z range into account: outside the z range the distance is the vertical
/// gap (or the 3-D gap when also outside horizontally).
pub fn signed_dist_nfz(p: Vec3, poly: &[[f64; 2]], z_min: Option<f64>, z_max: Option<f64>) -> f64 {
    let h = signed_dist_polygon([p.x, p.y], poly);
    let (lo, hi) = nfz_z_range(z_min, z_max);
    let v = if p.z < lo {
        lo - p.z
    } else if p.z > hi {
        p.z - hi
    } else {
        -(p.z - lo).min(hi - p.z)
    };
    if h <= 0.0 && v <= 0.0 {
        h.max(v)
    } else {
        (h.max(0.0).powi(2) + v.max(0.0).powi(2)).sqrt()
    }
}

/// Distance from `p` to an axis-aligned box given by centre and half
/// extents (0 inside).
fn dist_aabb(p: Vec3, c: Vec3, half: Vec3) -> f64 {
    let dx = ((p.x - c.x).abs() - half.x).max(0.0);
    let dy = ((p.y - c.y).abs() - half.y).max(0.0);
    let dz = ((p.z - c.z).abs() - half.z).max(0.0);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

/// `p` in the local frame of an object at `c` rotated by `yaw_deg`.
fn to_local(p: Vec3, c: Vec3, yaw_deg: f64) -> Vec3 {
    if yaw_deg == 0.0 {
        p - c
    } else {
        (p - c).world_to_body(yaw_deg.to_radians())
    }
}

/// Frame coordinates of `p`: (along the normal, lateral, vertical), relative
/// to the opening's centre.
pub fn frame_coords(p: Vec3, center: Vec3, yaw_deg: f64) -> (f64, f64, f64) {
    let l = to_local(p, center, yaw_deg);
    (l.x, l.y, l.z)
}

/// Distance from `p` to the surface of an object (0 when inside or
/// touching). For no-fly zones the horizontal/vertical gap to the zone
/// (0 inside).
pub fn dist_to_object(p: Vec3, shape: &Shape) -> f64 {
    match shape {
        Shape::Balloon { center, radius } => (p.dist(*center) - radius).max(0.0),
        Shape::Cylinder {
            center,
            radius,
            height,
        } => {
            let dr = (p.dist_xy(*center) - radius).max(0.0);
            let dz = if p.z < center.z {
                center.z - p.z
            } else if p.z > center.z + height {
                p.z - center.z - height
            } else {
                0.0
            };
            (dr * dr + dz * dz).sqrt()
        }
        Shape::Box {
            center,
            size,
            yaw_deg,
        } => {
            let l = to_local(p, *center, *yaw_deg);
            dist_aabb(l, Vec3::ZERO, size.scale(0.5))
        }
        Shape::LandingMark { center, size } => {
            dist_aabb(p, *center, Vec3::new(size / 2.0, size / 2.0, 0.005))
        }
        Shape::Frame {
            center,
            yaw_deg,
            opening,
            bar,
        } => {
            let l = to_local(p, *center, *yaw_deg);
            let o = opening / 2.0;
            let off = o + bar / 2.0;
            let full = opening + 2.0 * bar;
            // Left/right posts and top/bottom bars, in local coordinates.
            let bars = [
                (
                    Vec3::new(0.0, off, 0.0),
                    Vec3::new(bar / 2.0, bar / 2.0, full / 2.0),
                ),
                (
                    Vec3::new(0.0, -off, 0.0),
                    Vec3::new(bar / 2.0, bar / 2.0, full / 2.0),
                ),
                (
                    Vec3::new(0.0, 0.0, off),
                    Vec3::new(bar / 2.0, full / 2.0, bar / 2.0),
                ),
                (
                    Vec3::new(0.0, 0.0, -off),
                    Vec3::new(bar / 2.0, full / 2.0, bar / 2.0),
                ),
            ];
            bars.iter()
                .map(|(c, h)| dist_aabb(l, *c, *h))
                .fold(f64::INFINITY, f64::min)
        }
        Shape::NoFlyZone {
            polygon,
            z_min,
            z_max,
        } => signed_dist_nfz(p, polygon, *z_min, *z_max).max(0.0),
        _ => p.dist(shape.center()),
    }
}

/// True when the horizontal position of `p` lies over the object's
/// footprint (cylinder disc, rotated box rectangle, landing pad, polygon).
pub fn over_footprint(p: Vec3, shape: &Shape) -> bool {
    match shape {
        Shape::Cylinder { center, radius, .. } => p.dist_xy(*center) <= *radius,
        Shape::Balloon { center, radius } => p.dist_xy(*center) <= *radius,
        Shape::Box {
            center,
            size,
            yaw_deg,
        } => {
            let l = to_local(p, *center, *yaw_deg);
            l.x.abs() <= size.x / 2.0 && l.y.abs() <= size.y / 2.0
        }
        Shape::LandingMark { center, size } => {
            (p.x - center.x).abs() <= size / 2.0 && (p.y - center.y).abs() <= size / 2.0
        }
        Shape::NoFlyZone { polygon, .. } => point_in_polygon([p.x, p.y], polygon),
        _ => false,
    }
}

/// Top height of an object standing on the floor (for "passing over").
pub fn top_z(shape: &Shape) -> f64 {
    match shape {
        Shape::Cylinder { center, height, .. } => center.z + height,
        Shape::Box { center, size, .. } => center.z + size.z / 2.0,
        Shape::Balloon { center, radius } => center.z + radius,
        Shape::LandingMark { center, .. } => center.z,
        Shape::Frame {
            center,
            opening,
            bar,
            ..
        } => center.z + opening / 2.0 + bar,
        Shape::NoFlyZone { z_max, .. } => z_max.unwrap_or(f64::INFINITY),
        _ => shape.center().z,
    }
}

/// Formats an (x, y) point as `(x.xx, y.yy)`.
pub fn fmt_xy(p: [f64; 2]) -> String {
    format!("({:.2}, {:.2})", p[0], p[1])
}

/// Formats a position as `NWU(x.xx, y.yy, z.zz)`.
pub fn fmt_nwu(p: Vec3) -> String {
    format!("NWU({:.2}, {:.2}, {:.2})", p.x, p.y, p.z)
}

/// A number with at most two decimals and no trailing zeros (`1.2`, `-0.05`,
/// `2`; `-0.00` is `0`): the compact form T_sem uses, since a trailing
/// `.00` costs tokens and says nothing.
pub fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// A position in T_sem's compact form `(x, y, z)` (NWU metres, [`num`]).
pub fn fmt_p(p: Vec3) -> String {
    format!("({}, {}, {})", num(p.x), num(p.y), num(p.z))
}

/// Formats vehicle time in µs as seconds with one decimal, e.g. `6.4 s`.
pub fn fmt_t(t_us: u64) -> String {
    format!("{:.1} s", t_us as f64 / 1e6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compact_numbers() {
        assert_eq!(num(1.20), "1.2");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(-0.05), "-0.05");
        assert_eq!(num(10.0), "10");
        assert_eq!(fmt_p(Vec3::new(1.0, -0.5, 1.25)), "(1, -0.5, 1.25)");
    }

    #[test]
    fn polygon_signed_distance() {
        let sq = [[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]];
        assert!(point_in_polygon([1.5, 1.0], &sq));
        assert!(!point_in_polygon([0.5, 1.0], &sq));
        assert!((signed_dist_polygon([1.5, 1.0], &sq) + 0.5).abs() < 1e-9);
        assert!((signed_dist_polygon([0.5, 1.0], &sq) - 0.5).abs() < 1e-9);
        assert!(
            (signed_dist_nfz(Vec3::new(1.5, 1.0, 1.0), &sq, None, Some(0.5)) - 0.5).abs() < 1e-9
        );
    }

    #[test]
    fn object_distances() {
        let b = Shape::Box {
            center: Vec3::new(1.0, 0.0, 1.5),
            size: Vec3::new(0.6, 1.0, 3.0),
            yaw_deg: 0.0,
        };
        assert!((dist_to_object(Vec3::new(0.0, 0.0, 1.0), &b) - 0.7).abs() < 1e-9);
        assert!((dist_to_object(Vec3::new(1.0, 1.0, 1.0), &b) - 0.5).abs() < 1e-9);
        let rotated = Shape::Box {
            center: Vec3::new(1.0, 0.0, 1.5),
            size: Vec3::new(0.6, 1.0, 3.0),
            yaw_deg: 90.0,
        };
        // Rotated by 90°, the 1.0 m side runs along x.
        assert!((dist_to_object(Vec3::new(0.0, 0.0, 1.0), &rotated) - 0.5).abs() < 1e-9);
        let f = Shape::Frame {
            center: Vec3::new(1.0, 0.0, 1.2),
            yaw_deg: 0.0,
            opening: 1.0,
            bar: 0.08,
        };
        // The opening's centre is 0.5 m from every bar.
        assert!((dist_to_object(Vec3::new(1.0, 0.0, 1.2), &f) - 0.5).abs() < 1e-9);
        assert!(dist_to_object(Vec3::new(1.0, 0.54, 1.2), &f) < 1e-9);
        let c = Shape::Cylinder {
            center: Vec3::new(1.0, 1.0, 0.0),
            radius: 0.25,
            height: 0.6,
        };
        assert!((dist_to_object(Vec3::new(1.0, 1.0, 1.0), &c) - 0.4).abs() < 1e-9);
        assert!(over_footprint(Vec3::new(1.1, 1.1, 1.0), &c));
        assert!((top_z(&c) - 0.6).abs() < 1e-12);
    }
}
