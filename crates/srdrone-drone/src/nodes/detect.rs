//! The shared behaviour of the detector nodes: watch one camera for an
//! object class during an observation window, reject blurred frames,
//! average the sightings of the best object, write the outputs and record
//! the observation.

use srdrone_bt::{LeafCtx, NodeError, PortDecl};
use srdrone_msg::{CameraId, Detection, Observation, Vec3};

use super::common::{Act, DroneAction, Step};
use crate::types::{ObjData, ObjsData3D, Position3D};

/// Name of the observation-window port of detectors.
pub const WINDOW_PORT: &str = "timeout_s";
/// Name of the class port.
pub const CLASS_PORT: &str = "classtype";
/// Minimum detector score.
pub const MIN_SCORE: f64 = 0.5;
/// Frames with a sighting after which the detector finishes early.
pub const FRAMES_WANTED: usize = 5;

/// The observation-window port with `default_s`.
pub fn window_port(default_s: f64) -> PortDecl {
    PortDecl::input::<f64>(WINDOW_PORT)
        .description("Observation window: FAIL (code `no_detection`) when the object is not seen within this time; blurred frames (fast turn or motion) do not count")
        .unit("s")
        .range(0.0, 60.0)
        .default_value(format!("{default_s}"))
}

/// Output port of `ForwardDetectFrame`: a point before the opening on the
/// drone's side, on the frame's normal.
pub const APPROACH_PORT: &str = "FrameApproach";
/// Output port of `ForwardDetectFrame`: a point past the opening, on the
/// frame's normal.
pub const EXIT_PORT: &str = "FrameExit";
/// Distance of the approach point before the opening, m.
pub const APPROACH_M: f64 = 1.0;
/// Distance of the exit point past the opening, m.
pub const EXIT_M: f64 = 1.0;

/// The class port.
pub fn class_port(default: Option<&str>) -> PortDecl {
    let p = PortDecl::input::<String>(CLASS_PORT)
        .description("Object class to detect: balloon, frame, landing_mark, cylinder or box");
    match default {
        Some(d) => p.default_value(d),
        None => p,
    }
}

/// Where a detector writes its result.
#[derive(Debug, Clone, Copy)]
pub enum Outputs {
    /// `ObjData` port and position port.
    Obj2D {
        /// ObjData port.
        data: &'static str,
        /// Position3D port.
        position: &'static str,
    },
    /// `ObjsData3D` port and position port.
    Obj3D {
        /// ObjsData3D port.
        data: &'static str,
        /// Position3D port.
        position: &'static str,
    },
    /// Position port only.
    Position(&'static str),
}

/// A detector.
#[derive(Debug)]
pub struct Detector {
    id: &'static str,
    camera: CameraId,
    fixed_class: Option<&'static str>,
    outputs: Outputs,
    class: String,
    window_us: u64,
    t0: u64,
    last_frame: u64,
    frames: u32,
    blurred: u32,
    sightings: Vec<Detection>,
    frames_with: usize,
}

impl Detector {
    /// A detector node `id` on `camera`; `fixed_class` when the node has no
    /// `classtype` port.
    pub fn new(
        id: &'static str,
        camera: CameraId,
        fixed_class: Option<&'static str>,
        outputs: Outputs,
    ) -> Self {
        Detector {
            id,
            camera,
            fixed_class,
            outputs,
            class: String::new(),
            window_us: 0,
            t0: 0,
            last_frame: 0,
            frames: 0,
            blurred: 0,
            sightings: Vec::new(),
            frames_with: 0,
        }
    }

    fn poll(&mut self, act: &Act<'_>) {
        if let Some((t, dets, blurred)) =
            act.d
                .detections(self.camera, &self.class, MIN_SCORE, self.last_frame)
        {
            self.last_frame = t;
            self.frames += 1;
            if blurred {
                self.blurred += 1;
            } else if !dets.is_empty() {
                self.frames_with += 1;
                self.sightings.extend(dets);
            }
        }
    }

