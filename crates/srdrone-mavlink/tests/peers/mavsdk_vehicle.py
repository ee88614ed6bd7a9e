"""A vehicle made of MAVSDK 4.1.0 server plugins, for srdrone's MavlinkVehicle to fly.

Usage: mavsdk_vehicle.py PORT   (listens on udpin://127.0.0.1:PORT as system 1, component 1)

What answers what:
* heartbeat, AUTOPILOT_VERSION, SET_MESSAGE_INTERVAL: MAVSDK itself (ComponentType.AUTOPILOT);
  MAVSDK announces MAV_TYPE_GENERIC / MAV_AUTOPILOT_GENERIC, there is no setting for PX4.
* ARM/DISARM, DO_SET_MODE, NAV_TAKEOFF: ActionServer. Scenario: the first arm request is refused
  (not armable: TEMPORARILY_REJECTED), then arming is allowed; the first OFFBOARD_DENIALS offboard
  requests are refused (guided mode not allowed: TEMPORARILY_REJECTED), then allowed; takeoff is
  not allowed (UNSUPPORTED); disarming is refused (TEMPORARILY_REJECTED) until on the ground again.
* LOCAL_POSITION_NED, ATTITUDE, EXTENDED_SYS_STATE, STATUSTEXT: TelemetryServer.
* SET_POSITION_TARGET_LOCAL_NED and NAV_LAND: MAVSDK has no offboard server plugin and ActionServer
  registers no NAV_LAND handler (no COMMAND_ACK at all), so this script takes both from
  MavlinkDirectServer and moves a kinematic point (1 m/s, 60 deg/s) towards the setpoint.

Prints one line per event; "READY" once serving; a "SUMMARY {json}" line when stdin closes or says
"quit", then exits 0. Hard deadline: 120 s.
"""
import json
import math
import os
import sys
import threading
import time

from mavsdk import ComponentType, Configuration, Mavsdk
from mavsdk.plugins.action_server import ActionServer, AllowableFlightModes
from mavsdk.plugins.action_server import FlightMode as AsMode
from mavsdk.plugins.mavlink_direct_server import MavlinkDirectServer, MavlinkMessage
from mavsdk.plugins.telemetry_server import (
    AngularVelocityBody,
    EulerAngle,
    LandedState,
    PositionNed,
    PositionVelocityNed,
    StatusText,
    StatusTextType,
    TelemetryServer,
    VelocityNed,
    VtolState,
)

PORT = int(sys.argv[1])
OFFBOARD_DENIALS = 2
START = (0.5, -0.25, 0.0)  # NED
START_YAW_DEG = 30.0  # NED heading


def say(*a):
    print(*a, flush=True)


threading.Timer(120, lambda: (say("FAIL: deadline"), os._exit(1))).start()

lock = threading.Lock()
st = {
    "pos": list(START),
    "vel": [0.0, 0.0, 0.0],
    "yaw": math.radians(START_YAW_DEG),
    "armed": False,
    "offboard": False,
    "landing": False,
    "on_ground": True,
    "target": None,
    "setpoints": 0,
    "masks": set(),
    "frames": set(),
    "targets_addressed": set(),
    "arm_denied": 0,
    "arm_ok": 0,
    "offboard_denied": 0,
    "offboard_ok": 0,
    "modes_denied": [],
    "disarm_denied": 0,
    "disarm_ok": 0,
    "takeoff_denied": 0,
    "lands": 0,
}

m = Mavsdk(Configuration.create_with_component_type(ComponentType.AUTOPILOT))
r = m.add_any_connection(f"udpin://127.0.0.1:{PORT}")
say("connection:", r)
sc = m.server_component(0)
action = ActionServer(sc)
telem = TelemetryServer(sc)
direct = MavlinkDirectServer(sc)

action.set_armable(False, False)
action.set_disarmable(False, False)
action.set_allow_takeoff(False)
action.set_allowable_flight_modes(AllowableFlightModes(can_guided_mode=False))


def on_arm(result, ad, _ud=None):
    ok = int(result) == 1  # ActionServerResult.SUCCESS
    with lock:
        if ad.arm:
            if ok:
                st["arm_ok"] += 1
                st["armed"] = True
                st["on_ground"] = True
            else:
                st["arm_denied"] += 1
                # Refused once, then armable.
                action.set_armable(True, True)
        else:
            if ok:
                st["disarm_ok"] += 1
                st["armed"] = False
                st["offboard"] = False
            else:
                st["disarm_denied"] += 1
    say("arm request", "arm" if ad.arm else "disarm", "accepted" if ok else "refused")


