#!/usr/bin/env python3
"""Writes doors.json, the door benchmark's world: 20 door configurations, one per bay.

Usage: python3 make_door_set.py [OUTPUT]   (default: doors.json beside this script)

The output is deterministic: the same script writes the same bytes. Edit the script, never the
JSON. The format is ../shared/specs/world-format.md (autochair-world/1).

Layout: a grid of square bays, 5 columns by 4 rows, each 9 m x 9 m and fully enclosed by full-height
walls, so no neighbouring door is ever in the camera's view (it sees 0.5-4.5 m). Each bay is built
in its own frame: the door wall runs along local x at local y = 0 with the clear opening centred
on the origin, so the door normal n (left -> right rotated by +90 degrees) is local +y and side
"+" is local y > 0. That leaves (9 - width) / 2 >= 3.6 m of wall each side of the opening and 4.38 m
of clear floor on each side. Bays are rotated by multiples of 90 degrees in the world so that doors
face every direction.

The benchmark generates 5 starts per side per door (1.0-3.0 m along +-n, lateral offsets 0, +-0.4,
+-0.7 m); clutter sits next to the frame where it matters to the detector but clear of most of
those starts.
"""

import json
import math
import os
import sys

WALL_HEIGHT = 2.4  # m
WALL_THICKNESS = 0.12  # m
HEADER_HEIGHT = 2.03  # m, the spec's default
BAY = 9.0  # bay side, m
COLUMNS = 5
ROWS = 4
JAMBS = {"depth": 0.14, "width": 0.04}  # m, a typical wooden frame
LEAF_THICKNESS = 0.04  # m
LEAF_BOTTOM = 0.01  # m, as scene.cc DoorSolids: a gap under the leaf
KICK_PLATE_THICKNESS = 0.003  # m
KICK_PLATE_HEIGHT = 0.30  # m
START_DISTANCE = 2.5  # m from the door centre, for the named start and goal of each bay


def r(v):
    """Rounds to 0.1 mm so the JSON stays readable; avoids printing -0.0."""
    v = round(v, 4)
    return 0.0 if v == 0 else v


class Frame:
    """A bay's frame in the world: centre (x, y) and a rotation by quarter turns."""

    def __init__(self, x, y, quarter_turns):
        self.x, self.y = x, y
        self.yaw = quarter_turns * math.pi / 2
        self.c = round(math.cos(self.yaw))
        self.s = round(math.sin(self.yaw))

    def point(self, p):
        px, py = p
        return [r(self.x + self.c * px - self.s * py), r(self.y + self.s * px + self.c * py)]

    def angle(self, a):
        return r(math.remainder(a + self.yaw, 2 * math.pi))


def leaf_frame(hinge_x, hinge, side, open_deg):
    """The leaf geometry of scene.cc DoorSolids in a bay's frame (u = +x, n = +y).

    Returns (hinge point, d, e): d runs from the hinge along the leaf, e across it away from the
    opening, so the leaf's inner face stays on the hinge edge's line.
    """
    th = math.radians(open_deg)
    if hinge == "left":
        d = (math.cos(th), side * math.sin(th))
        e = (-math.sin(th), side * math.cos(th))
    else:
        d = (-math.cos(th), side * math.sin(th))
        e = (math.sin(th), side * math.cos(th))
    return (hinge_x, 0.0), d, e


def slab_on_leaf(hinge_point, d, e, length, offset_e):
    """Centre and yaw of a box lying along a leaf: `length` along d from the hinge, centred
    `offset_e` across it."""
    cx = hinge_point[0] + d[0] * length / 2 + e[0] * offset_e
    cy = hinge_point[1] + d[1] * length / 2 + e[1] * offset_e
    return (cx, cy), math.atan2(d[1], d[0])


class World:
    def __init__(self):
        self.walls, self.boxes, self.cylinders, self.doors = [], [], [], []
        self.starts, self.goals = [], []

    def wall(self, a, b):
        self.walls.append({"from": a, "to": b})


