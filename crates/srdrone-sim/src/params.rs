//! Simulator parameters with their PX4 names and defaults.

use serde::{Deserialize, Serialize};
use srdrone_msg::Vec3;

use crate::error::SimError;

/// All simulator parameters. `Default` is the indoor research quad of the
/// reference (≈ 1.5 kg Iris-class, PX4 `mc_pos_control` defaults, LIO-grade
/// localisation, light indoor air movement). Units are in the names; PX4
/// parameter names are given where one exists.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimParams {
    /// Physics rate, Hz (default 250; dt 4 ms). Must be a multiple of `control_hz`.
    pub physics_hz: u32,
    /// Position-controller, estimator and telemetry rate, Hz (default 50).
    pub control_hz: u32,
    /// Vehicle mass, kg (default 1.5, Iris).
    pub mass_kg: f64,
    /// Collision sphere radius, m (default 0.30: 0.47 m frame plus props).
    /// Also the growth of no-fly zones for enter/exit events.
    pub radius_m: f64,
    /// Thrust-to-weight ratio (default 2.0; hover thrust 0.5 = MPC_THR_HOVER).
    pub thrust_to_weight: f64,
    /// Gravity, m/s² (default 9.80665).
    pub gravity_m_s2: f64,
    /// Linear drag on the air-relative velocity, N·s/m per axis (default 0.3).
    pub drag_n_s_m: f64,
    /// Lag of the thrust vector (attitude loop), s (default 0.1).
    pub thrust_tau_s: f64,
    /// Lag of the yaw rate, s (default 0.1).
    pub yaw_tau_s: f64,
    /// MPC_XY_VEL_MAX, absolute horizontal speed limit, m/s (default 12).
    pub xy_vel_max_m_s: f64,
    /// MPC_Z_VEL_MAX_UP, climb limit, m/s (default 3).
    pub z_vel_max_up_m_s: f64,
    /// MPC_Z_VEL_MAX_DN, descent limit, m/s (default 1.5).
    pub z_vel_max_dn_m_s: f64,
    /// Horizontal cruise speed of the trajectory smoother when a position
    /// setpoint carries no speed, m/s (default 2.0, indoor skill speed).
    pub xy_cruise_m_s: f64,
    /// Climb speed of the smoother without a given speed, m/s (default 1.5).
    pub z_cruise_up_m_s: f64,
    /// Descent speed of the smoother without a given speed, m/s (default 1.0).
    pub z_cruise_dn_m_s: f64,
    /// MPC_ACC_HOR, smoother horizontal acceleration, m/s² (default 3).
    pub acc_hor_m_s2: f64,
    /// MPC_ACC_UP_MAX, smoother upward acceleration, m/s² (default 4).
    pub acc_up_m_s2: f64,
    /// MPC_ACC_DOWN_MAX, smoother downward acceleration, m/s² (default 3).
    pub acc_down_m_s2: f64,
    /// MPC_JERK_AUTO, smoother jerk, m/s³ (default 4).
    pub jerk_m_s3: f64,
    /// MPC_TILTMAX_AIR, tilt limit, degrees (default 35 for indoor flight; PX4 45).
    pub tilt_max_deg: f64,
    /// MPC_THR_MIN, minimum normalised thrust in the air (default 0.12).
    pub thr_min: f64,
    /// MPC_THR_MAX, maximum normalised thrust (default 1.0).
    pub thr_max: f64,
    /// MPC_XY_P, horizontal position gain, 1/s (default 0.95).
    pub xy_p: f64,
    /// MPC_Z_P, vertical position gain, 1/s (default 1.0).
    pub z_p: f64,
    /// MPC_XY_VEL_P_ACC (default 1.8).
    pub xy_vel_p: f64,
    /// MPC_XY_VEL_I_ACC (default 0.4).
    pub xy_vel_i: f64,
    /// MPC_XY_VEL_D_ACC (default 0.2).
    pub xy_vel_d: f64,
    /// MPC_Z_VEL_P_ACC (default 4.0).
    pub z_vel_p: f64,
    /// MPC_Z_VEL_I_ACC (default 2.0).
    pub z_vel_i: f64,
    /// MPC_Z_VEL_D_ACC (default 0.0).
    pub z_vel_d: f64,
    /// MPC_XY_ERR_MAX, how far the smoothed reference may run ahead of the
    /// vehicle, m (default 2.0).
    pub xy_err_max_m: f64,
    /// MC_YAW_P, yaw-angle gain, 1/s (default 2.8).
    pub yaw_p: f64,
    /// MPC_YAWRAUTO_MAX, yaw-rate limit when tracking a yaw angle, °/s (default 60).
    pub yaw_rate_auto_max_deg_s: f64,
    /// MC_YAWRATE_MAX, absolute yaw-rate limit, °/s (default 200).
    pub yaw_rate_max_deg_s: f64,
    /// MPC_TKO_SPEED, takeoff climb speed, m/s (default 1.5).
    pub takeoff_speed_m_s: f64,
    /// MIS_TAKEOFF_ALT, altitude of `SetMode(Takeoff)`, m (default 2.5).
    pub takeoff_alt_default_m: f64,
    /// Takeoff counts as done within this height of the target, m (default 0.1).
    pub takeoff_done_tol_m: f64,
    /// MPC_LAND_SPEED, landing descent speed, m/s (default 0.7).
    pub land_speed_m_s: f64,
    /// MPC_LAND_CRWL, final descent speed, m/s (default 0.3).
    pub land_crawl_m_s: f64,
    /// Height above the floor below which landing crawls, m (default 0.5).
    pub land_crawl_alt_m: f64,
    /// COM_DISARM_LAND, auto-disarm delay after touchdown, s (default 2; 0: never).
    pub disarm_land_s: f64,
    /// COM_DISARM_PRFLT, auto-disarm when armed on the ground without taking
    /// off, s (default 10; 0: never).
    pub disarm_preflight_s: f64,
    /// Floor contact faster than this is a crash, m/s (default 0.5); slower
    /// is a touchdown in any mode.
    pub floor_crash_speed_m_s: f64,
    /// Minimum time between two `Detection` events of the same (object or
    /// false-positive class, camera), s (default 1.0).
    pub detection_event_interval_s: f64,
    /// Wind model.
    pub wind: WindParams,
    /// Localisation-noise model of the estimate that telemetry reports.
    pub localisation: LocalisationNoise,
    /// Forward camera.
    pub forward_camera: CameraParams,
    /// Downward camera.
    pub down_camera: CameraParams,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            physics_hz: 250,
            control_hz: 50,
            mass_kg: 1.5,
            radius_m: 0.30,
            thrust_to_weight: 2.0,
            gravity_m_s2: 9.80665,
            drag_n_s_m: 0.3,
            thrust_tau_s: 0.1,
            yaw_tau_s: 0.1,
            xy_vel_max_m_s: 12.0,
            z_vel_max_up_m_s: 3.0,
            z_vel_max_dn_m_s: 1.5,
            xy_cruise_m_s: 2.0,
            z_cruise_up_m_s: 1.5,
            z_cruise_dn_m_s: 1.0,
            acc_hor_m_s2: 3.0,
            acc_up_m_s2: 4.0,
            acc_down_m_s2: 3.0,
            jerk_m_s3: 4.0,
            tilt_max_deg: 35.0,
            thr_min: 0.12,
            thr_max: 1.0,
            xy_p: 0.95,
            z_p: 1.0,
            xy_vel_p: 1.8,
            xy_vel_i: 0.4,
            xy_vel_d: 0.2,
            z_vel_p: 4.0,
            z_vel_i: 2.0,
            z_vel_d: 0.0,
            xy_err_max_m: 2.0,
            yaw_p: 2.8,
            yaw_rate_auto_max_deg_s: 60.0,
            yaw_rate_max_deg_s: 200.0,
            takeoff_speed_m_s: 1.5,
            takeoff_alt_default_m: 2.5,
            takeoff_done_tol_m: 0.1,
            land_speed_m_s: 0.7,
            land_crawl_m_s: 0.3,
            land_crawl_alt_m: 0.5,
            disarm_land_s: 2.0,
            disarm_preflight_s: 10.0,
            floor_crash_speed_m_s: 0.5,
            detection_event_interval_s: 1.0,
            wind: WindParams::indoor(),
            localisation: LocalisationNoise::lio(),
            forward_camera: CameraParams::forward(),
            down_camera: CameraParams::down(),
        }
    }
}

