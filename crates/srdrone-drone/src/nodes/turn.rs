//! The shared behaviour of `TurnLeft`, `TurnRight` and `SetYawAngle`:
//! hold position and turn to a yaw.

use srdrone_bt::{LeafCtx, NodeError};
use srdrone_msg::{wrap_pi, Vec3};

use super::common::{require_airborne, Act, DroneAction, MotionGoal, Step};
use crate::envelope::TargetKind;
use crate::types::Distance;

/// How the yaw target is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum YawRule {
    /// Relative, degrees added (left, +1) or subtracted (right, -1).
    Relative(f64),
    /// Absolute degrees.
    Absolute,
}

/// A turn node.
#[derive(Debug)]
pub struct Turn {
    id: &'static str,
    port: &'static str,
    rule: YawRule,
    goal: MotionGoal,
}

impl Turn {
    /// A turn of node `id` reading `port` with `rule`.
    pub fn new(id: &'static str, port: &'static str, rule: YawRule) -> Self {
        Turn {
            id,
            port,
            rule,
            goal: MotionGoal::new(Vec3::ZERO, 0.0),
        }
    }
}

impl DroneAction for Turn {
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        let deg = match self.rule {
            YawRule::Relative(_) => act.input::<f64>(ctx, self.port)?,
            YawRule::Absolute => act.input::<Distance>(ctx, self.port)?.x,
        };
        if !deg.is_finite() {
            return Ok(Step::Fail(
                "bad_input",
                format!("{} must be a finite angle", self.port),
            ));
        }
        if let Some(s) = require_airborne(act.d, self.id) {
            return Ok(s);
        }
        let (p, yaw) = act.d.reference_pose();
        let target_yaw = match self.rule {
            YawRule::Relative(sign) => wrap_pi(yaw + sign * deg.to_radians()),
            YawRule::Absolute => wrap_pi(deg.to_radians()),
        };
        act.note("target_yaw_deg", format!("{:.1}", target_yaw.to_degrees()));
        self.goal = MotionGoal::new(p, target_yaw);
        self.goal.tol_xy = 0.15;
        self.goal.tol_z = 0.15;
        self.goal.tol_yaw = 2f64.to_radians();
        Ok(self.goal.command(act.d, TargetKind::Flight))
    }

    fn running(&mut self, _ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError> {
        // Also wait until the yaw rate has dropped (10°/s) so a detector
        // right after the turn sees a steady image.
        Ok(
            if self.goal.reached(act.d) && act.d.yaw_rate().abs() < 10f64.to_radians() {
                Step::Success
            } else {
                Step::Running
            },
        )
    }
}
