#!/usr/bin/env python3
"""Generates doornav's shipped worlds: ROS maps (YAML + P5 PGM) and scenarios.

The maps hold static structure only: walls, door frames and hinges, furniture.
Door leaves are not in the maps; they live in the scenarios as parametrised doors.
Run from anywhere: `python3 maps/make_worlds.py` rewrites the files in maps/.
Only the Python standard library is used.
"""

import argparse
import json
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
RES = 0.05
FREE, OCC, UNKNOWN = 254, 0, 205
WALL = 0.1          # wall thickness (m)
LEAF_HALF = 0.02    # half a leaf's thickness (boards are 4 cm)
# A door hangs flush with the side it swings toward: a door opening into a room
# sits in its frame flush with the room side, so from the corridor its closed
# leaf is recessed by the wall thickness minus the leaf's (6 cm); a door opening
# into the corridor is flush with the corridor wall (the paper's Fig. 3 door 2,
# indistinguishable from the wall when closed).
HALF_PI = math.pi / 2
FULL = 1.75         # opening range limit (rad, about 100 deg)


class Grid:
    def __init__(self, x0, y0, x1, y1, rotation=0.0):
        """The building's [x0, x1] x [y0, y1]; with a rotation (rad), the
        building turned that far about the origin, in a grid that holds it."""
        self.rotation = rotation
        if rotation:
            corners = [rotate((x, y), rotation) for x in (x0, x1) for y in (y0, y1)]
            x0 = math.floor(min(c[0] for c in corners) / RES) * RES
            y0 = math.floor(min(c[1] for c in corners) / RES) * RES
            x1 = max(c[0] for c in corners)
            y1 = max(c[1] for c in corners)
        self.x0, self.y0 = x0, y0
        self.w = int(round((x1 - x0) / RES))
        self.h = int(round((y1 - y0) / RES))
        self.cells = [[UNKNOWN] * self.w for _ in range(self.h)]  # row 0 = min y

    def rect(self, xa, ya, xb, yb, value):
        """Sets every cell whose centre lies inside [xa, xb] x [ya, yb] (of
        the building, turned with it)."""
        xa, xb = min(xa, xb), max(xa, xb)
        ya, yb = min(ya, yb), max(ya, yb)
        corners = [rotate((x, y), self.rotation) for x in (xa, xb) for y in (ya, yb)]
        i0 = max(0, int((min(c[0] for c in corners) - self.x0) / RES) - 1)
        i1 = min(self.w, int((max(c[0] for c in corners) - self.x0) / RES) + 2)
        j0 = max(0, int((min(c[1] for c in corners) - self.y0) / RES) - 1)
        j1 = min(self.h, int((max(c[1] for c in corners) - self.y0) / RES) + 2)
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        for j in range(j0, j1):
            cy = self.y0 + (j + 0.5) * RES
            row = self.cells[j]
            for i in range(i0, i1):
                cx = self.x0 + (i + 0.5) * RES
                bx, by = c * cx + s * cy, -s * cx + c * cy  # in the building's frame
                if xa < bx < xb and ya < by < yb:
                    row[i] = value

    def save(self, name, out_dir=HERE):
        pgm = os.path.join(out_dir, name + ".pgm")
        with open(pgm + ".tmp", "wb") as f:
            f.write(b"P5\n%d %d\n255\n" % (self.w, self.h))
            for j in reversed(range(self.h)):  # image row 0 is the top (max y)
                f.write(bytes(self.cells[j]))
        os.replace(pgm + ".tmp", pgm)
        yaml = os.path.join(out_dir, name + ".yaml")
        with open(yaml + ".tmp", "w") as f:
            f.write("image: %s.pgm\nmode: trinary\nresolution: %.2f\n"
                    "origin: [%.2f, %.2f, 0.0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
                    % (name, RES, self.x0, self.y0))
        os.replace(yaml + ".tmp", yaml)


def rotate(p, angle):
    """p turned by angle (rad) about the origin."""
    c, s = math.cos(angle), math.sin(angle)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def door(id_, hinge, length, closed_heading, rng):
    return {"id": id_, "hinge": [round(hinge[0], 3), round(hinge[1], 3)],
            "length": length, "closed_heading": round(closed_heading, 6),
            "opening_range": [round(rng[0], 4), round(rng[1], 4)]}


