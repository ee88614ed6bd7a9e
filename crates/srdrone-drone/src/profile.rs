//! Hardware profiles: sensors and limits → which drone nodes exist and the
//! valid range of each port (the paper's action space 𝒜).
//!
//! Profiles are TOML files under `profiles/` (also compiled in, see
//! [`Profile::builtin`]). Example:
//!
//! ```toml
//! name = "indoor-px4"
//! description = "..."
//! sim = "indoor"                    # simulator preset: indoor | outdoor | ideal
//! [sensors]
//! forward_camera = true
//! down_camera = true
//! [limits]
//! cruise_speed_m_s = 0.8
//! max_speed_m_s = 1.5
//! min_altitude_m = 0.3
//! max_altitude_m = 2.6
//! [nodes]
//! disabled = []                     # node IDs this airframe lacks
//! [ranges]                          # "NodeID.port" = [min, max]
//! "MoveForward.MoveForward_distance" = [-5.0, 5.0]
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use srdrone_bt::{Factory, Manifest};

use crate::error::ProfileError;

/// Simulator preset a profile flies with in simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SimPreset {
    /// LIO-grade localisation, light indoor air movement.
    #[default]
    Indoor,
    /// GPS-grade localisation, wind.
    Outdoor,
    /// No noise, no wind (tests).
    Ideal,
}

/// On-board sensors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensors {
    /// Forward camera with detector.
    pub forward_camera: bool,
    /// Downward camera with detector.
    pub down_camera: bool,
}

/// Flight limits (the safety envelope's physical and soft limits).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Speed of motion nodes, m/s.
    pub cruise_speed_m_s: f64,
    /// Hard speed limit (always enforced), m/s.
    pub max_speed_m_s: f64,
    /// Lowest flight altitude of a motion target (soft; not for
    /// TakeOff/Land), m.
    pub min_altitude_m: f64,
    /// Highest flight altitude (soft), m; the room ceiling minus the drone
    /// radius is always enforced.
    pub max_altitude_m: f64,
}

/// Node availability.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodesSection {
    /// Node IDs the airframe lacks.
    #[serde(default)]
    pub disabled: Vec<String>,
}

/// A hardware profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// Name (the file stem).
    pub name: String,
    /// What it describes.
    #[serde(default)]
    pub description: String,
    /// Simulator preset.
    #[serde(default)]
    pub sim: SimPreset,
    /// Sensors.
    pub sensors: Sensors,
    /// Limits.
    pub limits: Limits,
    /// Disabled nodes.
    #[serde(default)]
    pub nodes: NodesSection,
    /// Port ranges, `"NodeID.port" = [min, max]`.
    #[serde(default)]
    pub ranges: BTreeMap<String, [f64; 2]>,
}

/// The profiles compiled into the crate (name, TOML text).
pub const BUILTIN_PROFILES: &[(&str, &str)] = &[
    (
        "indoor-px4",
        include_str!("../../../profiles/indoor-px4.toml"),
    ),
    (
        "outdoor-gps",
        include_str!("../../../profiles/outdoor-gps.toml"),
    ),
    (
        "no-down-camera",
        include_str!("../../../profiles/no-down-camera.toml"),
    ),
];

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// 1-based line of the first line mentioning `needle` (0 if none).
fn find_line(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .map(|i| i + 1)
        .unwrap_or(0)
}

