"""MAVSDK (python `mavsdk` 4.1.0, native library) peer: discover, arm,
start offboard, fly to a point, land the vehicle served on 127.0.0.1:PORT.

Usage: mavsdk_fly.py PORT. Exits 0 on success, 1 with a reason.
"""
import math
import sys
import threading
import time

from mavsdk import ComponentType, Configuration, Mavsdk
from mavsdk.plugins.action import Action
from mavsdk.plugins.offboard import Offboard, PositionNedYaw
from mavsdk.plugins.telemetry import FlightMode, LandedState, Telemetry

PORT = int(sys.argv[1])


def fail(why):
    print("FAIL:", why, flush=True)
    sys.exit(1)


# Hard wall-clock bound, whatever the library does.
threading.Timer(90, lambda: (print("FAIL: overall deadline", flush=True), __import__("os")._exit(1))).start()

m = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
r = m.add_any_connection(f"udpout://127.0.0.1:{PORT}")
print("connection:", r, flush=True)
system = m.first_autopilot(15.0)
if system is None:
    fail("no autopilot discovered")
print("discovered autopilot", flush=True)
telemetry = Telemetry(system)
action = Action(system)
offboard = Offboard(system)


def pos():
    p = telemetry.position_velocity_ned().position
    return (p.north_m, p.east_m, p.down_m)


def wait(cond, secs, what):
    until = time.time() + secs
    while time.time() < until:
        try:
            if cond():
                return
        except Exception:  # telemetry not there yet
            pass
        time.sleep(0.1)
    fail(what)


wait(lambda: not math.isnan(pos()[0]), 10, "no position telemetry")
n0, e0, _ = pos()
action.arm()
wait(lambda: telemetry.armed(), 5, "not armed")
print("armed", flush=True)
offboard.set_position_ned(PositionNedYaw(n0, e0, -1.5, 0.0))
offboard.start()
wait(lambda: telemetry.flight_mode() == FlightMode.OFFBOARD, 5, "not in offboard")
print("offboard started", flush=True)
wait(lambda: abs(pos()[2] + 1.5) < 0.2, 20, "climb")
target = (n0 + 1.5, e0 - 0.5, -1.5)
offboard.set_position_ned(PositionNedYaw(*target, 30.0))
wait(lambda: math.dist(pos(), target) < 0.25, 25, "goto")
print("reached", pos(), flush=True)
action.land()
wait(lambda: telemetry.landed_state() == LandedState.ON_GROUND, 25, "land")
print("landed at", pos(), "mode", telemetry.flight_mode(), flush=True)
print("OK mavsdk", flush=True)
import os

os._exit(0)
