//! The one place where srdrone's NWU frame meets MAVLink's NED frame, plus
//! the `type_mask` and custom-mode encodings.
//!
//! NED → NWU is `(x, −y, −z)` and is its own inverse; headings change sign;
//! roll is unchanged and pitch changes sign (a rotation of π about x on both
//! the world and the body side).

use srdrone_msg::{wrap_pi, FlightMode, Vec3};

/// A NED vector (MAVLink local frame) as NWU.
pub fn ned_to_nwu(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, -y, -z)
}

/// An NWU vector as NED `[x, y, z]`.
pub fn nwu_to_ned(v: Vec3) -> [f64; 3] {
    [v.x, -v.y, -v.z]
}

/// A NED heading (rad, clockwise from North) as an NWU yaw (counter-clockwise), wrapped to (−π, π].
pub fn yaw_ned_to_nwu(yaw: f64) -> f64 {
    wrap_pi(-yaw)
}

/// An NWU yaw as a NED heading, wrapped to (−π, π].
pub fn yaw_nwu_to_ned(yaw: f64) -> f64 {
    wrap_pi(-yaw)
}

/// Roll, pitch, yaw of a MAVLink ATTITUDE (FRD body in NED) as FLU-in-NWU angles.
pub fn attitude_ned_to_nwu(roll: f64, pitch: f64, yaw: f64) -> (f64, f64, f64) {
    (roll, -pitch, yaw_ned_to_nwu(yaw))
}

/// `POSITION_TARGET_TYPEMASK` bits (a set bit means "ignore this field").
pub mod mask {
    /// Ignore x.
    pub const X: u16 = 1;
    /// Ignore y.
    pub const Y: u16 = 2;
    /// Ignore z.
    pub const Z: u16 = 4;
    /// Ignore vx.
    pub const VX: u16 = 8;
    /// Ignore vy.
    pub const VY: u16 = 16;
    /// Ignore vz.
    pub const VZ: u16 = 32;
    /// Ignore ax.
    pub const AX: u16 = 64;
    /// Ignore ay.
    pub const AY: u16 = 128;
    /// Ignore az.
    pub const AZ: u16 = 256;
    /// Acceleration fields are forces.
    pub const FORCE: u16 = 512;
    /// Ignore yaw.
    pub const YAW: u16 = 1024;
    /// Ignore yaw rate.
    pub const YAW_RATE: u16 = 2048;
    /// All position bits.
    pub const POS: u16 = X | Y | Z;
    /// All velocity bits.
    pub const VEL: u16 = VX | VY | VZ;
    /// All acceleration bits.
    pub const ACC: u16 = AX | AY | AZ;
}

/// The `type_mask` for a setpoint using the given fields (yaw wins over yaw rate).
pub fn type_mask(position: bool, velocity: bool, yaw: bool, yaw_rate: bool) -> u16 {
    let mut m = mask::ACC;
    if !position {
        m |= mask::POS;
    }
    if !velocity {
        m |= mask::VEL;
    }
    if yaw {
        m |= mask::YAW_RATE;
    } else if yaw_rate {
        m |= mask::YAW;
    } else {
        m |= mask::YAW | mask::YAW_RATE;
    }
    m
}

/// Which fields a received `type_mask` asks to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MaskUse {
    /// Position used.
    pub position: bool,
    /// Velocity used.
    pub velocity: bool,
    /// Yaw used.
    pub yaw: bool,
    /// Yaw rate used.
    pub yaw_rate: bool,
}

/// Decodes a received `type_mask` (a field group counts as used when none of its bits is set).
pub fn decode_mask(m: u16) -> MaskUse {
    MaskUse {
        position: m & mask::POS == 0,
        velocity: m & mask::VEL == 0,
        yaw: m & mask::YAW == 0,
        yaw_rate: m & mask::YAW_RATE == 0 && m & mask::YAW != 0,
    }
}

