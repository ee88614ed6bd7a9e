#!/usr/bin/env python3
"""Writes the benchmark's training pool, tasks/train/*.toml.

The pool is disjoint from the 11 test tasks (tasks/*.toml): other
instructions, other targets, object positions and sizes. It feeds the
kNN examples of LLM-Planner(-HLP) and the building of the frozen experience
base by self-refinement. Deterministic: rerunning writes the same files.

Usage: python3 crates/srdrone-bench/tools/gen_train.py [REPO_ROOT]
"""
import os
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else "."
OUT = os.path.join(ROOT, "tasks", "train")

ROOM = """[start]
position = {{ x = {sx}, y = {sy}, z = 0.0 }}
yaw_deg = 0.0

[room]
min = {{ x = -5.0, y = -5.0, z = 0.0 }}
max = {{ x = 6.0, y = 5.0, z = 3.0 }}
"""
ROOM_TEXT = ("Indoor room, x from -5 to 6 m, y from -5 to 5 m, ceiling at 3 m (NWU frame: x forward at "
             "the start, y to the left, z up).\nThe drone starts landed at ({sx:g}, {sy:g}, 0) facing +x.")


def f(x):
    return f"{float(x):.1f}"


def g(x):
    return f"{float(x):g}"


def head(tid, title, cat, instr, reading, sx=0.0, sy=0.0):
    return (f'# Training task {tid} (benchmark training pool; never a test task).\n'
            f'id = "{tid}"\ntitle = "{title}"\ncategory = "{cat}"\ninstruction = "{instr}"\n'
            f'profile = "indoor-px4"\nreading = """\n{reading}\n"""\n\n'
            + ROOM.format(sx=f(sx), sy=f(sy)) + "\n")


def briefing(text, sx=0.0, sy=0.0, points=None):
    s = '[briefing]\ntext = """\n' + ROOM_TEXT.format(sx=sx, sy=sy) + "\n" + text + '\n"""\n'
    if points:
        s += "points = [" + ", ".join(
            f'{{ name = "{n}", position = {{ x = {f(x)}, y = {f(y)}, z = 0.0 }} }}' for n, x, y in points) + "]\n"
    return s + "\n"


tasks = []

# Path planning: L routes (forward then sideways), other distances.
L_INSTR = ["Go straight ahead first and then sideways to the goal point.",
           "Move forward, then strafe to the target point.",
           "First advance along x, then slide sideways to reach the target.",
           "Fly ahead, turn the route sideways and stop at the target point."]