def wall_door(id_, wall_y, side, x_hinge, length, hinge_at, swing):
    """A door in a horizontal wall whose corridor-side face is at wall_y.

    side: +1 when the wall lies above the corridor (its face looks down, -y),
          -1 when below. hinge_at: "left" (leaf points +x when closed) or
          "right". swing: "room" (away from the corridor) or "corridor".
    Returns (door dict, (gap_x0, gap_x1)).
    """
    offset = (WALL - LEAF_HALF) if swing == "room" else LEAF_HALF
    y = wall_y + side * offset
    heading = 0.0 if hinge_at == "left" else math.pi
    # Which rotation sense moves the leaf toward +y?
    toward_plus_y = +1 if hinge_at == "left" else -1
    toward_room = toward_plus_y * side          # the room lies on the wall's side
    sense = toward_room if swing == "room" else -toward_room
    rng = [0.0, FULL] if sense > 0 else [-FULL, 0.0]
    gap = (x_hinge, x_hinge + length) if hinge_at == "left" else (x_hinge - length, x_hinge)
    return door(id_, (x_hinge, y), length, heading, rng), gap


def open_angle(d, fraction):
    """An angle at `fraction` of the way to fully open (signed like the range)."""
    lo, hi = d["opening_range"]
    full = hi if abs(hi) >= abs(lo) else lo
    return round(fraction * full, 4)


def write_json(name, obj, out_dir=HERE):
    path = os.path.join(out_dir, name)
    text = json.dumps(obj, indent=2)
    with open(path + ".tmp", "w") as f:
        f.write(text + "\n")
    os.replace(path + ".tmp", path)


def laser():
    return {"fov": 4.712389, "beams": 541, "max_range": 30.0, "sigma": 0.01,
            "short_rate": 0.0, "dropout_rate": 0.0, "rate_hz": 10, "mount": [0.2, 0.0, 0.0]}


def building(g, L, W, south_rooms, north_rooms, north_top):
    """A corridor [0, L] x [0, W] with rooms on both sides (south down to
    -4.1 m, north up to north_top), outer walls and room partitions."""
    g.rect(0, 0, L, W, FREE)
    g.rect(0, -4.1, L, -WALL, FREE)
    g.rect(0, W + WALL, L, north_top, FREE)
    g.rect(-WALL, -4.2, 0, north_top + WALL, OCC)
    g.rect(L, -4.2, L + WALL, north_top + WALL, OCC)
    g.rect(-WALL, -4.2, L + WALL, -4.1, OCC)
    g.rect(-WALL, north_top, L + WALL, north_top + WALL, OCC)
    g.rect(0, -WALL, L, 0, OCC)
    g.rect(0, W, L, W + WALL, OCC)
    for x in south_rooms[1:-1]:
        g.rect(x - WALL / 2, -4.1, x + WALL / 2, -WALL, OCC)
    for x in north_rooms[1:-1]:
        g.rect(x - WALL / 2, W + WALL, x + WALL / 2, north_top, OCC)


def corridor_doors(g, W, spec):
    """Doors in the corridor walls, (id, wall, x_hinge, length, hinge end,
    swing) each; their doorways are free in the static map."""
    doors = []
    for id_, wall, xh, length, hinge_at, swing in spec:
        wall_y, side = (0.0, -1) if wall == "south" else (W, +1)
        d, (gx0, gx1) = wall_door(id_, wall_y, side, xh, length, hinge_at, swing)
        ya, yb = (-WALL, 0.0) if wall == "south" else (W, W + WALL)
        g.rect(gx0, ya, gx1, yb, FREE)
        doors.append(d)
    return doors


