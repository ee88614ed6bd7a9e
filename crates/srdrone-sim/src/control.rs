//! The flight controller: a jerk-limited trajectory smoother feeding a
//! PX4-style cascaded position → velocity → acceleration → thrust-vector
//! controller, and the yaw controller. Pure structs with `update`, no I/O.

#![allow(clippy::needless_range_loop)] // fixed-size axis loops read best indexed

use srdrone_msg::{wrap_pi, Vec3};

use crate::params::SimParams;

/// What the smoother tracks on one axis group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SmootherGoal<T> {
    /// Go to a position with at most this speed (m/s).
    Position {
        /// Target.
        target: T,
        /// Speed limit, m/s.
        speed: f64,
    },
    /// Fly at a velocity.
    Velocity(T),
}

/// Limits of one smoother.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmootherLimits {
    /// Acceleration limit (positive direction for 1-D), m/s².
    pub acc: f64,
    /// Acceleration limit in the negative direction (1-D only), m/s².
    pub acc_neg: f64,
    /// Jerk limit, m/s³.
    pub jerk: f64,
}

/// Velocity time constant of the smoother, s.
const SMOOTH_TAU_S: f64 = 0.3;
/// Final-approach gain (speed per metre of remaining distance), 1/s.
const APPROACH_GAIN: f64 = 1.5;
/// Look-ahead for the velocity response of the smoother, s.
const LAG_S: f64 = 0.3;
/// Fraction of the acceleration limit used on the braking curve.
const BRAKE_FRACTION: f64 = 0.5;

/// A jerk- and acceleration-limited reference generator over `N` axes
/// (N = 2 for the horizontal plane, 1 for height). It produces a smooth
/// (position, velocity, acceleration) reference that approaches a position
/// target without overshoot or follows a velocity target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Smoother<const N: usize> {
    /// Reference position.
    pub pos: [f64; N],
    /// Reference velocity.
    pub vel: [f64; N],
    /// Reference acceleration.
    pub acc: [f64; N],
}

fn norm<const N: usize>(v: &[f64; N]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl<const N: usize> Smoother<N> {
    /// A smoother at rest at `pos`.
    pub fn at(pos: [f64; N], vel: [f64; N]) -> Self {
        Smoother {
            pos,
            vel,
            acc: [0.0; N],
        }
    }

    /// Advances the reference by `dt` seconds towards `goal`.
    pub fn update(&mut self, goal: SmootherGoal<[f64; N]>, lim: SmootherLimits, dt: f64) {
        let v_des: [f64; N] = match goal {
            SmootherGoal::Position { target, speed } => {
                let mut e = [0.0; N];
                for i in 0..N {
                    e[i] = target[i] - self.pos[i];
                }
                let d = norm(&e);
                // Distance left once the velocity response has caught up.
                // Predicted over the time the jerk limit needs to take the
                // current acceleration back, plus the velocity lag.
                let v_al: f64 = (0..N).map(|i| self.vel[i] * e[i]).sum::<f64>() / d.max(1e-9);
                let a_al: f64 = (0..N).map(|i| self.acc[i] * e[i]).sum::<f64>() / d.max(1e-9);
                let t_look = LAG_S + a_al.max(0.0) / lim.jerk;
                let ahead = v_al.max(0.0) * t_look + 0.5 * a_al.max(0.0) * t_look * t_look;
                let d_pred = (d - ahead).max(0.0);
                if d < 1e-9 {
                    [0.0; N]
                } else {
                    // Braking acceleration available towards the target.
                    let a_b = if N == 1 && e[0] < 0.0 {
                        lim.acc_neg
                    } else {
                        lim.acc
                    } * BRAKE_FRACTION;
                    let mag = speed
                        .min((2.0 * a_b * d_pred).sqrt())
                        .min(APPROACH_GAIN * d_pred)
                        .max(0.0);
                    let mut v = [0.0; N];
                    for i in 0..N {
                        v[i] = e[i] / d * mag;
                    }
                    v
                }
            }
            SmootherGoal::Velocity(v) => v,
        };
        let mut a_des = [0.0; N];
        let mut dv = [0.0; N];
        for i in 0..N {
            dv[i] = v_des[i] - self.vel[i];
            a_des[i] = dv[i] / SMOOTH_TAU_S;
        }
        // Never more acceleration than the jerk limit can take back before
        // the velocity error closes (no velocity overshoot).
        let dvn = norm(&dv);
        let a_jerk = (2.0 * lim.jerk * dvn).sqrt();
        let an0 = norm(&a_des);
        if an0 > a_jerk && an0 > 0.0 {
            for a in a_des.iter_mut() {
                *a *= a_jerk / an0;
            }
        }
        // Acceleration limit.
        let a_lim = if N == 1 && a_des[0] < 0.0 {
            lim.acc_neg
        } else {
            lim.acc
        };
        let an = norm(&a_des);
        if an > a_lim {
            for a in a_des.iter_mut() {
                *a *= a_lim / an;
            }
        }
        // Jerk limit.
        let mut da = [0.0; N];
        for i in 0..N {
            da[i] = a_des[i] - self.acc[i];
        }
        let dn = norm(&da);
        let dmax = lim.jerk * dt;
        if dn > dmax {
            for d in da.iter_mut() {
                *d *= dmax / dn;
            }
        }
        for i in 0..N {
            self.acc[i] += da[i];
            self.vel[i] += self.acc[i] * dt;
            self.pos[i] += self.vel[i] * dt;
        }
    }

    /// Keeps the reference within `max_err` of the vehicle position `p`.
    pub fn constrain(&mut self, p: [f64; N], max_err: f64) {
        let mut e = [0.0; N];
        for i in 0..N {
            e[i] = self.pos[i] - p[i];
        }
        let d = norm(&e);
        if d > max_err {
            for i in 0..N {
                self.pos[i] = p[i] + e[i] * max_err / d;
            }
        }
    }
}

/// The cascaded position controller (PX4 `PositionControl`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PositionControl {
    vel_int: Vec3,
}