impl SimParams {
    /// The indoor default (same as `Default`).
    pub fn indoor() -> Self {
        Self::default()
    }

    /// Outdoor flight: GPS-grade localisation, 2 m/s mean wind with gusts,
    /// PX4's 45° tilt limit.
    pub fn outdoor() -> Self {
        SimParams {
            tilt_max_deg: 45.0,
            wind: WindParams::outdoor(),
            localisation: LocalisationNoise::gps(),
            ..Self::default()
        }
    }

    /// No wind, perfect localisation, no camera false positives and no
    /// measurement noise: for tests of the dynamics.
    pub fn ideal() -> Self {
        let mut p = SimParams {
            wind: WindParams::calm(),
            localisation: LocalisationNoise::perfect(),
            ..Self::default()
        };
        for c in [&mut p.forward_camera, &mut p.down_camera] {
            c.false_positives_per_frame = 0.0;
            c.bearing_sigma_deg = 0.0;
            c.range_sigma_frac = 0.0;
        }
        p
    }

    /// Physics step, µs.
    pub fn physics_dt_us(&self) -> u64 {
        1_000_000 / self.physics_hz as u64
    }

    /// Control (telemetry) period, µs.
    pub fn control_dt_us(&self) -> u64 {
        1_000_000 / self.control_hz as u64
    }

