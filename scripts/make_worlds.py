#!/usr/bin/python3
"""Generates the simulator's worlds (the paper's three kinds of environment) as map images + world
YAMLs: `moon` (open, outdoor-like), `hospital` (corridors and rooms), `parking` (underground car
park). A seed and a size give a family of similar worlds, e.g. for testing generalization:

    scripts/make_worlds.py hospital --seed 7 --size 50 20 --out /tmp/worlds

Without arguments it regenerates the committed worlds/ (seed 1, default sizes). Images: white =
free, black = wall, one pixel per cell of --resolution metres, row 0 at the top (map_server).
"""
import argparse
import math
import os
import sys

import cv2
import numpy as np

FREE, WALL = 255, 0


class Canvas:
    """A grid in metres (x right, y up) over a numpy image (row 0 at the top)."""

    def __init__(self, size_x, size_y, resolution, fill=WALL):
        self.res = resolution
        self.w = int(round(size_x / resolution))
        self.h = int(round(size_y / resolution))
        self.img = np.full((self.h, self.w), fill, np.uint8)

    def _cols(self, x0, x1):
        a, b = sorted((x0, x1))
        return max(0, int(round(a / self.res))), min(self.w, int(round(b / self.res)))

    def _rows(self, y0, y1):
        a, b = sorted((y0, y1))
        return max(0, self.h - int(round(b / self.res))), min(self.h, self.h - int(round(a / self.res)))

    def rect(self, x0, y0, x1, y1, value):
        c0, c1 = self._cols(x0, x1)
        r0, r1 = self._rows(y0, y1)
        self.img[r0:r1, c0:c1] = value

    def px(self, x, y):
        return int(round(x / self.res)), self.h - 1 - int(round(y / self.res))

    def circle(self, x, y, radius, value):
        cv2.circle(self.img, self.px(x, y), max(1, int(round(radius / self.res))), int(value), -1)

    def polygon(self, points, value):
        pts = np.array([self.px(x, y) for x, y in points], np.int32)
        cv2.fillPoly(self.img, [pts], int(value))

    def line(self, x0, y0, x1, y1, thickness, value):
        cv2.line(self.img, self.px(x0, y0), self.px(x1, y1), int(value),
                 max(1, int(round(thickness / self.res))))

    def free_at(self, x, y, radius):
        cx, cy = self.px(x, y)
        r = int(math.ceil(radius / self.res))
        patch = self.img[max(0, cy - r):cy + r + 1, max(0, cx - r):cx + r + 1]
        return patch.size > 0 and bool((patch == FREE).all())


def place_through_door(room, rooms_above, door, u, clearance=0.6):
    """The x of a door between `room` and the rooms above it, at fraction `u` of the admissible
    span: both rooms' side walls at least `clearance` from the door (a wall ending in a door
    leaves no way through for a 0.5 m wide robot). Falls back to the room alone if none fits."""
    lo, hi = room[0] + 0.3, room[1] - 0.3 - door
    for ax0, ax1 in rooms_above:
        a_lo, a_hi = max(lo, ax0 + clearance), min(hi, ax1 - clearance - door)
        if a_lo <= a_hi:
            lo, hi = a_lo, a_hi
            break
    return lo + u * (hi - lo)