# --------------------------------------------------------------------------
# corridor: the paper's Fig. 1 / Fig. 4 corridor, 30 m x 2 m, rooms both sides.
# --------------------------------------------------------------------------
def corridor():
    g = Grid(-1.0, -5.0, 31.0, 7.0)
    L, W = 30.0, 2.0
    south_rooms = [0.0, 5.5, 11.0, 16.5, 22.0, 30.0]
    north_rooms = [0.0, 8.0, 13.0, 18.5, 24.0, 30.0]
    building(g, L, W, south_rooms, north_rooms, 6.1)
    # The corridor is not symmetric (real ones seldom are): an alcove in the
    # south wall between d7 and d9, and a cabinet against the north wall near
    # the west end.
    g.rect(22.6, -0.9, 24.2, 0.0, FREE)
    g.rect(22.5, -1.0, 24.3, -0.9, OCC)
    g.rect(22.5, -1.0, 22.6, -WALL, OCC)
    g.rect(24.2, -1.0, 24.3, -WALL, OCC)
    g.rect(1.5, 1.6, 2.3, W, OCC)
    # Furniture, so the rooms differ: desks and cabinets.
    furniture = [(1.0, -3.9, 2.6, -3.1), (6.5, -1.6, 7.3, -0.8), (9.5, -3.9, 10.7, -3.3),
                 (12.0, -3.0, 13.2, -2.2), (17.5, -3.9, 18.1, -2.4), (23.0, -2.0, 24.4, -1.4),
                 (28.5, -3.9, 29.8, -3.2), (1.0, 5.0, 2.2, 5.9), (9.0, 4.5, 10.0, 5.8),
                 (14.0, 3.0, 14.6, 4.5), (20.0, 5.2, 22.5, 5.9), (25.0, 3.2, 25.8, 4.0),
                 (29.0, 4.8, 29.8, 5.9)]
    for r in furniture:
        g.rect(*r, OCC)
    # Doors: (id, wall, x_hinge, length, hinge end, swing).
    spec = [("d1", "south", 3.0, 0.9, "left", "room"),
            ("d2", "north", 5.5, 0.9, "left", "room"),
            ("d3", "south", 8.9, 0.9, "right", "room"),
            ("d4", "north", 11.4, 0.9, "right", "room"),
            ("d5", "south", 13.0, 1.0, "left", "room"),
            ("d6", "north", 15.5, 1.0, "left", "room"),
            # The two nearly opposing doors: they swing into the corridor and,
            # when open, force the robot into two tight curves (paper Sec. V-B).
            ("d7", "south", 19.0, 0.8, "left", "corridor"),
            ("d8", "north", 20.8, 0.8, "right", "corridor"),
            ("d9", "south", 25.9, 0.9, "right", "room"),
            ("d10", "north", 27.0, 0.9, "left", "room")]
    doors = corridor_doors(g, W, spec)
    g.save("corridor")
    return doors


def corridor_scenarios(doors):
    base = {"map": "corridor.yaml", "robot": {"start": [1.0, 1.0, 0.0], "radius": 0.3,
                                              "speed": 0.5},
            "laser": laser(), "odometry_noise": [0.05, 0.01, 0.05, 0.01], "seed": 1}
    straight = [[29.0, 1.0]]
    # Around the open d7 (south, x = 19.0) and d8 (north, x = 20.8).
    weave = [[17.2, 1.0], [19.0, 1.5], [20.8, 0.5], [22.6, 1.0], [29.0, 1.0]]

    def with_angles(name, angles, route, doc):
        s = dict(base)
        s["name"] = name
        s["description"] = doc
        s["doors"] = [dict(d, angle=angles[d["id"]]) for d in doors]
        s["route"] = route
        write_json(name + ".scenario.json", s)

    with_angles("corridor-closed", {d["id"]: 0.0 for d in doors}, straight,
                "Fig. 5: every door closed; the robot drives the corridor once.")
    with_angles("corridor-open", {d["id"]: open_angle(d, 0.9) for d in doors}, weave,
                "Fig. 6: every door open (90 % of its range, about 90 deg); d7 and d8 "
                "swing into the corridor and force two tight curves.")
    partial = [0.35, 0.7, 1.05, 0.5, 0.9, 0.6, 1.0, 1.0, 0.45, 0.8]  # 20-60 deg
    with_angles("corridor-partial",
                {d["id"]: round(math.copysign(a, sum(d["opening_range"])), 4)
                 for d, a in zip(doors, partial)}, weave,
                "Fig. 7: doors partially open, between 20 and 60 deg.")

    # Sec. V-A mapping run: back and forth, doors change between the passes
    # (while the robot turns at the far end), two people walk the corridor.
    pass_a = {"d1": 0.0, "d2": 1.2, "d3": 0.6, "d4": 0.0, "d5": 0.0, "d6": 1.5,
              "d7": 0.0, "d8": 0.5, "d9": 1.4, "d10": 0.0}
    pass_b = {"d1": -1.3, "d2": 0.0, "d3": 1.5, "d4": -0.9, "d5": 0.0, "d6": 0.4,
              "d7": 0.6, "d8": 0.0, "d9": 0.0, "d10": 1.1}
    s = dict(base)
    s["name"] = "corridor-mapping"
    s["description"] = ("Sec. V-A: drive the corridor and back; the doors change state "
                        "between the passes (d5 never moves, so it cannot be detected); "
                        "two people walk in the corridor.")
    s["doors"] = []
    for d in doors:
        a, b = pass_a[d["id"]], pass_b[d["id"]]
        sign = 1 if sum(d["opening_range"]) > 0 else -1
        a, b = sign * abs(a), sign * abs(b)
        s["doors"].append(dict(d, angle=a, schedule=[[0.0, a], [60.0, b]]))
    s["route"] = [[29.0, 1.0], [1.0, 1.0]]
    s["people"] = [{"radius": 0.25, "speed": 0.7, "path": [[2.0, 0.35], [17.5, 0.35]]},
                   {"radius": 0.25, "speed": 0.5, "path": [[28.5, 1.68], [22.5, 1.68]]}]
    s["seed"] = 3
    write_json("corridor-mapping.scenario.json", s)