    /// Checks ranges and consistency; the error names the parameter.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name: &str, reason: &str| {
            Err(SimError::BadParam {
                name: name.into(),
                reason: reason.into(),
            })
        };
        if self.physics_hz == 0 || !1_000_000u32.is_multiple_of(self.physics_hz) {
            return bad("physics_hz", "must divide 1 000 000 (whole µs steps)");
        }
        if self.control_hz == 0 || !self.physics_hz.is_multiple_of(self.control_hz) {
            return bad("control_hz", "must be non-zero and divide physics_hz");
        }
        let positive: [(&str, f64); 24] = [
            ("mass_kg", self.mass_kg),
            ("radius_m", self.radius_m),
            ("gravity_m_s2", self.gravity_m_s2),
            ("thrust_tau_s", self.thrust_tau_s),
            ("yaw_tau_s", self.yaw_tau_s),
            ("xy_vel_max_m_s", self.xy_vel_max_m_s),
            ("z_vel_max_up_m_s", self.z_vel_max_up_m_s),
            ("z_vel_max_dn_m_s", self.z_vel_max_dn_m_s),
            ("xy_cruise_m_s", self.xy_cruise_m_s),
            ("z_cruise_up_m_s", self.z_cruise_up_m_s),
            ("z_cruise_dn_m_s", self.z_cruise_dn_m_s),
            ("acc_hor_m_s2", self.acc_hor_m_s2),
            ("acc_up_m_s2", self.acc_up_m_s2),
            ("acc_down_m_s2", self.acc_down_m_s2),
            ("jerk_m_s3", self.jerk_m_s3),
            ("tilt_max_deg", self.tilt_max_deg),
            ("xy_p", self.xy_p),
            ("z_p", self.z_p),
            ("yaw_p", self.yaw_p),
            ("yaw_rate_auto_max_deg_s", self.yaw_rate_auto_max_deg_s),
            ("yaw_rate_max_deg_s", self.yaw_rate_max_deg_s),
            ("takeoff_speed_m_s", self.takeoff_speed_m_s),
            ("land_speed_m_s", self.land_speed_m_s),
            ("floor_crash_speed_m_s", self.floor_crash_speed_m_s),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, &format!("must be a positive number, got {v}"));
            }
        }
        if !(self.thrust_to_weight.is_finite() && self.thrust_to_weight > 1.0) {
            return bad("thrust_to_weight", "must be > 1 to hover");
        }
        if self.tilt_max_deg >= 89.0 {
            return bad("tilt_max_deg", "must be below 89°");
        }
        if !((0.0..1.0).contains(&self.thr_min)
            && self.thr_max > self.thr_min
            && self.thr_max <= 1.0)
        {
            return bad("thr_min/thr_max", "need 0 ≤ thr_min < thr_max ≤ 1");
        }
        let non_negative: [(&str, f64); 14] = [
            ("drag_n_s_m", self.drag_n_s_m),
            ("xy_vel_i", self.xy_vel_i),
            ("xy_vel_d", self.xy_vel_d),
            ("z_vel_i", self.z_vel_i),
            ("z_vel_d", self.z_vel_d),
            ("xy_vel_p", self.xy_vel_p),
            ("z_vel_p", self.z_vel_p),
            ("xy_err_max_m", self.xy_err_max_m),
            ("takeoff_done_tol_m", self.takeoff_done_tol_m),
            ("land_crawl_m_s", self.land_crawl_m_s),
            ("land_crawl_alt_m", self.land_crawl_alt_m),
            ("disarm_land_s", self.disarm_land_s),
            ("disarm_preflight_s", self.disarm_preflight_s),
            (
                "detection_event_interval_s",
                self.detection_event_interval_s,
            ),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, &format!("must be a non-negative number, got {v}"));
            }
        }
        self.wind.validate()?;
        self.localisation.validate()?;
        self.forward_camera
            .validate("forward_camera", self.physics_hz)?;
        self.down_camera.validate("down_camera", self.physics_hz)?;
        Ok(())
    }
}

