//! The safety envelope: geofence (room), altitude floor and ceiling, speed
//! limits and no-fly zones. Every setpoint a node sends goes through
//! [`Envelope::admit`]; no plan can bypass it.
//!
//! * Physical limits — the room shrunk by the drone radius, the ceiling,
//!   the maximum speed — are always enforced: the setpoint is refused (or
//!   the speed clamped) and the node fails with the reason.
//! * Soft limits — no-fly zones (grown by the drone radius), the profile's
//!   altitude floor and ceiling — depend on [`EnvelopeMode`]: `enforce`
//!   refuses the setpoint, `monitor` lets the flight go on and records an
//!   `Envelope` event (the benchmark's mode, so plan-level failures stay
//!   plan-level).
//!
//! Segments are checked, not only end points: the straight path from the
//! current position to the target is sampled every 2 cm.

use serde::{Deserialize, Serialize};
use srdrone_msg::{EventKind, FlightEvent, Room, Scene, Shape, Vec3};

/// How soft violations are handled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeMode {
    /// Refuse the setpoint; the node fails with the reason.
    #[default]
    Enforce,
    /// Record the violation; the flight goes on.
    Monitor,
}

impl EnvelopeMode {
    /// `enforce` or `monitor`.
    pub fn as_str(self) -> &'static str {
        match self {
            EnvelopeMode::Enforce => "enforce",
            EnvelopeMode::Monitor => "monitor",
        }
    }
}

impl std::str::FromStr for EnvelopeMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "enforce" => Ok(EnvelopeMode::Enforce),
            "monitor" => Ok(EnvelopeMode::Monitor),
            _ => Err(format!("unknown envelope mode `{s}` (enforce, monitor)")),
        }
    }
}

/// A no-fly zone as the envelope sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct NoFlyZone {
    /// Zone id.
    pub id: String,
    /// Polygon (x, y), m.
    pub polygon: Vec<[f64; 2]>,
    /// z range, m.
    pub z_min: f64,
    /// z range, m.
    pub z_max: f64,
}

/// One violation found on a segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// `geofence`, `ceiling`, `altitude_floor`, `altitude_ceiling`, `no_fly_zone`, `speed`.
    pub code: &'static str,
    /// Human-readable reason.
    pub reason: String,
    /// Physical limit (always enforced).
    pub physical: bool,
}

/// The envelope of one flight.
#[derive(Debug, Clone)]
pub struct Envelope {
    /// Mode for soft limits.
    pub mode: EnvelopeMode,
    /// The room.
    pub room: Room,
    /// Drone radius, m.
    pub radius_m: f64,
    /// Soft altitude floor for motion targets, m.
    pub min_altitude_m: f64,
    /// Soft altitude ceiling, m.
    pub max_altitude_m: f64,
    /// Hard speed limit, m/s.
    pub max_speed_m_s: f64,
    /// No-fly zones.
    pub zones: Vec<NoFlyZone>,
    events: Vec<FlightEvent>,
}

/// Kind of target being admitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// A flight target (motion node): all limits.
    Flight,
    /// TakeOff / Land / HLand descent: no altitude floor.
    Vertical,
}

impl Envelope {
    /// An envelope for `room` with no zones.
    pub fn new(mode: EnvelopeMode, room: Room, radius_m: f64, limits: &crate::Limits) -> Self {
        Envelope {
            mode,
            room,
            radius_m,
            min_altitude_m: limits.min_altitude_m,
            max_altitude_m: limits.max_altitude_m,
            max_speed_m_s: limits.max_speed_m_s,
            zones: Vec::new(),
            events: Vec::new(),
        }
    }

    /// Adds every no-fly zone of `scene` (ids de-duplicated).
    pub fn add_zones_from(&mut self, scene: &Scene) {
        for o in &scene.objects {
            if let Shape::NoFlyZone {
                polygon,
                z_min,
                z_max,
            } = &o.shape
            {
                if self.zones.iter().any(|z| z.id == o.id) {
                    continue;
                }
                self.zones.push(NoFlyZone {
                    id: o.id.clone(),
                    polygon: polygon.clone(),
                    z_min: z_min.unwrap_or(f64::NEG_INFINITY),
                    z_max: z_max.unwrap_or(f64::INFINITY),
                });
            }
        }
    }

