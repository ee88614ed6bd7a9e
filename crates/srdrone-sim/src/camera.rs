//! Camera detection model: frustum, range, occlusion, apparent-size
//! detection probability, false positives, range-growing position noise and
//! motion blur. Deterministic: each (frame, object) draws from its own block
//! of the camera's random stream.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use srdrone_msg::{CameraId, Detection, Detections, Vec3};

use crate::params::CameraParams;
use crate::rng::{seek, SLOTS_PER_FRAME};
use crate::world::World;

/// The camera's pose in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Optical centre, m.
    pub origin: Vec3,
    /// Viewing direction (unit).
    pub forward: Vec3,
    /// Image right (unit).
    pub right: Vec3,
    /// Image up (unit).
    pub up: Vec3,
}

impl CameraPose {
    /// The pose of a camera with `params` on a vehicle at `p` with `yaw` (rad).
    pub fn new(params: &CameraParams, p: Vec3, yaw: f64) -> Self {
        let th = params.mount_pitch_deg.to_radians();
        let (s, c) = yaw.sin_cos();
        let forward = Vec3::new(th.cos() * c, th.cos() * s, th.sin());
        let right = Vec3::new(s, -c, 0.0);
        let up = right.cross(forward);
        CameraPose {
            origin: p + params.offset_m.body_to_world(yaw),
            forward,
            right,
            up,
        }
    }
}

/// One detection with its ground truth (index into [`World::targets`];
/// `None` for a false positive).
#[derive(Debug, Clone, PartialEq)]
pub struct TruthDetection {
    /// Target index.
    pub target: Option<usize>,
    /// The detection.
    pub detection: Detection,
}

/// Vehicle motion during the frame (truth), for motion blur.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Speed, m/s.
    pub speed: f64,
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

/// Distance from `o` (inside the room) along unit `d` to the room boundary.
fn room_exit(world: &World, o: Vec3, d: Vec3) -> f64 {
    let r = &world.room;
    let mut t = f64::INFINITY;
    for (oi, di, lo, hi) in [
        (o.x, d.x, r.min.x, r.max.x),
        (o.y, d.y, r.min.y, r.max.y),
        (o.z, d.z, r.min.z, r.max.z),
    ] {
        if di > 1e-12 {
            t = t.min((hi - oi) / di);
        } else if di < -1e-12 {
            t = t.min((lo - oi) / di);
        }
    }
    t.max(0.0)
}

/// Produces one camera frame.
#[allow(clippy::too_many_arguments)]
pub fn capture(
    world: &World,
    params: &CameraParams,
    camera: CameraId,
    pose: &CameraPose,
    motion: Motion,
    frame_index: u64,
    timestamp_us: u64,
    rng: &mut ChaCha8Rng,
) -> (Detections, Vec<TruthDetection>) {
    let blurred = motion.yaw_rate.abs() > params.blur_yaw_rate_deg_s.to_radians()
        || motion.speed > params.blur_speed_m_s;
    let mut out = Vec::new();
    if !blurred {
        let tan_h = (params.hfov_deg.to_radians() / 2.0).tan();
        let tan_v = (params.vfov_deg.to_radians() / 2.0).tan();
        let w = params.width_px as f64;
        let h = params.height_px as f64;
        let f_px = (w / 2.0) / tan_h;
        for (ti, t) in world.targets.iter().enumerate() {
            let rel = t.point - pose.origin;
            let df = rel.dot(pose.forward);
            if df <= 0.05 {
                continue;
            }
            let x = rel.dot(pose.right) / df;
            let y = rel.dot(pose.up) / df;
            if x.abs() > tan_h || y.abs() > tan_v {
                continue;
            }
            let d = rel.norm();
            if d > params.range_m {
                continue;
            }
            if world.occluded(pose.origin, t.point, t.object) {
                continue;
            }
            let h_px = f_px * t.size_m / d;
            let p = params.p_max / (1.0 + (-(h_px - params.h50_px) / params.h_slope_px).exp());
            seek(rng, frame_index, ti as u64);
            let u: f64 = rng.random();
            if u >= p {
                continue;
            }
            let sb = params.bearing_sigma_deg.to_radians();
            let dir = rel * (1.0 / d);
            let noisy = dir + pose.right * (sb * normal(rng)) + pose.up * (sb * normal(rng));
            let noisy = noisy * (1.0 / noisy.norm());
            let range = (d * (1.0 + params.range_sigma_frac * normal(rng))).max(0.05);
            let score = (p + 0.03 * normal(rng)).clamp(0.05, 1.0);
            let cx = w / 2.0 + f_px * x;
            let cy = h / 2.0 - f_px * y;
            let half = h_px / 2.0;
            out.push(TruthDetection {
                target: Some(ti),
                detection: Detection {
                    class_name: t.class_name.to_string(),
                    score,
                    bbox_px: [
                        (cx - half).clamp(0.0, w),
                        (cy - half).clamp(0.0, h),
                        (cx + half).clamp(0.0, w),
                        (cy + half).clamp(0.0, h),
                    ],
                    position: pose.origin + noisy * range,
                    range_m: range,
                    // The outline's perspective gives the normal up to 180°;
                    // the error grows with the viewing angle and range.
                    yaw_deg: t.yaw_deg.map(|y| {
                        let e = params.bearing_sigma_deg * (2.0 + d) * normal(rng);
                        srdrone_msg::wrap_180(y + e)
                    }),
                },
            });
        }
        // False positives: Poisson count by inverse CDF.
        let lambda = params.false_positives_per_frame;
        if lambda > 0.0 {
            seek(rng, frame_index, (SLOTS_PER_FRAME - 1) as u64);
            let u: f64 = rng.random();
            let mut k = 0u32;
            let mut pk = (-lambda).exp();
            let mut cdf = pk;
            while u > cdf && k < 8 {
                k += 1;
                pk *= lambda / k as f64;
                cdf += pk;
            }
            for _ in 0..k {
                let ci = rng.random_range(0..params.false_positive_classes.len());
                let x = rng.random_range(-tan_h..tan_h);
                let y = rng.random_range(-tan_v..tan_v);
                let dir = pose.forward + pose.right * x + pose.up * y;
                let dir = dir * (1.0 / dir.norm());
                // Free space: stay inside the room.
                let max_depth = params.range_m.min(room_exit(world, pose.origin, dir));
                let depth = rng.random_range(0.0..1.0) * (max_depth - 0.5).max(0.0) + 0.5;
                if max_depth < 0.5 {
                    continue;
                }
                let score = rng.random_range(0.3..0.6);
                let (cx, cy) = (w / 2.0 + f_px * x, h / 2.0 - f_px * y);
                let half = rng.random_range(5.0..30.0);
                out.push(TruthDetection {
                    target: None,
                    detection: Detection {
                        class_name: params.false_positive_classes[ci].clone(),
                        score,
                        bbox_px: [
                            (cx - half).clamp(0.0, w),
                            (cy - half).clamp(0.0, h),
                            (cx + half).clamp(0.0, w),
                            (cy + half).clamp(0.0, h),
                        ],
                        position: pose.origin + dir * depth,
                        range_m: depth,
                        yaw_deg: None,
                    },
                });
            }
        }
    }
    let dets = Detections {
        timestamp_us,
        camera,
        objects: out.iter().map(|t| t.detection.clone()).collect(),
        blurred,
    };
    (dets, out)
}