/// Wind: a mean vector plus a first-order Gauss–Markov gust per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WindParams {
    /// Mean wind, NWU m/s (default zero indoors).
    pub mean_m_s: Vec3,
    /// Gust standard deviation per axis (x, y, z), m/s (default 0.15, 0.15, 0.05 indoors).
    pub gust_sigma_m_s: Vec3,
    /// Gust correlation time, s (default 3).
    pub gust_tau_s: f64,
}

impl Default for WindParams {
    fn default() -> Self {
        Self::indoor()
    }
}

impl WindParams {
    /// Light indoor air movement.
    pub fn indoor() -> Self {
        WindParams {
            mean_m_s: Vec3::ZERO,
            gust_sigma_m_s: Vec3::new(0.15, 0.15, 0.05),
            gust_tau_s: 3.0,
        }
    }
    /// 2 m/s from the south-west with 1 m/s gusts.
    pub fn outdoor() -> Self {
        WindParams {
            mean_m_s: Vec3::new(1.4, -1.4, 0.0),
            gust_sigma_m_s: Vec3::new(1.0, 1.0, 0.3),
            gust_tau_s: 4.0,
        }
    }
    /// No wind at all.
    pub fn calm() -> Self {
        WindParams {
            mean_m_s: Vec3::ZERO,
            gust_sigma_m_s: Vec3::ZERO,
            gust_tau_s: 3.0,
        }
    }
    fn validate(&self) -> Result<(), SimError> {
        let s = self.gust_sigma_m_s;
        if !self.mean_m_s.is_finite() || !s.is_finite() || s.x < 0.0 || s.y < 0.0 || s.z < 0.0 {
            return Err(SimError::BadParam {
                name: "wind".into(),
                reason: "mean and gust sigmas must be finite, sigmas ≥ 0".into(),
            });
        }
        if !(self.gust_tau_s.is_finite() && self.gust_tau_s > 0.0) {
            return Err(SimError::BadParam {
                name: "wind.gust_tau_s".into(),
                reason: "must be positive".into(),
            });
        }
        Ok(())
    }
}

/// Errors of the position / velocity / yaw estimate that telemetry reports
/// (the controller flies on this estimate too; `truth()` is exact).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LocalisationNoise {
    /// Profile name (`lio`, `gps`, `perfect`, or your own).
    pub profile: String,
    /// Horizontal position error σ (Gauss–Markov), m.
    pub pos_sigma_xy_m: f64,
    /// Vertical position error σ (Gauss–Markov), m.
    pub pos_sigma_z_m: f64,
    /// Correlation time of the position error, s.
    pub pos_tau_s: f64,
    /// Position bias random walk, m/√s (per axis).
    pub bias_walk_m_sqrt_s: f64,
    /// Velocity white noise σ, m/s.
    pub vel_sigma_m_s: f64,
    /// Yaw white noise σ, degrees.
    pub yaw_sigma_deg: f64,
}