    fn finish(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let best = self
            .sightings
            .iter()
            .max_by(|a, b| a.score.total_cmp(&b.score))
            .cloned();
        let Some(best) = best else {
            let cam = match self.camera {
                CameraId::Forward => "forward",
                CameraId::Down => "down",
            };
            let mut why = format!(
                "no {} detected by the {cam} camera within {:.1} s ({} frames",
                self.class,
                self.window_us as f64 * 1e-6,
                self.frames
            );
            if self.blurred > 0 {
                why.push_str(&format!(
                    ", {} blurred because the drone was turning or moving fast",
                    self.blurred
                ));
            }
            why.push(')');
            return Ok(Step::Fail("no_detection", why));
        };
        // Average the sightings of the same object (within 0.5 m of the best).
        let near: Vec<&Detection> = self
            .sightings
            .iter()
            .filter(|d| d.position.dist(best.position) < 0.5)
            .collect();
        let n = near.len() as f64;
        let mean = near
            .iter()
            .fold(Vec3::ZERO, |acc, d| acc + d.position)
            .scale(1.0 / n);
        let score = near.iter().map(|d| d.score).sum::<f64>() / n;
        let pos = Position3D::from(mean);
        act.observations.push(Observation {
            camera: self.camera,
            class_name: self.class.clone(),
            position: mean,
            score,
        });
        act.note("observed", srdrone_bt::PortValue::to_port_string(&pos));
        let set_pos = |ctx: &mut LeafCtx<'_>, port: &str| -> Result<(), NodeError> {
            if ctx.has_input(port) {
                ctx.set_output(port, pos)?;
            }
            Ok(())
        };
        match self.outputs {
            Outputs::Obj2D { data, position } => {
                if ctx.has_input(data) {
                    ctx.set_output(
                        data,
                        ObjData {
                            class_name: self.class.clone(),
                            score,
                            left_top: [best.bbox_px[0], best.bbox_px[1]],
                            right_bottom: [best.bbox_px[2], best.bbox_px[3]],
                            coordinates: pos,
                        },
                    )?;
                }
                set_pos(ctx, position)?;
            }
            Outputs::Obj3D { data, position } => {
                // Oriented objects (frames): points on the opening's normal,
                // before it on the drone's side and past it.
                let yaws: Vec<f64> = near.iter().filter_map(|d| d.yaw_deg).collect();
                if !yaws.is_empty() {
                    // Average axes (mod 180°) by doubling the angles.
                    let (sx, sy) = yaws.iter().fold((0.0, 0.0), |(x, y), a| {
                        let r = (2.0 * a).to_radians();
                        (x + r.cos(), y + r.sin())
                    });
                    let axis = sy.atan2(sx) / 2.0;
                    let mut nrm = Vec3::new(axis.cos(), axis.sin(), 0.0);
                    let here = act.d.position();
                    if (here - mean).dot(nrm) > 0.0 {
                        nrm = -nrm;
                    }
                    // `nrm` now points from the drone's side through the opening.
                    let approach = mean - nrm * APPROACH_M;
                    let exit = mean + nrm * EXIT_M;
                    act.note(
                        "normal_yaw_deg",
                        format!("{:.1}", nrm.y.atan2(nrm.x).to_degrees()),
                    );
                    for (port, p) in [(APPROACH_PORT, approach), (EXIT_PORT, exit)] {
                        if ctx.has_input(port) {
                            ctx.set_output(port, Position3D::from(p))?;
                        }
                    }
                }
                if ctx.has_input(data) {
                    ctx.set_output(
                        data,
                        ObjsData3D {
                            class_name: self.class.clone(),
                            x: mean.x,
                            y: mean.y,
                            z: mean.z,
                            score,
                        },
                    )?;
                }
                set_pos(ctx, position)?;
            }
            Outputs::Position(p) => set_pos(ctx, p)?,
        }
        Ok(Step::Success)
    }
}

impl DroneAction for Detector {
    const HAS_TIMEOUT: bool = false;

    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        self.class = match self.fixed_class {
            Some(c) => c.to_string(),
            None => act.input::<String>(ctx, CLASS_PORT)?,
        };
        if self.class.trim().is_empty() {
            return Ok(Step::Fail("bad_input", "classtype is empty".into()));
        }
        let w: f64 = act.input(ctx, WINDOW_PORT)?;
        if !(w.is_finite() && w >= 0.0) {
            return Ok(Step::Fail(
                "bad_input",
                format!("timeout_s must be ≥ 0, got {w}"),
            ));
        }
        self.window_us = (w * 1e6) as u64;
        self.t0 = act.d.time_us();
        // Frames taken during the last control period count.
        self.last_frame = self.t0.saturating_sub(1);
        self.frames = 0;
        self.blurred = 0;
        self.frames_with = 0;
        self.sightings.clear();
        if act
            .d
            .vehicle
            .borrow()
            .latest_detections(self.camera)
            .is_none()
            && act.d.vehicle.borrow().time_us() > 100_000
        {
            return Ok(Step::Fail(
                "no_camera",
                format!("{}: the vehicle has no {:?} camera", self.id, self.camera),
            ));
        }
        self.running(ctx, act)
    }

    fn running(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        self.poll(act);
        let elapsed = act.d.time_us().saturating_sub(self.t0);
        if self.frames_with >= FRAMES_WANTED || elapsed >= self.window_us {
            return self.finish(ctx, act);
        }
        Ok(Step::Running)
    }

    fn stop(&mut self, _d: &crate::drone::DroneCtx) {}
}