class Bay:
    """Builds one bay in its own frame and adds it to the world."""

    def __init__(self, world, frame, name, width):
        self.world, self.frame, self.name, self.width = world, frame, name, width
        self.half = width / 2

    def door_wall(self):
        """The wall through the bay, drawn up to the opening's edges."""
        f, h = self.frame, BAY / 2
        self.world.wall(f.point((-h, 0)), f.point((-self.half, 0)))
        self.world.wall(f.point((self.half, 0)), f.point((h, 0)))

    def door(self, jambs=True, leaf=None, header_height=None):
        door = {
            "name": self.name,
            "left": self.frame.point((-self.half, 0)),
            "right": self.frame.point((self.half, 0)),
        }
        if header_height is not None:
            door["header_height"] = header_height
        if leaf is not None:
            hinge, side, open_deg = leaf
            door["leaf"] = {"hinge": hinge, "open_deg": open_deg, "side": "+" if side > 0 else "-",
                            "thickness": LEAF_THICKNESS, "material": "wood"}
        if jambs:
            door["jambs"] = dict(JAMBS)
        self.world.doors.append(door)

    def box(self, name, center, size, z, yaw=0.0, material="wood"):
        self.world.boxes.append({"center": self.frame.point(center),
                                 "size": [r(size[0]), r(size[1])], "z": [r(z[0]), r(z[1])],
                                 "yaw": self.frame.angle(yaw), "material": material,
                                 "name": f"{self.name[:3]} {name}"})

    def cylinder(self, name, center, radius, z, material="wood"):
        self.world.cylinders.append({"center": self.frame.point(center), "radius": radius,
                                     "z": [r(z[0]), r(z[1])], "material": material,
                                     "name": f"{self.name[:3]} {name}"})

    def table(self, name, center, size, top_z, leg_radius, material="wood"):
        """A table top (4 cm thick, ending at top_z) on four cylinder legs inset 5 cm."""
        self.box(f"{name} top", center, size, (top_z - 0.04, top_z), material=material)
        for i, (sx, sy) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
            leg = (center[0] + sx * (size[0] / 2 - 0.05), center[1] + sy * (size[1] / 2 - 0.05))
            self.cylinder(f"{name} leg {i + 1}", leg, leg_radius, (0.0, top_z - 0.04), material)

    def leaf_box(self, name, hinge, side, open_deg, leaf_width, material="wood"):
        """A leaf given as a box (the two leaves of a double doorway), placed as DoorSolids
        places a door's own leaf."""
        hinge_x = -self.half if hinge == "left" else self.half
        hp, d, e = leaf_frame(hinge_x, hinge, side, open_deg)
        center, yaw = slab_on_leaf(hp, d, e, leaf_width, LEAF_THICKNESS / 2)
        self.box(name, center, (leaf_width, LEAF_THICKNESS), (LEAF_BOTTOM, HEADER_HEIGHT), yaw,
                 material)

    def kick_plate(self, hinge, side, open_deg):
        """A metal plate on the outer face of the door's own leaf (the face away from the
        opening, so the clear width stays the door's), 2 cm short of each end."""
        hinge_x = -self.half if hinge == "left" else self.half
        hp, d, e = leaf_frame(hinge_x, hinge, side, open_deg)
        center, yaw = slab_on_leaf(hp, d, e, self.width, LEAF_THICKNESS + KICK_PLATE_THICKNESS / 2)
        self.box("kick plate", center, (self.width - 0.04, KICK_PLATE_THICKNESS),
                 (0.0, KICK_PLATE_HEIGHT), yaw, "metal")

    def start_and_goal(self):
        """A start on side "+" facing the door and a goal as far beyond it on side "-", facing
        on: scenario tests drive each door with them."""
        f = self.frame
        self.world.starts.append({"name": f"{self.name} start",
                                  "pose": f.point((0, START_DISTANCE)) + [f.angle(-math.pi / 2)]})
        self.world.goals.append({"name": f"{self.name} beyond",
                                 "pose": f.point((0, -START_DISTANCE)) + [f.angle(-math.pi / 2)]})


# The 20 doors, in bay order. Each entry: (name, clear width m, builder). A builder draws the
# door wall, the door and whatever else the bay holds. The leaves ajar at 45 degrees are on wide
# (1.20 m) doors: such a leaf sweeps over the approach on its side, and through a 0.9 m door
# no 0.66 m wide chair could pass it; at 1.20 m a diagonal passage along the leaf leaves ~9 cm.
PLUS, MINUS = +1, -1


def plain(jambs, header_height=None):
    def build(bay):
        bay.door_wall()
        bay.door(jambs=jambs, header_height=header_height)
    return build


def hinged(hinge, side, open_deg):
    def build(bay):
        bay.door_wall()
        bay.door(leaf=(hinge, side, open_deg))
    return build


def with_kick_plate(hinge, side, open_deg):
    def build(bay):
        hinged(hinge, side, open_deg)(bay)
        bay.kick_plate(hinge, side, open_deg)
    return build


def double(side, left_deg, right_deg):
    """A double doorway: one wide opening, its two half-width leaves as boxes."""
    def build(bay):
        bay.door_wall()
        bay.door()
        bay.leaf_box("left leaf", "left", side, left_deg, bay.width / 2)
        bay.leaf_box("right leaf", "right", side, right_deg, bay.width / 2)
    return build


def bookshelf(bay):
    """A bookshelf against the wall on side "+", 25 cm right of the frame."""
    hinged("left", MINUS, 90)(bay)
    length, depth = 0.9, 0.35
    x = bay.half + JAMBS["width"] + 0.25 + length / 2
    y = WALL_THICKNESS / 2 + 0.01 + depth / 2
    bay.box("bookshelf", (x, y), (length, depth), (0.0, 1.8))


def coat_rack(bay):
    """A coat rack (a post whose hooks spread 0.25 m round) beside the left side of the frame."""
    hinged("right", PLUS, 90)(bay)
    radius = 0.25
    x = -(bay.half + JAMBS["width"] + 0.05 + radius)
    bay.cylinder("coat rack", (x, 0.35), radius, (0.0, 1.75), "metal")