impl Profile {
    /// Parses profile TOML; `path` names the source in errors.
    pub fn parse(text: &str, path: impl AsRef<Path>) -> Result<Profile, ProfileError> {
        let path = path.as_ref().to_path_buf();
        let p: Profile = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start)).unwrap_or(0);
            let msg = e.message().to_string();
            let field = msg
                .split('`')
                .nth(1)
                .map(str::to_string)
                .unwrap_or_default();
            ProfileError::Invalid {
                path: path.clone(),
                line,
                field,
                message: msg,
            }
        })?;
        p.check(text, &path)?;
        Ok(p)
    }

    fn check(&self, text: &str, path: &Path) -> Result<(), ProfileError> {
        let bad = |field: &str, needle: &str, message: String| ProfileError::Invalid {
            path: path.to_path_buf(),
            line: find_line(text, needle),
            field: field.to_string(),
            message,
        };
        let l = &self.limits;
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(l.cruise_speed_m_s) {
            return Err(bad(
                "limits.cruise_speed_m_s",
                "cruise_speed_m_s",
                "must be a positive number".into(),
            ));
        }
        if !pos(l.max_speed_m_s) || l.max_speed_m_s < l.cruise_speed_m_s {
            return Err(bad(
                "limits.max_speed_m_s",
                "max_speed_m_s",
                "must be positive and at least cruise_speed_m_s".into(),
            ));
        }
        if !(l.min_altitude_m.is_finite() && l.min_altitude_m >= 0.0) {
            return Err(bad(
                "limits.min_altitude_m",
                "min_altitude_m",
                "must be ≥ 0".into(),
            ));
        }
        if !(l.max_altitude_m.is_finite() && l.max_altitude_m > l.min_altitude_m) {
            return Err(bad(
                "limits.max_altitude_m",
                "max_altitude_m",
                "must be greater than min_altitude_m".into(),
            ));
        }
        let all = crate::nodes::all_models();
        for id in &self.nodes.disabled {
            if !all.iter().any(|m| &m.id == id) {
                return Err(bad("nodes.disabled", id, format!("unknown node ID `{id}`")));
            }
        }
        for (key, [lo, hi]) in &self.ranges {
            let field = format!("ranges.\"{key}\"");
            let Some((node, port)) = key.split_once('.') else {
                return Err(bad(&field, key, "key must be \"NodeID.port\"".into()));
            };
            let Some(m) = all.iter().find(|m| m.id == node) else {
                return Err(bad(&field, key, format!("unknown node ID `{node}`")));
            };
            if m.port(port).is_none() {
                let names: Vec<&str> = m.ports.iter().map(|p| p.name.as_str()).collect();
                return Err(bad(
                    &field,
                    key,
                    format!(
                        "node `{node}` has no port `{port}` (ports: {})",
                        names.join(", ")
                    ),
                ));
            }
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(bad(
                    &field,
                    key,
                    "range must be [min, max] with min ≤ max".into(),
                ));
            }
        }
        Ok(())
    }

    /// Reads a profile file.
    pub fn load(path: impl AsRef<Path>) -> Result<Profile, ProfileError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ProfileError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Profile::parse(&text, path)
    }

    /// A compiled-in profile by name.
    pub fn builtin(name: &str) -> Result<Profile, ProfileError> {
        match BUILTIN_PROFILES.iter().find(|(n, _)| *n == name) {
            Some((n, text)) => Profile::parse(text, format!("<builtin:{n}>")),
            None => Err(ProfileError::Unknown {
                name: name.to_string(),
                known: BUILTIN_PROFILES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }

    /// Resolves `spec`: an existing file path, else `DIR/<spec>.toml` in
    /// `dir` when given and present, else a compiled-in profile.
    pub fn resolve(spec: &str, dir: Option<&Path>) -> Result<Profile, ProfileError> {
        let p = PathBuf::from(spec);
        if p.is_file() {
            return Profile::load(p);
        }
        if let Some(d) = dir {
            let f = d.join(format!("{spec}.toml"));
            if f.is_file() {
                return Profile::load(f);
            }
        }
        Profile::builtin(spec)
    }

    /// True when the node `id` exists on this airframe.
    pub fn has_node(&self, id: &str) -> bool {
        if self.nodes.disabled.iter().any(|d| d == id) {
            return false;
        }
        match crate::nodes::required_camera(id) {
            Some(srdrone_msg::CameraId::Forward) => self.sensors.forward_camera,
            Some(srdrone_msg::CameraId::Down) => self.sensors.down_camera,
            None => true,
        }
    }

    /// The simulator parameters this profile flies with.
    pub fn sim_params(&self) -> srdrone_sim::SimParams {
        let mut p = match self.sim {
            SimPreset::Indoor => srdrone_sim::SimParams::indoor(),
            SimPreset::Outdoor => srdrone_sim::SimParams::outdoor(),
            SimPreset::Ideal => srdrone_sim::SimParams::ideal(),
        };
        p.forward_camera.enabled = self.sensors.forward_camera;
        p.down_camera.enabled = self.sensors.down_camera;
        p
    }
}

/// The drone node models this profile provides, with the profile's ranges
/// applied to their ports.
pub fn drone_models(profile: &Profile) -> Vec<srdrone_bt::NodeModel> {
    crate::nodes::all_models()
        .into_iter()
        .filter(|m| profile.has_node(&m.id))
        .map(|mut m| {
            for port in &mut m.ports {
                if let Some([lo, hi]) = profile.ranges.get(&format!("{}.{}", m.id, port.name)) {
                    port.range = Some((*lo, *hi));
                }
            }
            m
        })
        .collect()
}

/// The manifest of a profile: every built-in BT node plus the drone nodes
/// the profile provides, with its port ranges (what `srdrone bt nodes
/// --profile P` exports and what plans are validated against).
pub fn profile_manifest(profile: &Profile) -> Manifest {
    let mut m = Factory::new().manifest();
    m.nodes.extend(drone_models(profile));
    m
}

/// Resolves `spec` (see [`Profile::resolve`]) and returns its manifest: the
/// function behind `srdrone bt nodes --profile P`.
pub fn manifest_for_profile(spec: &str, dir: Option<&Path>) -> Result<Manifest, ProfileError> {
    Ok(profile_manifest(&Profile::resolve(spec, dir)?))
}
