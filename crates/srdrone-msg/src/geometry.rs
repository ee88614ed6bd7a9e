//! Small geometry helpers shared by every crate: a 3-vector and angle
//! conversions. The world frame is NWU (x north/forward at start, y west/left,
//! z up), metres. Yaw is radians inside messages and degrees at user-facing
//! edges (ports, logs, reports); 0 faces +x, positive turns left (towards +y).

use serde::{Deserialize, Serialize};

/// A 3-vector in metres (or m/s) in the NWU frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec3 {
    /// North / forward-at-start component.
    pub x: f64,
    /// West / left-at-start component.
    pub y: f64,
    /// Up component.
    pub z: f64,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// Creates a vector.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }
    /// Euclidean norm.
    pub fn norm(self) -> f64 {
        (self.x * self.x + self.y * self.y + self.z * self.z).sqrt()
    }
    /// Norm of the horizontal (x, y) part.
    pub fn norm_xy(self) -> f64 {
        (self.x * self.x + self.y * self.y).sqrt()
    }
    /// Distance to `o`.
    pub fn dist(self, o: Vec3) -> f64 {
        (self - o).norm()
    }
    /// Horizontal distance to `o`.
    pub fn dist_xy(self, o: Vec3) -> f64 {
        (self - o).norm_xy()
    }
    /// Dot product.
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Scales by `k`.
    pub fn scale(self, k: f64) -> Vec3 {
        Vec3::new(self.x * k, self.y * k, self.z * k)
    }
    /// True when every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// Rotates a body-frame (FLU) vector into the world by `yaw_rad`.
    pub fn body_to_world(self, yaw_rad: f64) -> Vec3 {
        let (s, c) = yaw_rad.sin_cos();
        Vec3::new(c * self.x - s * self.y, s * self.x + c * self.y, self.z)
    }
    /// Rotates a world vector into the body frame (FLU) of heading `yaw_rad`.
    pub fn world_to_body(self, yaw_rad: f64) -> Vec3 {
        self.body_to_world(-yaw_rad)
    }
}

impl std::ops::Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl std::ops::Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl std::ops::Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}
impl std::ops::Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, k: f64) -> Vec3 {
        self.scale(k)
    }
}

impl std::fmt::Display for Vec3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({:.2}, {:.2}, {:.2})", self.x, self.y, self.z)
    }
}

/// Wraps an angle in radians to (-π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let mut r = a % std::f64::consts::TAU;
    if r <= -std::f64::consts::PI {
        r += std::f64::consts::TAU;
    } else if r > std::f64::consts::PI {
        r -= std::f64::consts::TAU;
    }
    r
}

/// Wraps an angle in degrees to (-180, 180].
pub fn wrap_180(a: f64) -> f64 {
    wrap_pi(a.to_radians()).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_to_world_left_turn() {
        // Facing +y (yaw 90°), body forward is world +y.
        let w = Vec3::new(1.0, 0.0, 0.0).body_to_world(90f64.to_radians());
        assert!((w.x).abs() < 1e-12 && (w.y - 1.0).abs() < 1e-12);
        let b = w.world_to_body(90f64.to_radians());
        assert!((b.x - 1.0).abs() < 1e-12 && b.y.abs() < 1e-12);
    }

    #[test]
    fn wrapping() {
        assert!((wrap_180(270.0) + 90.0).abs() < 1e-9);
        assert!((wrap_180(-190.0) - 170.0).abs() < 1e-9);
        assert!((wrap_180(180.0) - 180.0).abs() < 1e-9);
    }
}