def hospital(rng, size_x, size_y, res):
    """Two long corridors, rows of rooms with narrow doors, few connections (one at the east end,
    one through a room in the middle). Starts: the west end of the south corridor."""
    c = Canvas(size_x, size_y, res)
    t = 0.15            # wall thickness
    cw = 2.0            # corridor width
    door = 0.95         # narrow doors
    ya = round(size_y * 0.25, 2)
    yb = round(size_y * 0.65, 2)
    x_begin, x_end = 1.0, size_x - 1.0
    c.rect(x_begin, ya, x_end, ya + cw, FREE)
    c.rect(x_begin, yb, x_end, yb + cw, FREE)
    connector_x0 = x_end - 1.8
    c.rect(connector_x0, ya, x_end, yb + cw, FREE)  # the east connection
    mid = 0.5 * (ya + cw + yb)
    bands = [  # (y0, y1, corridor side: +1 = corridor above the band)
        (t, ya - t, +1),
        (ya + cw + t, mid - 0.5 * t, -1),
        (mid + 0.5 * t, yb - t, +1),
        (yb + cw + t, size_y - t, -1),
    ]
    through_u = None      # where the middle connection goes, drawn in band 1, placed after band 2
    rooms_of_band = []
    for index, (y0, y1, side) in enumerate(bands):
        x = x_begin
        limit = connector_x0 - t if index in (1, 2) else x_end
        rooms = []
        while x + 2.5 < limit:
            width = min(rng.uniform(3.0, 5.0), limit - x)
            if limit - (x + width) < 2.5:
                width = limit - x
            rooms.append((x, x + width))
            x += width + t
        for room_index, (rx0, rx1) in enumerate(rooms):
            c.rect(rx0, y0, rx1, y1, FREE)
            dx = rng.uniform(rx0 + 0.3, rx1 - 0.3 - door)
            wy0, wy1 = (y1, y1 + t) if side > 0 else (y0 - t, y0)
            c.rect(dx, wy0, dx + door, wy1, FREE)
            if index == 1 and room_index == len(rooms) // 2:
                through_u = (room_index, rng.uniform(0.0, 1.0))
        rooms_of_band.append(rooms)
    if through_u is not None:  # the middle connection: a door between back-to-back rooms
        through_x = place_through_door(rooms_of_band[1][through_u[0]], rooms_of_band[2], door, *through_u[1:])
        c.rect(through_x, mid - 0.5 * t, through_x + door, mid + 0.5 * t, FREE)
    # a few obstacles in the rooms (beds, cabinets), kept off the doors
    for _ in range(int(size_x * size_y / 40)):
        y0, y1, _side = bands[rng.integers(len(bands))]
        x = rng.uniform(x_begin + 0.6, x_end - 0.6)
        y = rng.uniform(y0 + 0.6, y1 - 0.6)
        w, h = rng.uniform(0.4, 1.0), rng.uniform(0.4, 0.9)
        if c.free_at(x, y, 1.4):
            c.rect(x - w / 2, y - h / 2, x + w / 2, y + h / 2, WALL)
    # One file along the corridor's centre line, 1.2 m apart, east of the doors at its west end:
    # a 2 x 2 block 1 m apart between those doors (sessions 1-6) left the Pioneers (0.63 x 0.51 m)
    # 0.03 m short of turning on the spot next to each other, and the team jammed at the start.
    x0, y = x_begin + 3.0, ya + 1.0
    starts = [(x0 + 1.2 * k, y, 0.0) for k in range(5)]
    return c, starts, "hospital/office section: two long corridors, rooms with narrow doors"


def moon(rng, size_x, size_y, res):
    """Open, outdoor-like terrain: wide spaces bounded by an irregular border, crater-like blobs and
    ridges that make junctions, dead ends and loops. Starts: near the south-west corner."""
    c = Canvas(size_x, size_y, res)
    cx, cy = size_x / 2, size_y / 2
    # irregular outer border: a wobbly closed curve
    n = 72
    phases = rng.uniform(0, 2 * math.pi, 4)
    amps = rng.uniform(0.02, 0.06, 4)
    pts = []
    for k in range(n):
        a = 2 * math.pi * k / n
        r = 1.0 + sum(amps[j] * math.sin((j + 2) * a + phases[j]) for j in range(4))
        ex = 0.5 * size_x - 2.0
        ey = 0.5 * size_y - 2.0
        # superellipse: squarish (regular) with wobble (irregular)
        ca, sa = math.cos(a), math.sin(a)
        p = 4.0
        scale = (abs(ca) ** p + abs(sa) ** p) ** (-1.0 / p)
        pts.append((cx + ex * r * scale * ca / 1.08, cy + ey * r * scale * sa / 1.08))
    c.polygon(pts, FREE)
    # a straight regular wall segment on the north side (regular border part)
    c.rect(cx - 0.3 * size_x, size_y - 6.0, cx + 0.1 * size_x, size_y - 5.6, WALL)
    # ridges: long walls with gaps -> junctions, loops and dead ends
    for _ in range(int(size_x * size_y / 800)):
        x0 = rng.uniform(0.15, 0.85) * size_x
        y0 = rng.uniform(0.15, 0.85) * size_y
        a = rng.uniform(0, math.pi)
        length = rng.uniform(0.12, 0.3) * size_x
        x1, y1 = x0 + length * math.cos(a), y0 + length * math.sin(a)
        c.line(x0, y0, x1, y1, rng.uniform(0.4, 1.2), WALL)
    # craters / rocks
    for _ in range(int(size_x * size_y / 160)):
        x = rng.uniform(0.05, 0.95) * size_x
        y = rng.uniform(0.05, 0.95) * size_y
        c.circle(x, y, rng.uniform(0.5, 3.5), WALL)
    # dead-end pockets: U-shaped walls
    for _ in range(int(size_x * size_y / 1600)):
        x = rng.uniform(0.2, 0.8) * size_x
        y = rng.uniform(0.2, 0.8) * size_y
        w, d = rng.uniform(3, 6), rng.uniform(4, 8)
        c.rect(x - w / 2, y, x - w / 2 + 0.4, y + d, WALL)
        c.rect(x + w / 2 - 0.4, y, x + w / 2, y + d, WALL)
        c.rect(x - w / 2, y + d - 0.4, x + w / 2, y + d, WALL)
    # clear the start area (south-west)
    sx, sy = 0.14 * size_x, 0.14 * size_y
    c.rect(sx - 2.5, sy - 2.5, sx + 3.5, sy + 2.5, FREE)
    starts = [(sx - 1.0, sy - 1.0, 0.785), (sx - 1.0, sy + 0.2, 0.785), (sx + 0.2, sy - 1.0, 0.785),
              (sx + 0.2, sy + 0.2, 0.785), (sx + 1.4, sy + 1.4, 0.785)]
    return c, starts, "moon: artificial, outdoor-like open terrain with junctions, dead ends, loops"


