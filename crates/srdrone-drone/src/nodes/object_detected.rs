//! `ObjectDetected`: condition — is an object of a class in view now?

use std::rc::Rc;

use srdrone_bt::{Condition, LeafCtx, NodeDecl, NodeError, PortDecl};
use srdrone_msg::CameraId;

use super::detect::{class_port, MIN_SCORE};
use crate::drone::DroneCtx;

/// The node ID.
pub const ID: &str = "ObjectDetected";

/// The declaration.
pub fn decl() -> NodeDecl {
    NodeDecl::condition(ID)
        .description(
            "Condition: SUCCESS when the latest (unblurred) frame of `camera` contains an object of \
             class `classtype`, else FAILURE. Never RUNNING; use it in ReactiveSequence/Fallback or as \
             a loop guard.",
        )
        .port(class_port(None))
        .port(
            PortDecl::input::<String>("camera")
                .description("Which camera: forward or down")
                .default_value("forward"),
        )
}

/// The node.
pub struct ObjectDetected {
    d: Rc<DroneCtx>,
}

impl ObjectDetected {
    /// A new instance.
    pub fn new(d: Rc<DroneCtx>) -> Self {
        ObjectDetected { d }
    }
}

impl Condition for ObjectDetected {
    fn check(&mut self, ctx: &mut LeafCtx<'_>) -> Result<bool, NodeError> {
        let class: String = ctx.get_input("classtype")?;
        let cam: String = ctx.get_input("camera")?;
        let camera = match cam.as_str() {
            "forward" => CameraId::Forward,
            "down" => CameraId::Down,
            other => {
                return Err(NodeError::custom(format!(
                    "camera must be `forward` or `down`, got `{other}`"
                )))
            }
        };
        Ok(match self.d.detections(camera, &class, MIN_SCORE, 0) {
            Some((_, dets, blurred)) => !blurred && !dets.is_empty(),
            None => false,
        })
    }
}