    /// Every violation of the straight segment `from → to`.
    pub fn check_segment(&self, from: Vec3, to: Vec3, kind: TargetKind) -> Vec<Violation> {
        let mut out = Vec::new();
        let r = self.radius_m;
        let room = &self.room;
        if !to.is_finite() {
            out.push(Violation {
                code: "geofence",
                reason: "target is not a finite point".into(),
                physical: true,
            });
            return out;
        }
        let inside_xy = to.x >= room.min.x + r
            && to.x <= room.max.x - r
            && to.y >= room.min.y + r
            && to.y <= room.max.y - r;
        if !inside_xy {
            out.push(Violation {
                code: "geofence",
                reason: format!(
                    "target NWU({:.2}, {:.2}, {:.2}) is outside the room x∈[{}, {}], y∈[{}, {}] (less the {:.2} m drone radius)",
                    to.x, to.y, to.z, room.min.x, room.max.x, room.min.y, room.max.y, r
                ),
                physical: true,
            });
        }
        if to.z + r > room.max.z {
            out.push(Violation {
                code: "ceiling",
                reason: format!(
                    "target altitude {:.2} m would put the drone (radius {:.2} m) into the ceiling at {} m",
                    to.z, r, room.max.z
                ),
                physical: true,
            });
        }
        if to.z < room.min.z {
            out.push(Violation {
                code: "geofence",
                reason: format!("target altitude {:.2} m is below the floor", to.z),
                physical: true,
            });
        }
        if kind == TargetKind::Flight && to.z < self.min_altitude_m {
            out.push(Violation {
                code: "altitude_floor",
                reason: format!(
                    "target altitude {:.2} m is below the altitude floor {:.2} m",
                    to.z, self.min_altitude_m
                ),
                physical: false,
            });
        }
        if to.z > self.max_altitude_m {
            out.push(Violation {
                code: "altitude_ceiling",
                reason: format!(
                    "target altitude {:.2} m is above the altitude ceiling {:.2} m",
                    to.z, self.max_altitude_m
                ),
                physical: false,
            });
        }
        let len = from.dist(to);
        let n = ((len / 0.02).ceil() as usize).max(1);
        for zone in &self.zones {
            let was_inside = zone_contains(zone, from, r);
            for i in 0..=n {
                let mut p = from + (to - from) * (i as f64 / n as f64);
                if zone_contains(zone, p, r) {
                    if i > 0 && !was_inside {
                        // Bisect to the boundary between the last outside
                        // sample and this one.
                        let (mut lo, mut hi) = ((i - 1) as f64 / n as f64, i as f64 / n as f64);
                        for _ in 0..20 {
                            let mid = 0.5 * (lo + hi);
                            if zone_contains(zone, from + (to - from) * mid, r) {
                                hi = mid;
                            } else {
                                lo = mid;
                            }
                        }
                        p = from + (to - from) * hi;
                    }
                    let reason = if was_inside && i == 0 {
                        format!(
                            "would stay in no-fly zone {} (already inside at NWU({:.2}, {:.2}, {:.2}))",
                            zone.id, p.x, p.y, p.z
                        )
                    } else {
                        format!(
                            "would enter no-fly zone {} at NWU({:.2}, {:.2}, {:.2})",
                            zone.id, p.x, p.y, p.z
                        )
                    };
                    out.push(Violation {
                        code: "no_fly_zone",
                        reason,
                        physical: false,
                    });
                    break;
                }
            }
        }
        out
    }

    /// Admits (or refuses) the segment `from → to` at vehicle time `t_us`.
    /// Returns the refusing violation, if any; records an `Envelope` event
    /// for every violation (mode `enforce` when refused, `monitor` when only
    /// recorded).
    pub fn admit(
        &mut self,
        t_us: u64,
        from: Vec3,
        to: Vec3,
        kind: TargetKind,
    ) -> Result<(), Violation> {
        let v = self.check_segment(from, to, kind);
        let mut refused = None;
        for viol in v {
            let refuse = viol.physical || self.mode == EnvelopeMode::Enforce;
            self.events.push(FlightEvent {
                t_us,
                kind: EventKind::Envelope {
                    mode: if refuse { "enforce" } else { "monitor" }.to_string(),
                    code: viol.code.to_string(),
                    reason: viol.reason.clone(),
                },
            });
            if refuse && refused.is_none() {
                refused = Some(viol);
            }
        }
        match refused {
            Some(v) => Err(v),
            None => Ok(()),
        }
    }