def parking(rng, size_x, size_y, res):
    """Underground car park: mostly open, rows of pillars and parked-car blocks, two sections joined
    by one narrow passage. Starts: the far west end of the west section."""
    c = Canvas(size_x, size_y, res)
    t = 0.3
    c.rect(t, t, size_x - t, size_y - t, FREE)
    split = size_x * rng.uniform(0.45, 0.55)
    c.rect(split - 0.15, 0, split + 0.15, size_y, WALL)   # the dividing wall
    passage_y = rng.uniform(0.3, 0.7) * size_y
    c.rect(split - 0.2, passage_y - 0.6, split + 0.2, passage_y + 0.6, FREE)  # 1.2 m passage
    pillar = 0.5
    for x0, x1 in ((t + 2.5, split - 2.0), (split + 2.0, size_x - t - 2.0)):
        # aisles along x every ~7.5 m: car rows (blocks) on both sides, pillars between the bays
        y = t + 2.0
        while y + 5.0 < size_y - t - 1.0:
            x = x0
            while x + 2.5 < x1:
                c.rect(x, y, x + 0.5 * pillar, y + 0.5 * pillar, WALL)  # pillar
                c.rect(x, y + 4.6, x + 0.5 * pillar, y + 4.6 + 0.5 * pillar, WALL)
                if rng.random() < 0.55:  # a parked car in the bay
                    c.rect(x + 0.6, y + 0.1, x + 2.4, y + 4.5, WALL)
                x += 2.6
            y += 7.5
    # keep the passage approaches open, the dividing wall closed elsewhere
    c.rect(split - 2.0, passage_y - 0.6, split + 2.0, passage_y + 0.6, FREE)
    c.rect(split - 0.15, 0, split + 0.15, passage_y - 0.6, WALL)
    c.rect(split - 0.15, passage_y + 0.6, split + 0.15, size_y, WALL)
    x0, y0 = t + 1.0, size_y / 2
    c.rect(x0 - 0.6, y0 - 2.2, x0 + 2.0, y0 + 2.2, FREE)
    starts = [(x0, y0 - 1.6, 0.0), (x0, y0 - 0.8, 0.0), (x0, y0, 0.0), (x0, y0 + 0.8, 0.0),
              (x0, y0 + 1.6, 0.0)]
    return c, starts, "underground car park: two sections joined by one narrow passage"


WORLDS = {
    "moon": (moon, (80.0, 80.0)),
    "hospital": (hospital, (40.0, 18.0)),
    "parking": (parking, (50.0, 30.0)),
}


def write(name, canvas, starts, description, seed, size, res, out):
    os.makedirs(out, exist_ok=True)
    cv2.imwrite(os.path.join(out, name + ".png"), canvas.img)
    lines = [
        "# Generated by scripts/make_worlds.py %s --seed %d --size %g %g --resolution %g"
        % (name, seed, size[0], size[1], res),
        "# Format: worlds/README.md. Do not edit by hand: change the generator and rerun it.",
        "description: \"%s\"" % description,
        "image: %s.png" % name,
        "resolution: %g" % res,
        "origin: [0.0, 0.0, 0.0]",
        "seed: %d" % seed,
        "robots:",
    ]
    for i, (x, y, yaw) in enumerate(starts):
        lines.append("  - {name: robot_%d, start: [%.3f, %.3f, %.4f]}" % (i, x, y, yaw))
    with open(os.path.join(out, name + ".yaml"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", metavar="world",
                        help="any of %s (default: all)" % ", ".join(sorted(WORLDS)))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--size", type=float, nargs=2, metavar=("X", "Y"))
    parser.add_argument("--resolution", type=float, default=0.05)
    parser.add_argument("--out", default=os.path.join(here, "..", "worlds"))
    args = parser.parse_args()
    unknown = [n for n in args.names if n not in WORLDS]
    if unknown:
        parser.error("unknown world(s) %s (known: %s)" % (", ".join(unknown), ", ".join(sorted(WORLDS))))
    for name in args.names or sorted(WORLDS):
        make, default_size = WORLDS[name]
        size = tuple(args.size) if args.size else default_size
        rng = np.random.default_rng(args.seed)
        canvas, starts, description = make(rng, size[0], size[1], args.resolution)
        write(name, canvas, starts, description, args.seed, size, args.resolution, args.out)
        print("%s: %dx%d px -> %s" % (name, canvas.w, canvas.h, os.path.join(args.out, name)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