# --------------------------------------------------------------------------
# room-two-doors: the Fig. 11 world.
# --------------------------------------------------------------------------
def room_two_doors():
    g = Grid(-1.0, -1.0, 21.0, 10.0)
    W = 2.0
    L = 20.0
    g.rect(0, 0, L, W, FREE)                  # corridor
    g.rect(1.0, W + WALL, 15.0, 8.0, FREE)    # the room
    g.rect(-WALL, -WALL, L + WALL, 0, OCC)    # south wall
    g.rect(-WALL, -WALL, 0, W + WALL, OCC)    # west end
    g.rect(L, -WALL, L + WALL, W + WALL, OCC)  # east end
    g.rect(-WALL, W, L + WALL, W + WALL, OCC)  # corridor / room wall
    g.rect(1.0 - WALL, W, 1.0, 8.0 + WALL, OCC)
    g.rect(15.0, W, 15.0 + WALL, 8.0 + WALL, OCC)
    g.rect(1.0 - WALL, 8.0, 15.0 + WALL, 8.0 + WALL, OCC)
    for r in [(2.0, 6.5, 4.0, 7.5), (6.0, 4.0, 8.5, 5.0), (12.5, 6.8, 14.5, 7.9),
              (1.0, 3.5, 1.6, 5.5), (17.0, 0.0, 18.0, 0.4)]:
        g.rect(*r, OCC)
    left, gl = wall_door("left", W, +1, 3.5, 1.0, "left", "room")
    right, gr = wall_door("right", W, +1, 12.5, 1.0, "right", "room")
    for gx0, gx1 in (gl, gr):
        g.rect(gx0, W, gx1, W + WALL, FREE)
    g.save("room-two-doors")
    s = {"name": "room-two-doors",
         "description": ("Fig. 11: a room reachable through two doors, the left open and "
                         "the right closed. The robot starts in the corridor nearer the right "
                         "door; subgoal 1 is inside the room, goal 2 at the corridor's west "
                         "end. Ignoring door states sends the robot to the closed right door "
                         "first, and back."),
         "map": "room-two-doors.yaml",
         "doors": [dict(left, angle=round(HALF_PI, 4)), dict(right, angle=0.0)],
         "robot": {"start": [9.5, 1.0, 0.0], "radius": 0.3, "speed": 0.5},
         "goals": [[8.5, 5.5, HALF_PI], [1.0, 1.0, math.pi]],
         "laser": laser(), "odometry_noise": [0.05, 0.01, 0.05, 0.01], "seed": 1}
    write_json("room-two-doors.scenario.json", s)


