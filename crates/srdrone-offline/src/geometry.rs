//! Planar path geometry: grown obstacle polygons and the shortest safe path
//! around them (visibility graph + Dijkstra).
//!
//! Each keep-out polygon (a no-fly zone or an obstacle footprint) is
//! replaced by the convex hull of its vertices grown by a margin (each
//! vertex replaced by a circumscribed octagon of radius `margin`, so the
//! grown polygon contains the true Minkowski sum). The path's corners are
//! vertices of slightly larger hulls, so every leg keeps the full margin.
//! Convex hulls make non-convex zones conservative, never unsafe.

/// A 2-D point.
pub type P2 = [f64; 2];

const EPS: f64 = 1e-9;

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn dist(a: P2, b: P2) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Convex hull (counter-clockwise, no collinear points), Andrew's monotone chain.
pub fn convex_hull(points: &[P2]) -> Vec<P2> {
    let mut p: Vec<P2> = points
        .iter()
        .copied()
        .filter(|q| q[0].is_finite() && q[1].is_finite())
        .collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup_by(|a, b| (a[0] - b[0]).abs() < EPS && (a[1] - b[1]).abs() < EPS);
    if p.len() < 3 {
        return p;
    }
    let mut lower: Vec<P2> = Vec::new();
    for &q in &p {
        while lower.len() >= 2
            && cross(
                sub(lower[lower.len() - 1], lower[lower.len() - 2]),
                sub(q, lower[lower.len() - 2]),
            ) <= EPS
        {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<P2> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2
            && cross(
                sub(upper[upper.len() - 1], upper[upper.len() - 2]),
                sub(q, upper[upper.len() - 2]),
            ) <= EPS
        {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The convex hull of `polygon` grown by `margin` (conservative: contains
/// every point within `margin` of the polygon).
pub fn grow(polygon: &[P2], margin: f64) -> Vec<P2> {
    if margin <= 0.0 {
        return convex_hull(polygon);
    }
    let r = margin / (std::f64::consts::PI / 8.0).cos();
    let mut pts = Vec::with_capacity(polygon.len() * 8);
    for v in polygon {
        for k in 0..8 {
            let a = std::f64::consts::PI / 8.0 + k as f64 * std::f64::consts::FRAC_PI_4;
            pts.push([v[0] + r * a.cos(), v[1] + r * a.sin()]);
        }
    }
    convex_hull(&pts)
}

/// True when `p` is strictly inside the convex CCW polygon `hull`.
pub fn inside_convex(hull: &[P2], p: P2) -> bool {
    if hull.len() < 3 {
        return false;
    }
    (0..hull.len()).all(|i| {
        let a = hull[i];
        let b = hull[(i + 1) % hull.len()];
        cross(sub(b, a), sub(p, a)) > 1e-7
    })
}

/// True when segment `a`–`b` passes through the interior of the convex CCW
/// polygon `hull` (touching its boundary is allowed). Cyrus–Beck clipping.
pub fn segment_hits_convex(hull: &[P2], a: P2, b: P2) -> bool {
    if hull.len() < 3 {
        return false;
    }
    let d = sub(b, a);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for i in 0..hull.len() {
        let p = hull[i];
        let q = hull[(i + 1) % hull.len()];
        let e = sub(q, p);
        // Inside is left of each edge: cross(e, x - p) > 0.
        let num = cross(e, sub(a, p));
        let den = cross(e, d);
        if den.abs() < EPS {
            if num <= 1e-7 {
                return false; // parallel and outside (or on) this edge
            }
            continue;
        }
        let t = -num / den;
        if den > 0.0 {
            t0 = t0.max(t);
        } else {
            t1 = t1.min(t);
        }
        if t0 >= t1 {
            return false;
        }
    }
    (t1 - t0) * (d[0].hypot(d[1])) > 1e-6
}

/// The shortest path from `start` to `goal` that stays out of every
/// polygon grown by `margin` and inside the box `bounds` (`[min, max]`),
/// as the corner points after `start` (ending with `goal`). `None` when no
/// such path exists (e.g. the goal lies inside a grown polygon).
pub fn shortest_safe_path(
    start: P2,
    goal: P2,
    polygons: &[Vec<P2>],
    margin: f64,
    bounds: Option<[P2; 2]>,
) -> Option<Vec<P2>> {
    let blocked: Vec<Vec<P2>> = polygons.iter().map(|p| grow(p, margin)).collect();
    // Corner candidates a little outside the blocked hulls.
    let corners: Vec<Vec<P2>> = polygons.iter().map(|p| grow(p, margin + 0.05)).collect();
    if blocked.iter().any(|h| inside_convex(h, goal)) {
        return None;
    }
    let in_bounds = |p: P2| match bounds {
        Some([lo, hi]) => p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1],
        None => true,
    };
    let mut nodes: Vec<P2> = vec![start, goal];
    for c in &corners {
        for &v in c {
            if in_bounds(v) && !blocked.iter().any(|h| inside_convex(h, v)) {
                nodes.push(v);
            }
        }
    }
    // A start inside a grown hull (but outside the true zone) may leave it.
    let start_in: Vec<bool> = blocked.iter().map(|h| inside_convex(h, start)).collect();
    let free = |i: usize, j: usize| -> bool {
        blocked.iter().enumerate().all(|(k, h)| {
            if (i == 0 || j == 0) && start_in[k] {
                return true;
            }
            !segment_hits_convex(h, nodes[i], nodes[j])
        })
    };
    let n = nodes.len();
    let mut best = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    best[0] = 0.0;
    for _ in 0..n {
        let mut u = usize::MAX;
        for i in 0..n {
            if !done[i] && best[i].is_finite() && (u == usize::MAX || best[i] < best[u]) {
                u = i;
            }
        }
        if u == usize::MAX || u == 1 {
            break;
        }
        done[u] = true;
        for v in 0..n {
            if done[v] || v == u {
                continue;
            }
            let w = best[u] + dist(nodes[u], nodes[v]);
            if w + 1e-12 < best[v] && free(u, v) {
                best[v] = w;
                prev[v] = u;
            }
        }
    }
    if !best[1].is_finite() {
        return None;
    }
    let mut path = vec![goal];
    let mut cur = 1;
    while prev[cur] != 0 {
        cur = prev[cur];
        if cur == usize::MAX {
            return None;
        }
        path.push(nodes[cur]);
    }
    path.reverse();
    Some(path)
}

/// Length of a polyline starting at `start`.
pub fn path_length(start: P2, path: &[P2]) -> f64 {
    let mut len = 0.0;
    let mut cur = start;
    for &p in path {
        len += dist(cur, p);
        cur = p;
    }
    len
}

/// Footprint polygon of a yawed box (centre, extents x-y, yaw degrees).
pub fn box_footprint(cx: f64, cy: f64, sx: f64, sy: f64, yaw_deg: f64) -> Vec<P2> {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    [[0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.5, -0.5]]
        .iter()
        .map(|k| {
            let (x, y) = (k[0] * sx, k[1] * sy);
            [cx + c * x - s * y, cy + s * x + c * y]
        })
        .collect()
}

/// A circumscribing 12-gon of a circle.
pub fn circle_footprint(cx: f64, cy: f64, r: f64) -> Vec<P2> {
    let rr = r / (std::f64::consts::PI / 12.0).cos();
    (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 6.0;
            [cx + rr * a.cos(), cy + rr * a.sin()]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nfz() -> Vec<P2> {
        vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]]
    }

    /// Minimum distance from any point of the polyline to the polygon's
    /// interior region (sampled densely).
    fn min_clearance(start: P2, path: &[P2], poly: &[P2]) -> f64 {
        let hull = convex_hull(poly);
        let mut worst = f64::INFINITY;
        let mut cur = start;
        for &p in path {
            for k in 0..=200 {
                let t = k as f64 / 200.0;
                let q = [cur[0] + t * (p[0] - cur[0]), cur[1] + t * (p[1] - cur[1])];
                let d = if inside_convex(&hull, q) {
                    0.0
                } else {
                    (0..hull.len())
                        .map(|i| seg_dist(q, hull[i], hull[(i + 1) % hull.len()]))
                        .fold(f64::INFINITY, f64::min)
                };
                worst = worst.min(d);
            }
            cur = p;
        }
        worst
    }

    fn seg_dist(p: P2, a: P2, b: P2) -> f64 {
        let ab = sub(b, a);
        let t = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1]);
        let t = t.clamp(0.0, 1.0);
        dist(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
    }

    #[test]
    fn detour_around_the_benchmark_zone() {
        let path = shortest_safe_path([0.0, 0.0], [4.0, 1.0], &[nfz()], 0.4, None).unwrap();
        assert_eq!(*path.last().unwrap(), [4.0, 1.0]);
        assert!(path.len() >= 3, "needs two corners: {path:?}");
        assert!(min_clearance([0.0, 0.0], &path, &nfz()) >= 0.4 - 1e-6);
        // Goes below the zone (the short way), not over its far end at y = 3.
        assert!(path.iter().all(|p| p[1] <= 1.0), "{path:?}");
        let len = path_length([0.0, 0.0], &path);
        assert!(len < 5.6, "length {len}");
    }

    #[test]
    fn straight_when_clear_and_none_when_inside() {
        let path = shortest_safe_path([0.0, 0.0], [0.0, 4.0], &[nfz()], 0.4, None).unwrap();
        assert_eq!(path, vec![[0.0, 4.0]]);
        assert!(shortest_safe_path([0.0, 0.0], [1.5, 1.0], &[nfz()], 0.4, None).is_none());
    }

    #[test]
    fn two_zones_and_bounds() {
        let a = vec![[1.0, -5.0], [2.0, -5.0], [2.0, 1.0], [1.0, 1.0]];
        let b = vec![[3.0, -1.0], [4.0, -1.0], [4.0, 5.0], [3.0, 5.0]];
        let bounds = Some([[-5.0, -5.0], [6.0, 5.0]]);
        let path = shortest_safe_path([0.0, 0.0], [5.0, 0.0], &[a.clone(), b.clone()], 0.3, bounds)
            .unwrap();
        assert!(min_clearance([0.0, 0.0], &path, &a) >= 0.3 - 1e-6);
        assert!(min_clearance([0.0, 0.0], &path, &b) >= 0.3 - 1e-6);
    }

    #[test]
    fn segment_tests() {
        let h = convex_hull(&nfz());
        assert!(segment_hits_convex(&h, [0.0, 1.0], [3.0, 1.0]));
        assert!(!segment_hits_convex(&h, [0.0, -0.1], [3.0, -0.1]));
        // Along an edge is not "through".
        assert!(!segment_hits_convex(&h, [1.0, -1.0], [1.0, 4.0]));
        assert!(inside_convex(&h, [1.5, 1.5]));
        assert!(!inside_convex(&h, [2.5, 1.5]));
        let g = grow(&nfz(), 0.5);
        assert!(inside_convex(&g, [0.55, 1.0]) && !inside_convex(&g, [0.45, 1.0]));
    }
}
