//! A serial link (`serial:PORT:BAUD`): the simulator server and our
//! `MavlinkVehicle` each open a pseudo-terminal by its path, a real tty
//! that the serial transport configures (8N1, raw, no flow control), and
//! the two pty masters are bridged byte by byte, like a pair of telemetry
//! radios. The vehicle connects, arms, climbs, lands and disarms over it.
#![cfg(unix)]

mod common;

use common::{spin_until, wait_cmd};

use std::fs::File;
use std::io::{Read, Write};
use std::os::fd::{FromRawFd, OwnedFd};

use srdrone_mavlink::{connect, Autopilot, ConnectOptions, ServeOptions};
use srdrone_msg::{CommandState, LandedState, Vehicle, VehicleCommand};

/// A pty pair: the master, the slave kept open (a master whose slave has
/// no opener reads EIO), and the slave's path.
fn pty() -> (File, OwnedFd, String) {
    let (mut m, mut s) = (0, 0);
    let mut name = [0 as libc::c_char; 128];
    // Raw from the start: bytes sent before the far end opens its port
    // must not be echoed or rewritten by a cooked line discipline.
    // SAFETY: a zeroed termios is a valid value for cfmakeraw to fill in.
    let mut raw: libc::termios = unsafe { std::mem::zeroed() };
    // SAFETY: `raw` is a valid, exclusively borrowed termios.
    unsafe { libc::cfmakeraw(&mut raw) };
    // SAFETY: openpty writes two fds and a NUL-terminated name into the
    // buffers we own and reads the termios we pass; no window size.
    let rc = unsafe { libc::openpty(&mut m, &mut s, name.as_mut_ptr(), &raw, std::ptr::null()) };
    assert_eq!(rc, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both fds were just opened by openpty and are owned here only.
    let (master, slave) = unsafe { (File::from_raw_fd(m), OwnedFd::from_raw_fd(s)) };
    // SAFETY: openpty NUL-terminated the name.
    let path = unsafe { std::ffi::CStr::from_ptr(name.as_ptr()) }
        .to_string_lossy()
        .into_owned();
    (master, slave, path)
}

/// Copies bytes from `a` to `b` until either side fails.
fn pump(mut a: File, mut b: File) {
    std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        loop {
            match a.read(&mut buf) {
                Ok(0) | Err(_) => return,
                Ok(n) => {
                    if b.write_all(&buf[..n]).is_err() {
                        return;
                    }
                }
            }
        }
    });
}

#[test]
fn the_vehicle_flies_the_simulator_over_a_serial_link() {
    let (m1, _s1, server_tty) = pty();
    let (m2, _s2, vehicle_tty) = pty();
    pump(m1.try_clone().unwrap(), m2.try_clone().unwrap());
    pump(m2, m1);
    let served = common::serve_on(
        format!("serial:{server_tty}:57600"),
        0,
        common::empty_sim(),
        ServeOptions {
            log: false,
            ..Default::default()
        },
        None,
    );
    let mut v = connect(
        &format!("serial:{vehicle_tty}:57600"),
        ConnectOptions::default(),
    )
    .unwrap();
    assert_eq!(v.autopilot(), Some(Autopilot::Px4));
    assert!(v.describe().contains("serial:"), "{}", v.describe());
    let t = v.send_command(VehicleCommand::Arm);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    // PX4 wants the setpoint stream running (> 2 Hz) before OFFBOARD.
    spin_until(&mut v, 1.5, |_| false);
    let t = v.send_command(VehicleCommand::Takeoff { altitude_m: 1.0 });
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(
        spin_until(&mut v, 15.0, |v| (v.local_position().position.z - 1.0)
            .abs()
            < 0.1),
        "climb: {:?}",
        v.local_position()
    );
    let t = v.send_command(VehicleCommand::Land);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(spin_until(&mut v, 20.0, |v| v.status().landed == LandedState::OnGround));
    let t = v.send_command(VehicleCommand::Disarm);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    let st = v.stats();
    assert_eq!(st.bad_frames, 0, "{st:?}");
    assert!(st.received > 100, "{st:?}");
    drop(v);
    let report = served.stop();
    assert_eq!(report.bad_frames, 0, "{report:?}");
    assert!(report.setpoints > 20, "{report:?}");
}