/// PX4 main modes (`px4_custom_mode.h`).
pub mod px4 {
    /// MANUAL.
    pub const MAIN_MANUAL: u8 = 1;
    /// ALTCTL.
    pub const MAIN_ALTCTL: u8 = 2;
    /// POSCTL.
    pub const MAIN_POSCTL: u8 = 3;
    /// AUTO.
    pub const MAIN_AUTO: u8 = 4;
    /// ACRO.
    pub const MAIN_ACRO: u8 = 5;
    /// OFFBOARD.
    pub const MAIN_OFFBOARD: u8 = 6;
    /// STABILIZED.
    pub const MAIN_STABILIZED: u8 = 7;
    /// AUTO.READY.
    pub const SUB_READY: u8 = 1;
    /// AUTO.TAKEOFF.
    pub const SUB_TAKEOFF: u8 = 2;
    /// AUTO.LOITER (Hold).
    pub const SUB_LOITER: u8 = 3;
    /// AUTO.MISSION.
    pub const SUB_MISSION: u8 = 4;
    /// AUTO.RTL.
    pub const SUB_RTL: u8 = 5;
    /// AUTO.LAND.
    pub const SUB_LAND: u8 = 6;
}

/// PX4 `custom_mode` from main and sub mode: `(main << 16) | (sub << 24)`.
pub fn px4_custom_mode(main: u8, sub: u8) -> u32 {
    ((main as u32) << 16) | ((sub as u32) << 24)
}

/// Main and sub mode of a PX4 `custom_mode`.
pub fn px4_split(custom_mode: u32) -> (u8, u8) {
    (
        ((custom_mode >> 16) & 0xff) as u8,
        ((custom_mode >> 24) & 0xff) as u8,
    )
}

/// PX4 (main, sub) for a flight mode; `None` for [`FlightMode::Other`].
pub fn px4_mode_for(mode: FlightMode) -> Option<(u8, u8)> {
    use px4::*;
    Some(match mode {
        FlightMode::Manual => (MAIN_MANUAL, 0),
        FlightMode::Hold => (MAIN_AUTO, SUB_LOITER),
        FlightMode::Offboard => (MAIN_OFFBOARD, 0),
        FlightMode::Takeoff => (MAIN_AUTO, SUB_TAKEOFF),
        FlightMode::Land => (MAIN_AUTO, SUB_LAND),
        FlightMode::ReturnToLaunch => (MAIN_AUTO, SUB_RTL),
        FlightMode::Other => return None,
    })
}

/// The flight mode of a PX4 `custom_mode`.
pub fn px4_mode_of(custom_mode: u32) -> FlightMode {
    use px4::*;
    match px4_split(custom_mode) {
        (MAIN_MANUAL, _) => FlightMode::Manual,
        (MAIN_OFFBOARD, _) => FlightMode::Offboard,
        (MAIN_AUTO, SUB_LOITER) => FlightMode::Hold,
        (MAIN_AUTO, SUB_TAKEOFF) => FlightMode::Takeoff,
        (MAIN_AUTO, SUB_LAND) => FlightMode::Land,
        (MAIN_AUTO, SUB_RTL) => FlightMode::ReturnToLaunch,
        _ => FlightMode::Other,
    }
}

/// ArduCopter flat mode numbers.
pub mod copter {
    /// STABILIZE.
    pub const STABILIZE: u32 = 0;
    /// GUIDED.
    pub const GUIDED: u32 = 4;
    /// LOITER.
    pub const LOITER: u32 = 5;
    /// RTL.
    pub const RTL: u32 = 6;
    /// LAND.
    pub const LAND: u32 = 9;
    /// BRAKE.
    pub const BRAKE: u32 = 17;
}

/// ArduCopter mode number for a flight mode (takeoff is GUIDED + NAV_TAKEOFF).
pub fn copter_mode_for(mode: FlightMode) -> Option<u32> {
    Some(match mode {
        FlightMode::Manual => copter::STABILIZE,
        FlightMode::Hold => copter::LOITER,
        FlightMode::Offboard | FlightMode::Takeoff => copter::GUIDED,
        FlightMode::Land => copter::LAND,
        FlightMode::ReturnToLaunch => copter::RTL,
        FlightMode::Other => return None,
    })
}