impl Default for LocalisationNoise {
    fn default() -> Self {
        Self::lio()
    }
}

impl LocalisationNoise {
    /// FAST-LIO-class indoor localisation (the paper's): σ 3 cm, slow bias walk.
    pub fn lio() -> Self {
        LocalisationNoise {
            profile: "lio".into(),
            pos_sigma_xy_m: 0.03,
            pos_sigma_z_m: 0.03,
            pos_tau_s: 0.5,
            bias_walk_m_sqrt_s: 0.005,
            vel_sigma_m_s: 0.03,
            yaw_sigma_deg: 0.5,
        }
    }
    /// Standalone GPS / EKF2: σ 0.7 m horizontal, 1 m vertical, τ 80 s.
    pub fn gps() -> Self {
        LocalisationNoise {
            profile: "gps".into(),
            pos_sigma_xy_m: 0.7,
            pos_sigma_z_m: 1.0,
            pos_tau_s: 80.0,
            bias_walk_m_sqrt_s: 0.0,
            vel_sigma_m_s: 0.2,
            yaw_sigma_deg: 1.0,
        }
    }
    /// An exact estimate.
    pub fn perfect() -> Self {
        LocalisationNoise {
            profile: "perfect".into(),
            pos_sigma_xy_m: 0.0,
            pos_sigma_z_m: 0.0,
            pos_tau_s: 1.0,
            bias_walk_m_sqrt_s: 0.0,
            vel_sigma_m_s: 0.0,
            yaw_sigma_deg: 0.0,
        }
    }
    fn validate(&self) -> Result<(), SimError> {
        let vals = [
            self.pos_sigma_xy_m,
            self.pos_sigma_z_m,
            self.bias_walk_m_sqrt_s,
            self.vel_sigma_m_s,
            self.yaw_sigma_deg,
        ];
        if vals.iter().any(|v| !(v.is_finite() && *v >= 0.0))
            || !(self.pos_tau_s.is_finite() && self.pos_tau_s > 0.0)
        {
            return Err(SimError::BadParam {
                name: "localisation".into(),
                reason: "sigmas must be finite and ≥ 0, pos_tau_s > 0".into(),
            });
        }
        Ok(())
    }
}

/// A camera and its detector.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CameraParams {
    /// Whether the vehicle has this camera.
    pub enabled: bool,
    /// Frame rate, Hz (default 50; must divide the physics rate).
    pub rate_hz: u32,
    /// Horizontal field of view, degrees (default 87).
    pub hfov_deg: f64,
    /// Vertical field of view, degrees (default 58).
    pub vfov_deg: f64,
    /// Image width, px (default 640).
    pub width_px: u32,
    /// Image height, px (default 480).
    pub height_px: u32,
    /// Maximum detection range, m (forward 6, down 3).
    pub range_m: f64,
    /// Mount pitch, degrees (forward 0, down -90); the mount is stabilised in
    /// roll and pitch and turns with the yaw.
    pub mount_pitch_deg: f64,
    /// Mount offset in the body frame (FLU), m (forward (0.2, 0, 0)).
    pub offset_m: Vec3,
    /// Maximum detection probability (default 0.95).
    pub p_max: f64,
    /// Apparent size at which p = p_max / 2, px (default 15).
    pub h50_px: f64,
    /// Logistic slope of p over apparent size, px (default 4).
    pub h_slope_px: f64,
    /// Poisson rate of false positives per frame (default 0.002: 0.1 per second
    /// at 50 Hz, the reference's 0.01 per frame at 10 Hz).
    pub false_positives_per_frame: f64,
    /// Classes a false positive may have.
    pub false_positive_classes: Vec<String>,
    /// Bearing noise σ, degrees (default 0.7).
    pub bearing_sigma_deg: f64,
    /// Range noise σ as a fraction of the range, so noise grows with range (default 0.03).
    pub range_sigma_frac: f64,
    /// Motion blur: no detections while |yaw rate| exceeds this, °/s (default 30).
    pub blur_yaw_rate_deg_s: f64,
    /// Motion blur: no detections while the speed exceeds this, m/s (default 1.5).
    pub blur_speed_m_s: f64,
}

impl Default for CameraParams {
    fn default() -> Self {
        Self::forward()
    }
}