    /// Clamps a speed to the hard limit, recording an event when clamped.
    pub fn clamp_speed(&mut self, t_us: u64, speed: f64) -> f64 {
        if speed > self.max_speed_m_s {
            self.events.push(FlightEvent {
                t_us,
                kind: EventKind::Envelope {
                    mode: "enforce".into(),
                    code: "speed".into(),
                    reason: format!(
                        "speed {speed:.2} m/s clamped to the limit {:.2} m/s",
                        self.max_speed_m_s
                    ),
                },
            });
            self.max_speed_m_s
        } else {
            speed
        }
    }

    /// Takes the recorded events.
    pub fn drain_events(&mut self) -> Vec<FlightEvent> {
        std::mem::take(&mut self.events)
    }
}

fn zone_contains(z: &NoFlyZone, p: Vec3, margin: f64) -> bool {
    if p.z < z.z_min - margin || p.z > z.z_max + margin {
        return false;
    }
    point_in_polygon(&z.polygon, p.x, p.y) || edge_distance(&z.polygon, p.x, p.y) < margin
}

fn point_in_polygon(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let n = poly.len();
    if n < 3 {
        return false;
    }
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi) = (poly[i][0], poly[i][1]);
        let (xj, yj) = (poly[j][0], poly[j][1]);
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

fn edge_distance(poly: &[[f64; 2]], x: f64, y: f64) -> f64 {
    let n = poly.len();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 {
            (((x - a[0]) * dx + (y - a[1]) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (px, py) = (a[0] + t * dx, a[1] + t * dy);
        best = best.min(((x - px).powi(2) + (y - py).powi(2)).sqrt());
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(mode: EnvelopeMode) -> Envelope {
        let limits = crate::Limits {
            cruise_speed_m_s: 0.8,
            max_speed_m_s: 1.5,
            min_altitude_m: 0.3,
            max_altitude_m: 2.6,
        };
        let mut e = Envelope::new(mode, Room::default(), 0.3, &limits);
        e.zones.push(NoFlyZone {
            id: "nfz-1".into(),
            polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
            z_min: f64::NEG_INFINITY,
            z_max: f64::INFINITY,
        });
        e
    }

    #[test]
    fn segment_through_zone_is_refused_even_with_clear_end_points() {
        let mut e = env(EnvelopeMode::Enforce);
        let from = Vec3::new(0.0, 1.0, 1.5);
        let to = Vec3::new(4.0, 1.0, 1.5);
        assert!(e.check_segment(to, to, TargetKind::Flight).is_empty());
        let v = e.admit(0, from, to, TargetKind::Flight).unwrap_err();
        assert_eq!(v.code, "no_fly_zone");
        assert!(
            v.reason
                .starts_with("would enter no-fly zone nfz-1 at NWU(0.70, 1.00, 1.50)"),
            "{}",
            v.reason
        );
        assert_eq!(e.drain_events().len(), 1);
        // Around the zone: fine.
        assert!(e
            .admit(0, from, Vec3::new(0.0, 3.6, 1.5), TargetKind::Flight)
            .is_ok());
    }

    #[test]
    fn monitor_records_but_admits_soft_violations() {
        let mut e = env(EnvelopeMode::Monitor);
        let r = e.admit(
            5,
            Vec3::new(0.0, 1.0, 1.5),
            Vec3::new(4.0, 1.0, 1.5),
            TargetKind::Flight,
        );
        assert!(r.is_ok());
        let ev = e.drain_events();
        assert!(
            matches!(&ev[0].kind, EventKind::Envelope { mode, code, .. } if mode == "monitor" && code == "no_fly_zone")
        );
    }

    #[test]
    fn physical_limits_are_always_enforced() {
        let mut e = env(EnvelopeMode::Monitor);
        let v = e
            .admit(0, Vec3::ZERO, Vec3::new(5.9, 0.0, 1.0), TargetKind::Flight)
            .unwrap_err();
        assert_eq!(v.code, "geofence");
        let v = e
            .admit(0, Vec3::ZERO, Vec3::new(0.0, 0.0, 2.9), TargetKind::Flight)
            .unwrap_err();
        assert_eq!(v.code, "ceiling");
        assert_eq!(e.clamp_speed(0, 3.0), 1.5);
        // The soft floor does not apply to vertical (landing) targets.
        assert!(e
            .admit(
                0,
                Vec3::ZERO,
                Vec3::new(-1.0, 0.0, 0.0),
                TargetKind::Vertical
            )
            .is_ok());
        let mut e = env(EnvelopeMode::Enforce);
        let v = e
            .admit(0, Vec3::ZERO, Vec3::new(-1.0, 0.0, 0.1), TargetKind::Flight)
            .unwrap_err();
        assert_eq!(v.code, "altitude_floor");
    }
}