for i, (tx, ty) in enumerate([(2.0, 2.0), (3.5, -1.0), (1.5, -2.5), (4.0, 2.5)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Forward then sideways to ({g(tx)}, {g(ty)})", "path_planning", L_INSTR[i],
             f"Forward to the corner ({g(tx)}, 0), then sideways to ({g(tx)}, {g(ty)}).")
    s += briefing(f"The target point is at ({g(tx)}, {g(ty)}).", points=[("target", tx, ty)])
    s += (f'[[success]]\nkind = "visit_in_order"\npoints = [[{f(tx)}, 0.0], [{f(tx)}, {f(ty)}]]\ntolerance_m = 0.3\n\n'
          f'[[success]]\nkind = "stay_near_path"\npath = [[0.0, 0.0], [{f(tx)}, 0.0], [{f(tx)}, {f(ty)}]]\nclosed = false\nmax_deviation_m = 0.4\n')
    tasks.append((tid, s))

# Path planning: squares / rectangles around a centre.
SQ_INSTR = ["Fly a {a} m square loop around the centre point.",
            "Circle the centre point along a {a} by {a} m square.",
            "Trace a square of side {a} m centred on the marked point.",
            "Do one square lap of {a} m around the centre point."]
for i, (cx, cy, a) in enumerate([(1.0, 1.0, 2.0), (-1.0, 0.5, 2.5), (2.0, -1.5, 1.5), (0.5, 2.0, 2.0)]):
    tid = f"TR{len(tasks)+1:02d}"
    h = a / 2
    c = [(cx - h, cy - h), (cx + h, cy - h), (cx + h, cy + h), (cx - h, cy + h)]
    pts = ", ".join(f"[{f(x)}, {f(y)}]" for x, y in c)
    s = head(tid, f"{g(a)}x{g(a)} square around ({g(cx)}, {g(cy)})", "path_planning",
             SQ_INSTR[i].format(a=g(a)),
             f"Visit the corners of the {g(a)} m square centred on ({g(cx)}, {g(cy)}) in cyclic order; stay near the edges.")
    s += briefing(f"The center point is at ({g(cx)}, {g(cy)}).", points=[("center", cx, cy)])
    s += (f'[[success]]\nkind = "visit_cycle"\npoints = [{pts}]\ntolerance_m = 0.3\neither_direction = true\n\n'
          f'[[success]]\nkind = "stay_near_path"\npath = [{pts}]\nclosed = true\nmax_deviation_m = 0.4\n')
    tasks.append((tid, s))

# Path planning: detours around a no-fly zone.
NFZ_INSTR = ["Keep out of the restricted area and fly to the target point.",
             "Reach the target point without crossing the no-fly zone.",
             "Go to the target while steering clear of the forbidden zone.",
             "Fly to the goal point around the no-fly area."]
for i, (tx, ty, x0, x1, y0, y1) in enumerate([(4.5, 0.0, 2.0, 3.0, -1.5, 1.5), (3.0, -2.0, 1.0, 2.0, -3.0, 0.0),
                                                (-3.0, 0.5, -2.0, -1.0, -1.0, 2.5), (3.5, 3.0, 1.5, 2.5, 1.0, 4.0)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Detour to ({g(tx)}, {g(ty)})", "path_planning", NFZ_INSTR[i],
             "Reach the target within 0.3 m, never inside the zone grown by the drone radius.")
    s += briefing(f"The target point is at ({g(tx)}, {g(ty)}). A no-fly zone covers x from {g(x0)} to {g(x1)} m and "
                  f"y from {g(y0)} to {g(y1)} m, from the floor to the ceiling.", points=[("target", tx, ty)])
    s += (f'[[briefing.objects]]\nid = "nfz-1"\nkind = "no_fly_zone"\n'
          f'polygon = [[{f(x0)}, {f(y0)}], [{f(x1)}, {f(y0)}], [{f(x1)}, {f(y1)}], [{f(x0)}, {f(y1)}]]\n\n'
          f'[[success]]\nkind = "reach"\npoint = [{f(tx)}, {f(ty)}]\ntolerance_m = 0.3\n\n'
          f'[[success]]\nkind = "avoid_no_fly_zones"\nmargin_m = 0.3\n')
    tasks.append((tid, s))

# Object searching: balloons, frames, landing marks at other places.
BAL = ["Search the room for the balloon.", "Spot the floating balloon.", "Locate a balloon somewhere in the room.",
       "Find where the balloon is."]
for i, (bx, by, bz) in enumerate([(-2.5, 2.0, 1.0), (2.5, 3.0, 1.5), (-3.0, -2.5, 1.3), (4.0, -1.0, 1.1)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Search for the balloon ({tid})", "object_searching", BAL[i],
             "A forward-camera detection of the balloon within 0.5 m of its true centre.")
    s += briefing("A balloon floats somewhere in the room; its position is unknown.")
    s += (f'[[hidden]]\nobject = {{ id = "balloon-1", kind = "balloon", center = {{ x = {f(bx)}, y = {f(by)}, z = {f(bz)} }}, radius = 0.25 }}\n'
          f'placement = {{ x = [-3.5, 4.5], y = [-3.5, 3.5], z = [0.8, 1.8], min_dist_from_start = 1.5 }}\n\n'
          f'[[success]]\nkind = "detect"\nclass = "balloon"\ntolerance_m = 0.5\n')
    tasks.append((tid, s))

MARK = ["Look for the landing pad on the ground.", "Find the landing marker lying on the floor.",
        "Search the floor for the landing pad.", "Spot the landing mark on the ground."]
for i, (mx, my) in enumerate([(-2.0, -1.5), (3.0, -2.5), (1.0, 3.0), (-2.5, 2.5)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Search for the landing mark ({tid})", "object_searching", MARK[i],
             "A down-camera detection of the landing mark within 0.3 m of its centre.")
    s += briefing("A landing mark (a square pad, about 0.6 m) lies somewhere on the floor; its position is unknown.")
    s += (f'[[hidden]]\nobject = {{ id = "mark-1", kind = "landing_mark", center = {{ x = {f(mx)}, y = {f(my)}, z = 0.0 }}, size = 0.6 }}\n'
          f'placement = {{ x = [-3.0, 4.0], y = [-3.0, 3.0], min_dist_from_start = 1.5 }}\n\n'
          f'[[success]]\nkind = "detect"\nclass = "landing_mark"\ntolerance_m = 0.3\ncamera = "down"\n')
    tasks.append((tid, s))

# Obstacle navigation: over cylinders, around boxes, through gates.
CYL = ["Pass over the column at 1.3 m altitude", "Clear the pillar by flying over it at 1.2 m",
       "Fly above the round obstacle at 1.1 m", "Go over the post at a height of 1.4 m"]
for i, (cx, cy, r, hgt, z) in enumerate([(2.0, 0.0, 0.25, 0.9, 1.3), (1.5, 1.0, 0.3, 0.7, 1.2),
                                         (2.5, -0.5, 0.2, 0.6, 1.1), (1.8, 0.4, 0.25, 1.0, 1.4)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Over the pillar ({tid})", "obstacle_navigation", CYL[i],
             f"Pass over the obstacle's footprint with z in [{g(z-0.2)}, {g(z+0.3)}]; no collision.")
    s += briefing(f"A cylinder (pillar) of radius {g(r)} m and height {g(hgt)} m stands on the floor at ({g(cx)}, {g(cy)}).")
    s += (f'[[briefing.objects]]\nid = "cylinder-1"\nkind = "cylinder"\ncenter = {{ x = {f(cx)}, y = {f(cy)}, z = 0.0 }}\n'
          f'radius = {r}\nheight = {hgt}\n\n'
          f'[[success]]\nkind = "pass_over"\nobject = "cylinder-1"\nz_min = {g(round(z-0.2, 2))}\nz_max = {g(round(z+0.3, 2))}\n\n'
          f'[[success]]\nkind = "clearance"\nobject = "cylinder-1"\nmin_m = 0.15\n')
    tasks.append((tid, s))

BOX = ["Get past the crate by going around it", "Steer around the block in front of you",
       "Go round the cuboid obstacle", "Bypass the box standing ahead"]
for i, (bx, by, w, xreach) in enumerate([(2.0, 0.0, 1.0, 3.2), (1.5, -0.3, 0.6, 2.6), (2.5, 0.2, 0.8, 3.5),
                                          (1.8, 0.0, 1.2, 3.0)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Around the box ({tid})", "obstacle_navigation", BOX[i],
             f"Reach x >= {g(xreach)} by going around the obstacle, keeping clearance.")
    s += briefing(f"A box obstacle of {g(w)} x {g(w)} x 3 m stands at ({g(bx)}, {g(by)}), from the floor to the ceiling.")
    s += (f'[[briefing.objects]]\nid = "box-1"\nkind = "box"\ncenter = {{ x = {f(bx)}, y = {f(by)}, z = 1.5 }}\n'
          f'size = {{ x = {f(w)}, y = {f(w)}, z = 3.0 }}\n\n'
          f'[[success]]\nkind = "reach_region"\nx_min = {f(xreach)}\n\n'
          f'[[success]]\nkind = "clearance"\nobject = "box-1"\nmin_m = 0.15\n')
    tasks.append((tid, s))

GATE = ["Pass through the square gate", "Fly through the frame ahead", "Go through the opening of the frame",
        "Thread the gate in front of you"]
for i, (gx, gz) in enumerate([(2.0, 1.2), (2.5, 1.0), (1.8, 1.5), (3.0, 1.3)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Through the gate ({tid})", "obstacle_navigation", GATE[i],
             "Cross the frame's plane inside its opening; no collision.")
    s += briefing(f"A square frame (gate) stands at ({g(gx)}, 0), its opening facing the drone; the height of the "
                  "opening is not known.", points=[("frame", gx, 0.0)])
    s += (f'[[hidden]]\nobject = {{ id = "frame-1", kind = "frame", center = {{ x = {f(gx)}, y = 0.0, z = {f(gz)} }}, yaw_deg = 0.0, opening = 1.0, bar = 0.08 }}\n\n'
          f'[[success]]\nkind = "cross_frame"\nobject = "frame-1"\n')
    tasks.append((tid, s))

# Composite: land on a mark beyond a zone.
COMP = ["Keep clear of the no-fly zone and touch down on the landing pad",
        "Avoid the restricted zone, then land on the landing mark",
        "Land on the landing marker without entering the no-fly area",
        "Skirt the no-fly zone and set down on the landing pad"]
for i, (x0, x1, y0, y1, mx, my) in enumerate([(1.0, 2.0, -1.5, 1.5, 3.5, 0.5), (2.0, 3.0, -1.0, 2.0, 4.2, 1.0),
                                               (1.5, 2.5, -2.5, 0.5, 3.8, -1.0), (1.2, 2.2, -1.0, 1.0, 3.6, -0.5)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Land on the mark past the zone ({tid})", "composite", COMP[i],
             "Land within 0.3 m of the hidden mark; never enter the no-fly zone.")
    s += briefing(f"A no-fly zone covers x from {g(x0)} to {g(x1)} m and y from {g(y0)} to {g(y1)} m, from the floor to the "
                  "ceiling. A landing mark (a square pad, about 0.6 m) lies on the floor somewhere beyond the zone; its "
                  "exact position is unknown.")
    s += (f'[[briefing.objects]]\nid = "nfz-1"\nkind = "no_fly_zone"\n'
          f'polygon = [[{f(x0)}, {f(y0)}], [{f(x1)}, {f(y0)}], [{f(x1)}, {f(y1)}], [{f(x0)}, {f(y1)}]]\n\n'
          f'[[hidden]]\nobject = {{ id = "mark-1", kind = "landing_mark", center = {{ x = {f(mx)}, y = {f(my)}, z = 0.0 }}, size = 0.6 }}\n'
          f'placement = {{ x = [{f(x1+0.8)}, 5.0], y = [{f(y0)}, {f(y1)}], avoid = ["nfz-1"], clearance_m = 0.5 }}\n\n'
          f'[[success]]\nkind = "land_on"\nobject = "mark-1"\ntolerance_m = 0.3\n\n'
          f'[[success]]\nkind = "avoid_no_fly_zones"\nmargin_m = 0.3\n')
    tasks.append((tid, s))

# Composite: find and cross a gate whose position along x is unknown.
FC = ["Search for the gate and fly through it", "Find the square frame, then pass through it",
      "Look for the frame and go through its opening", "Locate the gate and cross it"]
for i, (gx, gy, gz) in enumerate([(2.5, 0.0, 1.2), (3.0, 0.5, 1.1), (2.2, -0.4, 1.4), (3.5, 0.0, 1.3)]):
    tid = f"TR{len(tasks)+1:02d}"
    s = head(tid, f"Find and cross the gate ({tid})", "composite", FC[i],
             "Detect the frame, then cross its plane inside the opening; no collision.")
    s += briefing("A square frame (gate) stands somewhere ahead of the drone, its opening facing it; its exact "
                  "position and height are unknown.")
    s += (f'[[hidden]]\nobject = {{ id = "frame-1", kind = "frame", center = {{ x = {f(gx)}, y = {f(gy)}, z = {f(gz)} }}, yaw_deg = 0.0, opening = 1.0, bar = 0.08 }}\n\n'
          f'[[success]]\nkind = "cross_frame"\nobject = "frame-1"\n')
    tasks.append((tid, s))

os.makedirs(OUT, exist_ok=True)
for tid, text in tasks:
    with open(os.path.join(OUT, f"{tid.lower()}.toml"), "w") as fh:
        fh.write(text)
print(f"wrote {len(tasks)} training tasks to {OUT}")
