#!/usr/bin/python3
"""Translate an authors' Gazebo .world file (Zhefan-Xu/uav_simulator) into the `bounds`,
`static` and `moving` sections of a ViGO bench environment YAML, printed on stdout.

    tools/gazebo_world_to_yaml.py WORLD_FILE > fragment.yaml

How the world is read (see the authors' worlds README in the project's shared reference):
- the first saved <state> wins: a model's state pose replaces its <model><pose> (Gazebo
  classic applies the state when the world initialises); models without a state entry keep
  their <model><pose>;
- a collision's world pose is model pose * link pose * collision pose (planar: all roll and
  pitch are 0, which is checked); where the state gives a link pose, it is checked against
  the composition;
- every static <box> collision becomes `type: box` (centre, size, yaw); a thin slab lying on
  the floor (height <= 0.1 m, bottom at z <= 0.01 m) is a floor and is left out (reported in a
  comment); planes (ground_plane) are left out;
- every model with the obstaclePathPlugin becomes a `patrol` with the plugin's waypoints,
  speed <velocity> (default 1.0), turn_rate_rad_s <angular_velocity> (default 0.8; 0 with
  <orientation>0), `loop: true` for <loop>1, and `leg_timing: whole_seconds` (the plugin
  times each leg in whole seconds); its size is the nominal box in its name
  (`person1_0.5_0.5_1.8` -> 0.5 x 0.5 x 1.8), not its foot-plate collision.
Goals, start and the header are not in the world file: they are written by hand.
Standard library only.
"""

import math
import re
import sys
import xml.etree.ElementTree as ET

FLOOR_MAX_HEIGHT = 0.1
POSE_CHECK_TOL = 1e-3


def num(x, digits=5):
    """Shortest decimal text of x rounded to `digits` decimals."""
    s = f"{round(x, digits):.{digits}f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def parse_pose(elem):
    if elem is None or elem.text is None:
        return [0.0] * 6
    v = [float(t) for t in elem.text.split()]
    if len(v) != 6:
        raise ValueError(f"pose with {len(v)} numbers: '{elem.text}'")
    return v


def planar(p, what):
    if abs(p[3]) > 1e-6 or abs(p[4]) > 1e-6:
        raise ValueError(f"{what}: roll/pitch not zero ({p[3]}, {p[4]})")
    return (p[0], p[1], p[2], p[5])


def compose(a, b):
    """Planar pose a * b, each (x, y, z, yaw)."""
    c, s = math.cos(a[3]), math.sin(a[3])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2], a[3] + b[3])


def wrap(yaw):
    return math.atan2(math.sin(yaw), math.cos(yaw))


