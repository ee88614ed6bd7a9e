"""pymavlink peer: discover, stream setpoints, OFFBOARD, arm, fly to a point, land.

Usage: pymavlink_fly.py PORT   (the vehicle serves udpin:127.0.0.1:PORT)
Prints one line per step; exits 0 on success, 1 with a reason on failure.
"""
import math
import sys
import time

from pymavlink import mavutil

PORT = int(sys.argv[1])
DEADLINE = time.time() + 60
MASK_POS_YAW = 0x09F8  # position + yaw


def fail(why):
    print("FAIL:", why, flush=True)
    sys.exit(1)


m = mavutil.mavlink_connection(f"udpout:127.0.0.1:{PORT}", source_system=255, source_component=190)
state = {"pos": None, "hb": None, "landed": None, "acks": []}


def pump(secs):
    until = time.time() + secs
    while time.time() < until:
        msg = m.recv_match(blocking=True, timeout=0.02)
        if msg is None:
            continue
        t = msg.get_type()
        if t == "HEARTBEAT" and msg.autopilot == mavutil.mavlink.MAV_AUTOPILOT_PX4:
            state["hb"] = msg
        elif t == "LOCAL_POSITION_NED":
            state["pos"] = (msg.x, msg.y, msg.z)
        elif t == "EXTENDED_SYS_STATE":
            state["landed"] = msg.landed_state
        elif t == "COMMAND_ACK":
            state["acks"].append((msg.command, msg.result))
        if time.time() > DEADLINE:
            fail("overall deadline")


def heartbeat():
    m.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)


def setpoint(n, e, d, yaw=0.0):
    m.mav.set_position_target_local_ned_send(
        0, 1, 1, mavutil.mavlink.MAV_FRAME_LOCAL_NED, MASK_POS_YAW, n, e, d, 0, 0, 0, 0, 0, 0, yaw, 0)


def command(cmd, *p, want=0, secs=3.0):
    p = list(p) + [0] * (7 - len(p))
    state["acks"].clear()
    m.mav.command_long_send(1, 1, cmd, 0, *p)
    until = time.time() + secs
    while time.time() < until:
        pump(0.05)
        for c, r in state["acks"]:
            if c == cmd:
                return r
    fail(f"no COMMAND_ACK for {cmd}")


# Discover.
for _ in range(100):
    heartbeat()
    pump(0.1)
    if state["hb"] is not None and state["pos"] is not None:
        break
else:
    fail("no PX4 heartbeat")
print("heartbeat: mode", mavutil.mode_string_v10(state["hb"]), flush=True)

# OFFBOARD without a stream must be refused.
r = command(mavutil.mavlink.MAV_CMD_DO_SET_MODE, 1, 6, 0)
if r == 0:
    fail("OFFBOARD accepted without a setpoint stream")
print("offboard without stream refused:", r, flush=True)

# Stream for 1.2 s, then OFFBOARD and arm while streaming.
x0, y0, _ = state["pos"]
target = (x0, y0, -1.5)
t_end = time.time() + 1.2
while time.time() < t_end:
    setpoint(*target)
    pump(0.05)


def stream_command(cmd, *p):
    # Keep streaming while waiting for the ack.
    p = list(p) + [0] * (7 - len(p))
    state["acks"].clear()
    m.mav.command_long_send(1, 1, cmd, 0, *p)
    until = time.time() + 3
    while time.time() < until:
        setpoint(*target)
        pump(0.05)
        for c, r in state["acks"]:
            if c == cmd:
                return r
    fail(f"no COMMAND_ACK for {cmd}")


if stream_command(mavutil.mavlink.MAV_CMD_DO_SET_MODE, 1, 6, 0) != 0:
    fail("OFFBOARD refused with a stream")
if stream_command(mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) != 0:
    fail("arming refused")
print("offboard + armed", flush=True)


def fly_to(tgt, secs):
    global target
    target = tgt
    until = time.time() + secs
    while time.time() < until:
        setpoint(*target)
        heartbeat()
        pump(0.05)
        p = state["pos"]
        if p and math.dist(p, target) < 0.2:
            return True
    return False


if not fly_to((x0, y0, -1.5), 15):
    fail(f"climb: at {state['pos']}")
print("climbed to", state["pos"], flush=True)
if not fly_to((x0 + 1.0, y0 + 0.5, -1.5), 15):
    fail(f"goto: at {state['pos']}")
if mavutil.mode_string_v10(state["hb"]) != "OFFBOARD":
    fail("not in OFFBOARD: " + mavutil.mode_string_v10(state["hb"]))
print("reached", state["pos"], flush=True)

if command(mavutil.mavlink.MAV_CMD_NAV_LAND) != 0:
    fail("land refused")
until = time.time() + 20
while time.time() < until and state["landed"] != mavutil.mavlink.MAV_LANDED_STATE_ON_GROUND:
    heartbeat()
    pump(0.1)
if state["landed"] != mavutil.mavlink.MAV_LANDED_STATE_ON_GROUND:
    fail(f"did not land: {state['pos']}")
print("landed at", state["pos"], flush=True)
if command(mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0) != 0:
    fail("disarm refused")
print("OK pymavlink", flush=True)