/// The reference the position controller tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Position, m.
    pub pos: Vec3,
    /// Velocity feed-forward, m/s.
    pub vel: Vec3,
    /// Acceleration feed-forward, m/s².
    pub acc: Vec3,
}

impl PositionControl {
    /// Clears the integrators.
    pub fn reset(&mut self) {
        self.vel_int = Vec3::ZERO;
    }

    /// One controller update: returns the commanded specific thrust vector
    /// (world frame, m/s², pointing up when hovering).
    ///
    /// `p`, `v`: estimated position and velocity; `vel_dot`: measured
    /// acceleration (for the D term).
    pub fn update(
        &mut self,
        prm: &SimParams,
        p: Vec3,
        v: Vec3,
        vel_dot: Vec3,
        r: &Reference,
        dt: f64,
    ) -> Vec3 {
        let g = prm.gravity_m_s2;
        // 1. Position P with velocity feed-forward, clamped to the limits.
        let mut vel_sp = Vec3::new(
            prm.xy_p * (r.pos.x - p.x) + r.vel.x,
            prm.xy_p * (r.pos.y - p.y) + r.vel.y,
            prm.z_p * (r.pos.z - p.z) + r.vel.z,
        );
        let vxy = vel_sp.norm_xy();
        if vxy > prm.xy_vel_max_m_s {
            let k = prm.xy_vel_max_m_s / vxy;
            vel_sp.x *= k;
            vel_sp.y *= k;
        }
        vel_sp.z = vel_sp.z.clamp(-prm.z_vel_max_dn_m_s, prm.z_vel_max_up_m_s);
        // 2. Velocity PID to an acceleration.
        let ev = vel_sp - v;
        let acc_sp = Vec3::new(
            prm.xy_vel_p * ev.x + self.vel_int.x - prm.xy_vel_d * vel_dot.x + r.acc.x,
            prm.xy_vel_p * ev.y + self.vel_int.y - prm.xy_vel_d * vel_dot.y + r.acc.y,
            prm.z_vel_p * ev.z + self.vel_int.z - prm.z_vel_d * vel_dot.z + r.acc.z,
        );
        // 3. Thrust vector with vertical priority and tilt limit.
        let f_max = prm.thrust_to_weight * g * prm.thr_max;
        let f_min = prm.thrust_to_weight * g * prm.thr_min;
        let fz_raw = acc_sp.z + g;
        let fz = fz_raw.clamp(f_min, f_max);
        let tilt = prm.tilt_max_deg.to_radians();
        let h_max = (fz * tilt.tan()).min((f_max * f_max - fz * fz).max(0.0).sqrt());
        let mut fx = acc_sp.x;
        let mut fy = acc_sp.y;
        let h = (fx * fx + fy * fy).sqrt();
        let sat_xy = h > h_max;
        if sat_xy {
            fx *= h_max / h;
            fy *= h_max / h;
        }
        // Anti-windup: integrate only while not saturated in that direction.
        let sat_z = (fz_raw > f_max && ev.z > 0.0) || (fz_raw < f_min && ev.z < 0.0);
        if !sat_z {
            self.vel_int.z = (self.vel_int.z + prm.z_vel_i * ev.z * dt).clamp(-g * 0.5, g * 0.5);
        }
        if !sat_xy {
            self.vel_int.x = (self.vel_int.x + prm.xy_vel_i * ev.x * dt).clamp(-3.0, 3.0);
            self.vel_int.y = (self.vel_int.y + prm.xy_vel_i * ev.y * dt).clamp(-3.0, 3.0);
        }
        Vec3::new(fx, fy, fz)
    }
}