def main(path):
    world = ET.parse(path).getroot().find("world")
    if world is None:
        raise ValueError("no <world> element")
    state = world.find("state")
    state_models = {}
    if state is not None:
        for m in state.findall("model"):
            links = {l.get("name"): planar(parse_pose(l.find("pose")), f"state link {l.get('name')}")
                     for l in m.findall("link")}
            state_models[m.get("name")] = (planar(parse_pose(m.find("pose")), f"state model {m.get('name')}"),
                                           links)

    boxes, floors, movers, notes = [], [], [], []
    lo = [math.inf, math.inf]
    hi = [-math.inf, -math.inf]
    for model in world.findall("model"):
        name = model.get("name")
        plugin = None
        for p in model.findall("plugin"):
            if "obstaclePathPlugin" in (p.get("filename") or ""):
                plugin = p
        if plugin is not None:
            movers.append(person(name, plugin))
            continue
        if name in state_models:
            mpose, state_links = state_models[name]
            source = "state"
        else:
            mpose, state_links = planar(parse_pose(model.find("pose")), f"model {name}"), {}
            source = "model"
            notes.append(f"{name}: no <state> entry, placed at its <model><pose>")
        links = model.findall("link")
        for link in links:
            lname = link.get("name")
            lpose = compose(mpose, planar(parse_pose(link.find("pose")), f"link {name}/{lname}"))
            if lname in state_links:
                sp = state_links[lname]
                dyaw = abs(wrap(sp[3] - lpose[3]))
                if math.hypot(sp[0] - lpose[0], sp[1] - lpose[1]) > POSE_CHECK_TOL or dyaw > POSE_CHECK_TOL:
                    notes.append(f"{name}/{lname}: state link pose {sp} differs from the composition {lpose}")
            for col in link.findall("collision"):
                geom = col.find("geometry")
                if geom is None or geom.find("box") is None:
                    continue  # planes (ground) and the like
                size = [float(t) for t in geom.find("box").find("size").text.split()]
                cpose = compose(lpose, planar(parse_pose(col.find("pose")), f"collision {name}/{lname}"))
                label = name if len(links) == 1 else f"{name}_{lname}"
                label = re.sub(r"[^A-Za-z0-9_]", "_", label)
                if size[2] <= FLOOR_MAX_HEIGHT and cpose[2] - 0.5 * size[2] <= 0.01:
                    floors.append((label, cpose, size))
                    continue
                boxes.append((label, cpose, size, source))
                c, s = abs(math.cos(cpose[3])), abs(math.sin(cpose[3]))
                hx = 0.5 * (c * size[0] + s * size[1])
                hy = 0.5 * (s * size[0] + c * size[1])
                lo = [min(lo[0], cpose[0] - hx), min(lo[1], cpose[1] - hy)]
                hi = [max(hi[0], cpose[0] + hx), max(hi[1], cpose[1] + hy)]

    out = []
    out.append(f"# --- generated by tools/gazebo_world_to_yaml.py from {path.rsplit('/', 1)[-1]} ---")
    out.append(f"# Outer faces of the static boxes: x {num(lo[0], 3)}..{num(hi[0], 3)}, "
               f"y {num(lo[1], 3)}..{num(hi[1], 3)}.")
    for label, cpose, size in floors:
        out.append(f"# Left out: {label}, a {num(size[0])} x {num(size[1])} x {num(size[2])} m floor slab "
                   f"(top at z = {num(cpose[2] + 0.5 * size[2], 3)}; our floor plane stands for it).")
    for n in notes:
        out.append(f"# Note: {n}")
    out.append("static:")
    for label, cpose, size, _ in boxes:
        out.append(f"  - {{type: box, name: {label}, center: [{num(cpose[0])}, {num(cpose[1])}, {num(cpose[2])}], "
                   f"size: [{num(size[0])}, {num(size[1])}, {num(size[2])}], yaw: {num(cpose[3])}}}")
    out.append("moving:")
    for m in movers:
        out.append(m)
    out.append("# --- end of generated part ---")
    print("\n".join(out))


def person(name, plugin):
    def text(tag, default):
        e = plugin.find(tag)
        return e.text.strip() if e is not None and e.text is not None else default

    loop = text("loop", "0") not in ("0", "false")
    speed = float(text("velocity", "1.0"))
    turn = float(text("angular_velocity", "0.8"))
    if text("orientation", "1") in ("0", "false"):
        turn = 0.0
    pts = []
    for w in plugin.find("path").findall("waypoint"):
        v = [float(t) for t in w.text.split()]
        if abs(v[2]) > 1e-9:
            raise ValueError(f"{name}: waypoint z {v[2]} != 0 (not a walking person)")
        pts.append(f"[{num(v[0])}, {num(v[1])}]")
    m = re.match(r"^(.*?)_([0-9.]+)_([0-9.]+)_([0-9.]+)$", name)
    if not m:
        raise ValueError(f"{name}: no nominal size in the model name")
    label = m.group(1)
    size = f"[{num(float(m.group(2)))}, {num(float(m.group(3)))}, {num(float(m.group(4)))}]"
    loop_text = ", loop: true" if loop else ""
    return (f"  - {{pattern: patrol, name: {label}, waypoints: [{', '.join(pts)}]{loop_text}, speed: {num(speed)}, "
            f"turn_rate_rad_s: {num(turn)}, leg_timing: whole_seconds, size: {size}}}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: gazebo_world_to_yaml.py WORLD_FILE")
    main(sys.argv[1])
