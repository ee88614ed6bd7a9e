//! Port value types of the node library, with the reference string forms.

use serde::{Deserialize, Serialize};
use srdrone_bt::PortValue;
use srdrone_msg::Vec3;

/// A point or vector `"x;y;z"` (NWU metres, or m/s for velocities).
///
/// Parsing follows the reference: split on `;`, **exactly three** parts,
/// each a number (surrounding spaces allowed); anything else is an error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Position3D {
    /// x (forward at the start), m.
    pub x: f64,
    /// y (left at the start), m.
    pub y: f64,
    /// z (up), m.
    pub z: f64,
}

impl Position3D {
    /// Creates a value.
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Position3D { x, y, z }
    }
    /// As a [`Vec3`].
    pub fn vec(self) -> Vec3 {
        Vec3::new(self.x, self.y, self.z)
    }
}

impl From<Vec3> for Position3D {
    fn from(v: Vec3) -> Self {
        Position3D::new(v.x, v.y, v.z)
    }
}

fn parse_number(part: &str) -> Result<f64, String> {
    let t = part.trim();
    let v: f64 = t
        .parse()
        .map_err(|_| format!("invalid input: `{t}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("invalid input: `{t}` is not a finite number"));
    }
    Ok(v)
}

impl PortValue for Position3D {
    const TYPE_NAME: &'static str = "Position3D";
    fn parse_port(text: &str) -> Result<Self, String> {
        let parts: Vec<&str> = text.split(';').collect();
        if parts.len() != 3 {
            return Err(format!(
                "invalid input: expected \"x;y;z\" (exactly 3 numbers separated by `;`), got {} part(s) in `{text}`",
                parts.len()
            ));
        }
        Ok(Position3D {
            x: parse_number(parts[0])?,
            y: parse_number(parts[1])?,
            z: parse_number(parts[2])?,
        })
    }
    fn to_port_string(&self) -> String {
        format!("{};{};{}", round6(self.x), round6(self.y), round6(self.z))
    }
}

/// A single number (metres for `Move*_distance`, degrees for `yaw`).
///
/// Parsing follows the reference: text containing `;` is an error,
/// otherwise it must be one number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Distance {
    /// The value.
    pub x: f64,
}

impl PortValue for Distance {
    const TYPE_NAME: &'static str = "Distance";
    fn parse_port(text: &str) -> Result<Self, String> {
        if text.contains(';') {
            return Err(format!(
                "invalid input: a distance is one number, `{text}` contains `;`"
            ));
        }
        Ok(Distance {
            x: parse_number(text)?,
        })
    }
    fn to_port_string(&self) -> String {
        format!("{}", round6(self.x))
    }
}

/// One 2-D detection (the reference's `ObjData`): class, score, box and the
/// estimated world position. String form: JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjData {
    /// Class label.
    pub class_name: String,
    /// Confidence in [0, 1].
    pub score: f64,
    /// Left, top (px).
    pub left_top: [f64; 2],
    /// Right, bottom (px).
    pub right_bottom: [f64; 2],
    /// Estimated world position, NWU m.
    pub coordinates: Position3D,
}

impl PortValue for ObjData {
    const TYPE_NAME: &'static str = "ObjData";
    fn parse_port(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| format!("invalid ObjData JSON: {e}"))
    }
    fn to_port_string(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// One 3-D detection (the reference's `ObjsData3D`). String form: JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjsData3D {
    /// Class label.
    pub class_name: String,
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
    /// Confidence.
    pub score: f64,
}

impl PortValue for ObjsData3D {
    const TYPE_NAME: &'static str = "ObjsData3D";
    fn parse_port(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| format!("invalid ObjsData3D JSON: {e}"))
    }
    fn to_port_string(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// Rounds to 6 decimals for stable, readable port strings.
fn round6(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_parsing_rules() {
        assert_eq!(
            Position3D::parse_port("1;2.5; -3").unwrap(),
            Position3D::new(1.0, 2.5, -3.0)
        );
        for bad in ["1;2", "1;2;3;4", "", "a;b;c", "1;;3", "1;2;nan"] {
            let e = Position3D::parse_port(bad).unwrap_err();
            assert!(e.contains("invalid input"), "{bad}: {e}");
        }
        let p = Position3D::new(0.1, -2.0, 1.5);
        assert_eq!(Position3D::parse_port(&p.to_port_string()).unwrap(), p);
    }

    #[test]
    fn distance_parsing_rules() {
        assert_eq!(Distance::parse_port(" 1.5").unwrap().x, 1.5);
        assert!(Distance::parse_port("1;2").unwrap_err().contains(";"));
        assert!(Distance::parse_port("x").is_err());
        assert_eq!(Distance { x: 2.0 }.to_port_string(), "2");
    }

    #[test]
    fn obj_data_roundtrip() {
        let o = ObjData {
            class_name: "balloon".into(),
            score: 0.9,
            left_top: [1.0, 2.0],
            right_bottom: [3.0, 4.0],
            coordinates: Position3D::new(1.0, 2.0, 3.0),
        };
        assert_eq!(ObjData::parse_port(&o.to_port_string()).unwrap(), o);
        assert!(ObjData::parse_port("{").is_err());
    }
}