def coffee_table(bay):
    """A low coffee table on side "-", off to the right of the approach."""
    hinged("left", PLUS, 110)(bay)
    bay.table("coffee table", (1.75, -1.1), (1.0, 0.55), 0.44, 0.02)


def corridor_end(bay):
    """The door closes a 2 m corridor on side "-"; the leaf swings into the room on side "+"."""
    hinged("right", PLUS, 90)(bay)
    f, x = bay.frame, 1.0 + WALL_THICKNESS / 2
    for sx in (-1, 1):
        bay.world.wall(f.point((sx * x, 0)), f.point((sx * x, -BAY / 2)))


DOORS = [
    ("D01-opening-0.90", 0.90, plain(jambs=False)),
    ("D02-opening-jambs-0.86", 0.86, plain(jambs=True)),
    ("D03-hall-entrance-1.20", 1.20, plain(jambs=True, header_height=2.2)),
    ("D04-hall-entrance-1.80-no-header", 1.80, plain(jambs=False, header_height=WALL_HEIGHT)),
    ("D05-hinge-left-90-plus", 0.90, hinged("left", PLUS, 90)),
    ("D06-hinge-left-45-plus-1.20", 1.20, hinged("left", PLUS, 45)),
    ("D07-hinge-left-110-minus", 0.86, hinged("left", MINUS, 110)),
    ("D08-hinge-left-90-minus", 0.95, hinged("left", MINUS, 90)),
    ("D09-hinge-right-90-minus", 0.90, hinged("right", MINUS, 90)),
    ("D10-hinge-right-45-minus-1.20", 1.20, hinged("right", MINUS, 45)),
    ("D11-hinge-right-110-plus", 0.90, hinged("right", PLUS, 110)),
    ("D12-kick-plate-right-90-plus", 0.91, with_kick_plate("right", PLUS, 90)),
    ("D13-double-1.50-plus", 1.50, double(PLUS, 90, 90)),
    ("D14-double-1.44-minus", 1.44, double(MINUS, 90, 110)),
    ("D15-narrow-0.81-hinge-left-90-plus", 0.81, hinged("left", PLUS, 90)),
    ("D16-narrow-0.84-hinge-right-110-minus", 0.84, hinged("right", MINUS, 110)),
    ("D17-clutter-bookshelf-0.90", 0.90, bookshelf),
    ("D18-clutter-coat-rack-0.86", 0.86, coat_rack),
    ("D19-clutter-coffee-table-0.90", 0.90, coffee_table),
    ("D20-corridor-end-0.90", 0.90, corridor_end),
]


def grid_walls(world):
    """Every bay boundary once: shared walls are one segment, not two overlapping ones. The
    outer walls run half a thickness past the corners so the corners are closed."""
    width, height, t = COLUMNS * BAY, ROWS * BAY, WALL_THICKNESS / 2
    for row in range(ROWS + 1):
        y = row * BAY
        world.wall([-t, r(y)], [r(width + t), r(y)])
    for col in range(COLUMNS + 1):
        x = col * BAY
        world.wall([r(x), 0.0], [r(x), r(height)])


def build():
    assert len(DOORS) == COLUMNS * ROWS
    world = World()
    grid_walls(world)
    for i, (name, width, builder) in enumerate(DOORS):
        col, row = i % COLUMNS, i // COLUMNS
        frame = Frame((col + 0.5) * BAY, (row + 0.5) * BAY, i % 4)
        bay = Bay(world, frame, name, width)
        builder(bay)
        bay.start_and_goal()
    return {
        "format": "autochair-world/1",
        "name": "doors",
        "description": ("The door benchmark: 20 door configurations, each alone in an enclosed "
                        "9 m x 9 m bay (written by make_door_set.py; edit the script, not this "
                        "file). No door_trials: the benchmark generates 5 starts per side per "
                        "door. Each bay also has a start 2.5 m before its door on side + and a "
                        "goal as far beyond it."),
        "defaults": {"wall_height": WALL_HEIGHT, "wall_thickness": WALL_THICKNESS,
                     "material": "paint"},
        "walls": world.walls,
        "boxes": world.boxes,
        "cylinders": world.cylinders,
        "doors": world.doors,
        "floor": {"material": "paint"},
        "starts": world.starts,
        "goals": world.goals,
    }


def dump(world):
    """JSON with one primitive per line, so diffs of the output stay readable."""
    def one(v):
        return json.dumps(v, separators=(", ", ": "))

    lines = ["{"]
    keys = list(world)
    for k, key in enumerate(keys):
        value = world[key]
        comma = "," if k + 1 < len(keys) else ""
        if isinstance(value, list):
            lines.append(f"  {one(key)}: [")
            for i, item in enumerate(value):
                lines.append(f"    {one(item)}" + ("," if i + 1 < len(value) else ""))
            lines.append(f"  ]{comma}")
        else:
            lines.append(f"  {one(key)}: {one(value)}{comma}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "doors.json")
    with open(out, "w", encoding="utf-8") as f:
        f.write(dump(build()))


if __name__ == "__main__":
    main()