# --------------------------------------------------------------------------
# office: a second mapping world with other door positions (20 m x 2.4 m
# corridor, rooms on both sides, doors swinging either way, people crossing).
# --------------------------------------------------------------------------
def office():
    g = Grid(-1.0, -5.0, 21.0, 7.5)
    L, W = 20.0, 2.4
    south_rooms = [0.0, 4.0, 9.0, 14.0, 20.0]
    north_rooms = [0.0, 6.5, 12.0, 20.0]
    building(g, L, W, south_rooms, north_rooms, 6.5)
    for r in [(0.5, -3.8, 1.5, -2.8), (5.0, -2.0, 6.2, -1.2), (10.5, -3.9, 12.5, -3.3),
              (15.5, -1.5, 16.3, -0.7), (1.0, 5.2, 3.0, 6.2), (8.0, 3.2, 9.0, 4.4),
              (15.0, 5.0, 18.0, 6.2)]:
        g.rect(*r, OCC)
    spec = [("o1", "south", 1.8, 0.9, "right", "room"),
            ("o2", "north", 2.5, 1.0, "left", "room"),
            ("o3", "south", 6.0, 0.8, "left", "corridor"),
            ("o4", "north", 9.8, 0.9, "right", "room"),
            ("o5", "south", 11.2, 1.0, "right", "room"),
            ("o6", "north", 14.5, 0.9, "left", "corridor"),
            ("o7", "south", 16.5, 0.9, "left", "room")]
    doors = corridor_doors(g, W, spec)
    g.save("office")
    pass_a = {"o1": 1.3, "o2": 0.0, "o3": 0.3, "o4": 1.0, "o5": 0.0, "o6": 0.9, "o7": 0.5}
    pass_b = {"o1": 0.0, "o2": 1.4, "o3": 1.2, "o4": 0.0, "o5": 1.2, "o6": 0.2, "o7": 1.5}
    s = {"name": "office-mapping",
         "description": ("A second mapping world: other door positions, doors swinging "
                         "either way (o3, o6 into the corridor), two people crossing the "
                         "corridor's length; the doors change at t = 45 s."),
         "map": "office.yaml", "doors": [],
         "robot": {"start": [1.0, 1.2, 0.0], "radius": 0.3, "speed": 0.5},
         "route": [[19.0, 1.2], [1.0, 1.2]],
         "laser": laser(), "odometry_noise": [0.05, 0.01, 0.05, 0.01],
         "people": [{"radius": 0.25, "speed": 0.6, "path": [[2.0, 0.4], [12.0, 0.4]]},
                    {"radius": 0.25, "speed": 0.5, "path": [[18.0, 2.0], [8.0, 2.0]]}],
         "seed": 5}
    for d in doors:
        sign = 1 if sum(d["opening_range"]) > 0 else -1
        a, b = sign * pass_a[d["id"]], sign * pass_b[d["id"]]
        s["doors"].append(dict(d, angle=a, schedule=[[0.0, a], [45.0, b]]))
    write_json("office-mapping.scenario.json", s)