/// Yaw controller: a yaw-rate command from a yaw or yaw-rate target.
pub fn yaw_rate_command(
    prm: &SimParams,
    yaw: f64,
    yaw_sp: Option<f64>,
    rate_sp: Option<f64>,
) -> f64 {
    let max_abs = prm.yaw_rate_max_deg_s.to_radians();
    match (yaw_sp, rate_sp) {
        (Some(target), _) => {
            let lim = prm.yaw_rate_auto_max_deg_s.to_radians().min(max_abs);
            (prm.yaw_p * wrap_pi(target - yaw)).clamp(-lim, lim)
        }
        (None, Some(r)) => r.clamp(-max_abs, max_abs),
        (None, None) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIM: SmootherLimits = SmootherLimits {
        acc: 3.0,
        acc_neg: 3.0,
        jerk: 4.0,
    };

    #[test]
    fn smoother_reaches_target_without_overshoot() {
        let mut s = Smoother::<2>::at([0.0, 0.0], [0.0, 0.0]);
        let mut max_x: f64 = 0.0;
        for _ in 0..500 {
            s.update(
                SmootherGoal::Position {
                    target: [3.0, 0.0],
                    speed: 2.0,
                },
                LIM,
                0.02,
            );
            max_x = max_x.max(s.pos[0]);
            assert!(norm(&s.vel) <= 2.0 * 1.02, "{:?}", s.vel);
        }
        assert!((s.pos[0] - 3.0).abs() < 0.01, "{:?}", s.pos);
        assert!(max_x < 3.05, "overshoot {max_x}");
    }

    #[test]
    fn smoother_follows_velocity() {
        let mut s = Smoother::<1>::at([0.0], [0.0]);
        for _ in 0..200 {
            s.update(SmootherGoal::Velocity([-0.7]), LIM, 0.02);
        }
        assert!((s.vel[0] + 0.7).abs() < 1e-3);
    }

    #[test]
    fn yaw_command_limits() {
        let p = SimParams::default();
        let r = yaw_rate_command(&p, 0.0, Some(3.0), None);
        assert!((r - 60f64.to_radians()).abs() < 1e-9);
        let r = yaw_rate_command(&p, 0.0, None, Some(10.0));
        assert!((r - 200f64.to_radians()).abs() < 1e-9);
        // Shortest way round.
        let r = yaw_rate_command(&p, 170f64.to_radians(), Some(-170f64.to_radians()), None);
        assert!(r > 0.0);
    }
}