impl CameraParams {
    /// RealSense-like forward camera.
    pub fn forward() -> Self {
        CameraParams {
            enabled: true,
            rate_hz: 50,
            hfov_deg: 87.0,
            vfov_deg: 58.0,
            width_px: 640,
            height_px: 480,
            range_m: 6.0,
            mount_pitch_deg: 0.0,
            offset_m: Vec3::new(0.2, 0.0, 0.0),
            p_max: 0.95,
            h50_px: 15.0,
            h_slope_px: 4.0,
            false_positives_per_frame: 0.002,
            false_positive_classes: vec!["balloon".into(), "frame".into(), "landing_mark".into()],
            bearing_sigma_deg: 0.7,
            range_sigma_frac: 0.03,
            blur_yaw_rate_deg_s: 30.0,
            blur_speed_m_s: 1.5,
        }
    }
    /// Downward camera (pitched −90°, range 3 m).
    pub fn down() -> Self {
        CameraParams {
            range_m: 3.0,
            mount_pitch_deg: -90.0,
            offset_m: Vec3::new(0.0, 0.0, -0.05),
            ..Self::forward()
        }
    }
    fn validate(&self, name: &str, physics_hz: u32) -> Result<(), SimError> {
        let bad = |field: &str, reason: &str| {
            Err(SimError::BadParam {
                name: format!("{name}.{field}"),
                reason: reason.into(),
            })
        };
        if !self.enabled {
            return Ok(());
        }
        if self.rate_hz == 0 || !physics_hz.is_multiple_of(self.rate_hz) {
            return bad("rate_hz", "must be non-zero and divide physics_hz");
        }
        if !(self.hfov_deg > 0.0 && self.hfov_deg < 179.0) {
            return bad("hfov_deg", "must be in (0, 179)");
        }
        if !(self.vfov_deg > 0.0 && self.vfov_deg < 179.0) {
            return bad("vfov_deg", "must be in (0, 179)");
        }
        if self.width_px == 0 || self.height_px == 0 {
            return bad("width_px/height_px", "must be non-zero");
        }
        if !(self.range_m.is_finite() && self.range_m > 0.0) {
            return bad("range_m", "must be positive");
        }
        if !(self.p_max >= 0.0 && self.p_max <= 1.0) {
            return bad("p_max", "must be in [0, 1]");
        }
        if !(self.h_slope_px > 0.0 && self.h50_px.is_finite()) {
            return bad("h_slope_px", "must be positive");
        }
        let nn = [
            self.false_positives_per_frame,
            self.bearing_sigma_deg,
            self.range_sigma_frac,
            self.blur_yaw_rate_deg_s,
            self.blur_speed_m_s,
        ];
        if nn.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            return bad(
                "noise/blur",
                "rates, sigmas and thresholds must be finite and ≥ 0",
            );
        }
        if !self.mount_pitch_deg.is_finite() || !self.offset_m.is_finite() {
            return bad("mount", "must be finite");
        }
        if self.false_positives_per_frame > 0.0 && self.false_positive_classes.is_empty() {
            return bad(
                "false_positive_classes",
                "needs a class when false positives are on",
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate() {
        SimParams::default().validate().unwrap();
        SimParams::outdoor().validate().unwrap();
        SimParams::ideal().validate().unwrap();
    }

    #[test]
    fn bad_params_are_named() {
        let p = SimParams {
            control_hz: 60,
            ..SimParams::default()
        };
        let e = p.validate().unwrap_err();
        assert!(e.to_string().contains("control_hz"), "{e}");
        let mut p = SimParams::default();
        p.forward_camera.hfov_deg = f64::NAN;
        let e = p.validate().unwrap_err();
        assert!(e.to_string().contains("forward_camera.hfov_deg"), "{e}");
        let p = SimParams {
            mass_kg: -1.0,
            ..SimParams::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("mass_kg"));
    }

    #[test]
    fn serde_defaults_fill_missing_fields() {
        let p: SimParams = serde_json::from_str(r#"{"radius_m": 0.25}"#).unwrap();
        assert_eq!(p.radius_m, 0.25);
        assert_eq!(p.physics_hz, 250);
    }
}