def on_mode(result, mode, _ud=None):
    ok = int(result) == 1
    with lock:
        if int(mode) == int(AsMode.OFFBOARD):
            if ok:
                st["offboard_ok"] += 1
                st["offboard"] = True
                st["landing"] = False
            else:
                st["offboard_denied"] += 1
                if st["offboard_denied"] >= OFFBOARD_DENIALS:
                    action.set_allowable_flight_modes(AllowableFlightModes(can_guided_mode=True))
        elif not ok:
            st["modes_denied"].append(int(mode))
        else:
            st["offboard"] = False
    say("mode request", AsMode(int(mode)).name if int(mode) in iter(AsMode) else int(mode),
        "accepted" if ok else "refused")


def on_takeoff(result, _v, _ud=None):
    with lock:
        if int(result) != 1:
            st["takeoff_denied"] += 1
    say("takeoff request", "accepted" if int(result) == 1 else "refused")


def on_setpoint(msg, _ud=None):
    try:
        f = json.loads(msg.fields_json)
    except ValueError:
        say("bad setpoint json", msg.fields_json)
        return
    with lock:
        st["setpoints"] += 1
        st["masks"].add(int(f.get("type_mask", -1)))
        st["frames"].add(int(f.get("coordinate_frame", -1)))
        st["targets_addressed"].add((int(f.get("target_system", -1)), int(f.get("target_component", -1))))
        mask = int(f.get("type_mask", 0))
        if not mask & 0x7:  # position used
            st["target"] = (float(f["x"]), float(f["y"]), float(f["z"]),
                            None if mask & 1024 else float(f["yaw"]))


def on_land(msg, _ud=None):
    # ActionServer has no NAV_LAND handler: acknowledge it here.
    with lock:
        st["lands"] += 1
        st["landing"] = True
        st["offboard"] = False
    ack = {"command": 21, "result": 0, "progress": 0, "result_param2": 0,
           "target_system": msg.system_id, "target_component": msg.component_id}
    direct.send_message(MavlinkMessage("COMMAND_ACK", 1, 1, msg.system_id, msg.component_id, json.dumps(ack)))
    try:
        action.set_flight_mode(AsMode.LAND)
    except Exception as e:  # reported, not fatal
        say("set_flight_mode(LAND) failed:", e)
    say("land request accepted")


action.subscribe_arm_disarm(on_arm)
action.subscribe_flight_mode_change(on_mode)
action.subscribe_takeoff(on_takeoff)
direct.subscribe_message("SET_POSITION_TARGET_LOCAL_NED", on_setpoint)
direct.subscribe_command(21, on_land)

quit_flag = threading.Event()


def read_stdin():
    for line in sys.stdin:
        if line.strip() == "quit":
            break
    quit_flag.set()


threading.Thread(target=read_stdin, daemon=True).start()

DT = 0.02
VMAX = 1.0
YAW_RATE = math.radians(60)
k = 0
say("READY")
while not quit_flag.is_set():
    with lock:
        p = st["pos"]
        v = [0.0, 0.0, 0.0]
        if st["armed"] and st["offboard"] and st["target"] is not None:
            tx, ty, tz, tyaw = st["target"]
            d = [tx - p[0], ty - p[1], tz - p[2]]
            n = math.sqrt(sum(c * c for c in d))
            step = min(n, VMAX * DT)
            if n > 1e-9:
                v = [c / n * step / DT for c in d]
                st["pos"] = p = [p[i] + d[i] / n * step for i in range(3)]
            if tyaw is not None:
                e = math.atan2(math.sin(tyaw - st["yaw"]), math.cos(tyaw - st["yaw"]))
                st["yaw"] += max(-YAW_RATE * DT, min(YAW_RATE * DT, e))
            st["on_ground"] = p[2] > -0.05 and tz >= -0.05
        elif st["landing"]:
            if p[2] < 0.0:
                p[2] = min(0.0, p[2] + 0.5 * DT)
                v = [0.0, 0.0, 0.5]
            else:
                if not st["on_ground"]:
                    say("landed at", [round(c, 2) for c in p])
                st["on_ground"] = True
                st["landing"] = False
                action.set_disarmable(True, True)
        if st["armed"] and not st["on_ground"]:
            action.set_disarmable(False, False)
        landed = LandedState.ON_GROUND if st["on_ground"] else LandedState.IN_AIR
        if st["landing"]:
            landed = LandedState.LANDING
        yaw = st["yaw"]
        pos = list(p)
    try:
        telem.publish_position_velocity_ned(
            PositionVelocityNed(PositionNed(*pos), VelocityNed(*v)))
        telem.publish_attitude(EulerAngle(0.0, 0.0, math.degrees(yaw), 0),
                               AngularVelocityBody(0.0, 0.0, 0.0))
        if k % 10 == 0:
            telem.publish_extended_sys_state(VtolState.MC, landed)
        if k % 100 == 0:
            telem.publish_status_text(StatusText(StatusTextType.INFO, "MAVSDK vehicle ready"))
    except Exception as e:
        say("publish failed:", e)
    k += 1
    time.sleep(DT)

with lock:
    summary = {key: (sorted(val) if isinstance(val, set) else val) for key, val in st.items()}
say("SUMMARY", json.dumps(summary))
os._exit(0)