/// The flight mode of an ArduCopter mode number.
pub fn copter_mode_of(custom_mode: u32) -> FlightMode {
    match custom_mode {
        copter::STABILIZE => FlightMode::Manual,
        copter::GUIDED => FlightMode::Offboard,
        copter::LOITER | copter::BRAKE => FlightMode::Hold,
        copter::LAND => FlightMode::Land,
        copter::RTL => FlightMode::ReturnToLaunch,
        _ => FlightMode::Other,
    }
}

/// The MAV_RESULT name of a COMMAND_ACK result code.
pub fn mav_result_name(code: u8) -> String {
    match code {
        0 => "ACCEPTED".into(),
        1 => "TEMPORARILY_REJECTED".into(),
        2 => "DENIED".into(),
        3 => "UNSUPPORTED".into(),
        4 => "FAILED".into(),
        5 => "IN_PROGRESS".into(),
        6 => "CANCELLED".into(),
        n => format!("MAV_RESULT({n})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn fixed_vectors() {
        // North 1 m, East 1 m, Up 1 m.
        assert_eq!(ned_to_nwu(1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(ned_to_nwu(0.0, 1.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(ned_to_nwu(0.0, 0.0, -1.0), Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(nwu_to_ned(Vec3::new(0.0, 1.0, 2.0)), [0.0, -1.0, -2.0]);
        // Heading East (90° NED) is yaw −90° in NWU.
        assert!((yaw_ned_to_nwu(PI / 2.0) + PI / 2.0).abs() < 1e-12);
        let (r, p, y) = attitude_ned_to_nwu(0.1, 0.2, 0.3);
        assert_eq!((r, p), (0.1, -0.2));
        assert!((y + 0.3).abs() < 1e-12);
    }

    #[test]
    fn round_trips() {
        let mut s = 12345u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 200.0 - 100.0
        };
        for _ in 0..1000 {
            let v = Vec3::new(next(), next(), next());
            let n = nwu_to_ned(v);
            assert_eq!(ned_to_nwu(n[0], n[1], n[2]), v);
            let yaw = wrap_pi(next());
            let back = yaw_ned_to_nwu(yaw_nwu_to_ned(yaw));
            assert!(wrap_pi(back - yaw).abs() < 1e-9, "{yaw} {back}");
        }
    }

    #[test]
    fn type_masks_match_the_reference() {
        assert_eq!(type_mask(true, false, true, false), 0x09F8);
        assert_eq!(type_mask(true, false, false, false), 0x0DF8);
        assert_eq!(type_mask(true, true, true, false), 0x09C0);
        assert_eq!(type_mask(false, true, true, false), 0x09C7);
        assert_eq!(type_mask(false, true, false, true), 0x05C7);
        let u = decode_mask(0x09F8);
        assert!(u.position && !u.velocity && u.yaw && !u.yaw_rate);
        let u = decode_mask(0x05C7);
        assert!(!u.position && u.velocity && !u.yaw && u.yaw_rate);
        let u = decode_mask(0x0FF8);
        assert!(u.position && !u.velocity && !u.yaw && !u.yaw_rate);
    }

    #[test]
    fn custom_modes() {
        assert_eq!(px4_custom_mode(6, 0), 0x0006_0000);
        assert_eq!(px4_custom_mode(4, 3), 0x0304_0000);
        assert_eq!(px4_custom_mode(4, 6), 0x0604_0000);
        assert_eq!(px4_mode_of(0x0304_0000), FlightMode::Hold);
        for m in [
            FlightMode::Manual,
            FlightMode::Hold,
            FlightMode::Offboard,
            FlightMode::Takeoff,
            FlightMode::Land,
            FlightMode::ReturnToLaunch,
        ] {
            let (a, b) = px4_mode_for(m).unwrap();
            assert_eq!(px4_mode_of(px4_custom_mode(a, b)), m);
        }
        assert_eq!(px4_mode_of(px4_custom_mode(3, 0)), FlightMode::Other);
        assert_eq!(
            copter_mode_of(copter_mode_for(FlightMode::Land).unwrap()),
            FlightMode::Land
        );
        assert_eq!(copter_mode_for(FlightMode::Offboard), Some(4));
        assert_eq!(mav_result_name(2), "DENIED");
    }
}