# --------------------------------------------------------------------------
# random-SEED: a mapping world drawn at random, for testing the mapper on
# worlds it was not tuned on: corridor length and width, rooms, 4-6 doors
# (either wall, hinged left or right, swinging into the room or the
# corridor, 0.8-1.0 m), their two angles, one person walking the corridor
# and one crossing it. The doors change once while the robot is near the far
# end; the robot drives there and back.
# --------------------------------------------------------------------------
def random_world(seed, out_dir, rotate_deg=0.0):
    rnd = random.Random(seed)
    rotation = math.radians(rotate_deg)
    L = rnd.choice([14.0, 16.0, 18.0, 20.0, 22.0])
    W = rnd.choice([1.8, 2.0, 2.2, 2.4])
    north_top = round(W + WALL + rnd.uniform(3.5, 4.5), 1)

    def partitions():
        xs, x = [0.0], 0.0
        while True:
            x = round(x + rnd.uniform(3.5, 6.0), 1)
            if x > L - 3.0:
                break
            xs.append(x)
        return xs + [L]

    rooms = {"south": partitions(), "north": partitions()}
    g = Grid(-1.0, -5.0, L + 1.0, north_top + 1.0, rotation)
    building(g, L, W, rooms["south"], rooms["north"], north_top)
    # Furniture deep in the rooms, clear of every door's swing.
    for wall, xs in rooms.items():
        for x0, x1 in zip(xs, xs[1:]):
            if rnd.random() < 0.6:
                w, d = rnd.uniform(0.6, 1.6), rnd.uniform(0.4, 0.8)
                fx = rnd.uniform(x0 + 0.3, x1 - 0.3 - w)
                fy = (-4.0, -4.0 + d) if wall == "south" else (north_top - 0.1 - d, north_top - 0.1)
                g.rect(fx, fy[0], fx + w, fy[1], OCC)
    spec, taken = [], {"south": [], "north": []}
    n_doors = rnd.randint(4, 6)
    for attempt in range(200):
        if len(spec) == n_doors:
            break
        wall = rnd.choice(["south", "north"])
        length = rnd.choice([0.8, 0.9, 1.0])
        xs = rooms[wall]
        k = rnd.randrange(len(xs) - 1)
        lo, hi = xs[k] + 0.4, xs[k + 1] - 0.4 - length
        if hi <= lo:
            continue
        gx0 = round(rnd.uniform(lo, hi), 2)
        if any(abs(gx0 - other) < length + 0.6 for other in taken[wall]):
            continue
        taken[wall].append(gx0)
        hinge_at = rnd.choice(["left", "right"])
        swing = "corridor" if rnd.random() < 0.3 else "room"
        x_hinge = gx0 if hinge_at == "left" else round(gx0 + length, 2)
        spec.append(("r%d" % (len(spec) + 1), wall, x_hinge, length, hinge_at, swing))
    doors = corridor_doors(g, W, spec)
    name = "random-%d" % seed + ("-rot%g" % rotate_deg if rotate_deg else "")
    g.save(name, out_dir)
    speed = 0.5
    t_change = round((L - 2.0) / speed * rnd.uniform(0.85, 1.1), 1)
    s = {"name": name,
         "description": "A random mapping world (maps/make_worlds.py --random %d)." % seed,
         "map": name + ".yaml", "doors": [],
         "robot": {"start": [1.0, W / 2, 0.0], "radius": 0.3, "speed": speed},
         "route": [[L - 1.0, W / 2], [1.0, W / 2]],
         "laser": laser(), "odometry_noise": [0.05, 0.01, 0.05, 0.01],
         "people": [{"radius": 0.25, "speed": round(rnd.uniform(0.4, 0.8), 2),
                     "path": [[rnd.uniform(1.5, 4.0), 0.35], [rnd.uniform(L - 6.0, L - 2.0), 0.35]]},
                    {"radius": 0.25, "speed": round(rnd.uniform(0.3, 0.6), 2),
                     "path": [[rnd.uniform(4.0, L - 4.0), 0.3], [rnd.uniform(4.0, L - 4.0), W - 0.3]]}],
         "seed": seed}
    for d, (_, wall, _, length, _, swing) in zip(doors, spec):
        sign = 1 if sum(d["opening_range"]) > 0 else -1
        if swing == "corridor":
            # Into the corridor only as far as leaves the robot its way.
            top = math.asin(min(1.0, (W / 2 - 0.5) / length))
            a, b = rnd.choice([(0.0, top), (top, 0.0)])
        else:
            a = rnd.uniform(0.0, 1.6)
            b = rnd.uniform(0.0, 1.6)
            while abs(a - b) < 0.5:
                b = rnd.uniform(0.0, 1.6)
            if rnd.random() < 0.4:
                a, b = rnd.choice([(0.0, b), (a, 0.0)])  # closed at one of them
        a, b = round(sign * a, 4), round(sign * b, 4)
        s["doors"].append(dict(d, angle=a, schedule=[[0.0, a], [t_change, b]]))
    if rotation:
        turn_scenario(s, rotation)
        s["description"] = s["description"][:-2] + " --rotate %g)." % rotate_deg
    write_json(name + ".scenario.json", s, out_dir)
    return os.path.join(out_dir, name + ".scenario.json")


def turn_scenario(s, rotation):
    """Turns a scenario's doors, robot, route and people with its building."""
    def turned(p):
        q = rotate(p, rotation)
        return [round(q[0], 3), round(q[1], 3)]

    def heading(a):
        return round(math.atan2(math.sin(a + rotation), math.cos(a + rotation)), 6)

    for d in s["doors"]:
        d["hinge"] = turned(d["hinge"])
        d["closed_heading"] = heading(d["closed_heading"])
    x, y, theta = s["robot"]["start"]
    s["robot"]["start"] = turned((x, y)) + [heading(theta)]
    s["route"] = [turned(p) for p in s["route"]]
    for person in s["people"]:
        person["path"] = [turned(p) for p in person["path"]]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--random", type=int, metavar="SEED",
                        help="write the random mapping world SEED (random-SEED.*) instead")
    parser.add_argument("--out", default=HERE, help="directory for --random (default: maps/)")
    parser.add_argument("--rotate", type=float, default=0.0, metavar="DEG",
                        help="with --random: turn the building this far about the origin "
                             "(walls off the grid's axes; written as random-SEED-rotDEG.*)")
    args = parser.parse_args()
    if args.random is not None:
        os.makedirs(args.out, exist_ok=True)
        print(random_world(args.random, args.out, args.rotate))
    else:
        doors = corridor()
        corridor_scenarios(doors)
        room_two_doors()
        office()
        print("wrote maps/corridor.{yaml,pgm}, maps/room-two-doors.{yaml,pgm} and scenarios")
