//! The checks every flight must pass: no collision or crash, no geofence
//! breach.

use srdrone_msg::EventKind;

use super::{Criterion, CriterionResult, OracleContext};
use crate::geom::{fmt_nwu, fmt_t};

/// How far below the floor an airborne position *estimate* (no ground
/// truth, as from a real vehicle) may read before it counts as leaving the
/// room, m: an EKF's height and an autopilot's landed state disagree by
/// this much around takeoff and touchdown.
pub const FLOOR_ESTIMATE_TOLERANCE_M: f64 = 0.15;

/// No collision event and no crash.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoCollision;

/// No geofence-breach event, and every sample inside the world's room
/// (with [`super::OracleParams::geofence_tolerance_m`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct InsideGeofence;

impl Criterion for NoCollision {
    fn kind(&self) -> &'static str {
        "no_collision"
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let log = ctx.log();
        for e in &log.events {
            if let EventKind::Collision {
                object,
                point,
                speed_m_s,
            } = &e.kind
            {
                return CriterionResult::fail(
                    "no_collision",
                    format!(
                        "collided with {object} at {} at t={} ({:.1} m/s)",
                        fmt_nwu(*point),
                        fmt_t(e.t_us),
                        speed_m_s
                    ),
                    Some(e.t_us),
                );
            }
        }
        if let Some(end) = log.end.as_ref().filter(|e| e.crashed) {
            return CriterionResult::fail(
                "no_collision",
                format!("crashed at t={}: {}", fmt_t(end.t_us), end.reason),
                Some(end.t_us),
            );
        }
        CriterionResult::pass("no_collision", "no collision", None)
    }
}

impl Criterion for InsideGeofence {
    fn kind(&self) -> &'static str {
        "inside_geofence"
    }

    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult {
        let log = ctx.log();
        for e in &log.events {
            if let EventKind::GeofenceBreach { position } = &e.kind {
                return CriterionResult::fail(
                    "inside_geofence",
                    format!(
                        "left the geofence at {} at t={}",
                        fmt_nwu(*position),
                        fmt_t(e.t_us)
                    ),
                    Some(e.t_us),
                );
            }
        }
        let room = log.header.world.room;
        let tol = ctx.params.geofence_tolerance_m;
        for s in &ctx.view.samples {
            let p = s.p;
            let out = p.x < room.min.x - tol
                || p.x > room.max.x + tol
                || p.y < room.min.y - tol
                || p.y > room.max.y + tol
                || p.z > room.max.z + tol
                // On the ground an estimate a few cm below the floor is
                // localisation noise, and so it is in the air, where an
                // autopilot's landed state lags its position (a real
                // vehicle's log has no truth): estimates get
                // [`FLOOR_ESTIMATE_TOLERANCE_M`]. Hitting the floor in flight
                // is a collision event.
                || (s.airborne
                    && p.z
                        < room.min.z
                            - if s.truth {
                                tol
                            } else {
                                tol.max(FLOOR_ESTIMATE_TOLERANCE_M)
                            });
            if out {
                return CriterionResult::fail(
                    "inside_geofence",
                    format!(
                        "left the room at {} at t={} (room x {}..{}, y {}..{}, z {}..{})",
                        fmt_nwu(p),
                        fmt_t(s.t_us),
                        room.min.x,
                        room.max.x,
                        room.min.y,
                        room.max.y,
                        room.min.z,
                        room.max.z
                    ),
                    Some(s.t_us),
                );
            }
        }
        CriterionResult::pass("inside_geofence", "stayed inside the geofence", None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use crate::oracle::{check, OracleParams};
    use srdrone_msg::{SuccessCriterion, Vec3};

    #[test]
    fn collision_crash_and_geofence() {
        let t = task(vec![]);
        let mut l = log(vec![]);
        fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        assert!(NoCollision.check(&ctx).passed);
        assert!(InsideGeofence.check(&ctx).passed);
        event(
            &mut l,
            400_000,
            EventKind::Collision {
                object: "box-1".into(),
                point: Vec3::new(0.7, 0.0, 1.0),
                speed_m_s: 1.2,
            },
        );
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        let r = NoCollision.check(&ctx);
        assert!(
            !r.passed
                && r.reason == "collided with box-1 at NWU(0.70, 0.00, 1.00) at t=0.4 s (1.2 m/s)",
            "{}",
            r.reason
        );

        let mut l = log(vec![]);
        fly(
            &mut l,
            &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 3.4]],
            1.0,
        );
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        let r = InsideGeofence.check(&ctx);
        assert!(
            !r.passed && r.reason.starts_with("left the room at NWU(0.00, 0.00, 3.0"),
            "{}",
            r.reason
        );
    }

    /// A real vehicle's estimate (no truth) dips a few cm below the floor
    /// around takeoff and touchdown, whatever its landed state says: noise,
    /// not a breach. Well below the floor in the air is one, and so is any
    /// true position below the floor.
    #[test]
    fn estimate_below_the_floor_is_noise_up_to_a_margin() {
        use srdrone_msg::LandedState;
        let t = task(vec![]);
        let dip = |l: &mut srdrone_msg::FlightLog, t_us: u64, z: f64, truth: bool| {
            push(l, t_us, Vec3::new(0.0, 0.0, z), 0.0, Vec3::ZERO);
            let s = l.telemetry.last_mut().unwrap();
            if !truth {
                s.truth = None;
            }
            s.landed = LandedState::InAir;
        };
        let mut l = log(vec![]);
        fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
        dip(&mut l, 2_000_000, -0.09, false);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        let r = InsideGeofence.check(&ctx);
        assert!(r.passed, "{}", r.reason);
        dip(&mut l, 2_020_000, -0.3, false);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        assert!(!InsideGeofence.check(&ctx).passed);
        let mut l = log(vec![]);
        fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
        dip(&mut l, 2_000_000, -0.09, true);
        let ctx = OracleContext::new(&t, &l, OracleParams::default());
        assert!(!InsideGeofence.check(&ctx).passed, "truth has no margin");
    }

    #[test]
    fn verdict_combines_task_and_safety() {
        let t = task(vec![SuccessCriterion::Reach {
            point: [1.0, 0.0],
            tolerance_m: 0.3,
            z: None,
        }]);
        let mut l = log(vec![]);
        fly(
            &mut l,
            &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 1.0]],
            1.0,
        );
        end(&mut l);
        let v = check(&t, &l);
        assert!(v.success, "{}", v.reason);
        assert_eq!(v.criteria.len(), 3);
        l.end.as_mut().unwrap().crashed = true;
        l.end.as_mut().unwrap().reason = "motor failure".into();
        let v = check(&t, &l);
        assert!(!v.success);
        assert!(v.reason.starts_with("crashed at t="), "{}", v.reason);
    }
}
