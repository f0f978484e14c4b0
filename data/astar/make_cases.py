#!/usr/bin/env python3
"""Writes the project's own A* test cases (NAME.map + NAME_poses.txt, botlab's format) into this directory.

Every map is drawn here from rectangles (no outside data); run `python3 make_cases.py` to regenerate.
Log-odds: -100 free, 100 occupied, 0 unknown; 5 cm cells. Robot radius of the expectations: 0.1 m
(a cell is usable when the nearest obstacle cell centre is more than 0.1 m = 2 cells away).
"""
import os

RES = 0.05
FREE, OCC, UNK = -100, 100, 0


class Map:
    def __init__(self, width_m, height_m, fill=FREE, origin=None):
        self.w = int(round(width_m / RES))
        self.h = int(round(height_m / RES))
        self.ox, self.oy = origin if origin else (-width_m / 2, -height_m / 2)
        self.cells = [[fill] * self.w for _ in range(self.h)]

    def cell(self, x, y):
        return int((x - self.ox) // RES), int((y - self.oy) // RES)

    def rect(self, x0, y0, x1, y1, value=OCC):
        """Fills the cells whose centres lie in [x0, x1] x [y0, y1] (metres)."""
        for cy in range(self.h):
            yc = self.oy + (cy + 0.5) * RES
            if not (y0 <= yc <= y1):
                continue
            for cx in range(self.w):
                xc = self.ox + (cx + 0.5) * RES
                if x0 <= xc <= x1:
                    self.cells[cy][cx] = value

    def border(self, t=0.05):
        x0, y0 = self.ox, self.oy
        x1, y1 = x0 + self.w * RES, y0 + self.h * RES
        self.rect(x0, y0, x1, y0 + t)
        self.rect(x0, y1 - t, x1, y1)
        self.rect(x0, y0, x0 + t, y1)
        self.rect(x1 - t, y0, x1, y1)

    def write(self, path):
        with open(path, "w") as f:
            f.write(f"{self.ox:g} {self.oy:g} {self.w} {self.h} {RES:g}\n")
            for row in self.cells:
                f.write(" ".join(str(v) for v in row) + "\n")


def write_poses(path, pairs):
    with open(path, "w") as f:
        f.write(f"{len(pairs)}\n")
        for sx, sy, gx, gy, ok in pairs:
            f.write(f"{sx:g} {sy:g} {gx:g} {gy:g} {int(ok)}\n")


def case(name, m, pairs):
    here = os.path.dirname(os.path.abspath(__file__))
    m.write(os.path.join(here, name + ".map"))
    write_poses(os.path.join(here, name + "_poses.txt"), pairs)


def open_space():
    m = Map(5.0, 5.0)
    m.border()
    m.rect(-0.3, -0.3, 0.3, 0.3)  # a pillar in the middle
    case("open_space", m, [
        (-2.0, 0.0, 2.0, 0.0, 1),     # around the pillar
        (-2.0, -2.0, 2.0, 2.0, 1),    # diagonal, around the pillar
        (-1.0, 1.5, 1.0, 1.5, 1),     # straight, clear of everything
        (0.0, 0.0, 2.0, 2.0, 0),      # start inside the pillar
        (-2.0, 0.0, 0.0, 0.35, 0),    # goal within 0.1 m of the pillar
        (-2.0, 0.0, 3.0, 0.0, 0),     # goal outside the map
        (-2.46, 0.0, 1.0, 1.0, 0),    # start next to the border wall
        (1.0, -1.0, 1.0, -1.0, 1),    # start == goal
    ])


def wall_door():
    m = Map(6.0, 4.0)
    m.border()
    m.rect(-0.05, -2.0, 0.05, -0.25)  # a wall across the room, a 0.5 m door at y in (-0.25, 0.25)
    m.rect(-0.05, 0.25, 0.05, 2.0)
    case("wall_door", m, [
        (-2.0, 1.0, 2.0, 1.0, 1),     # through the door
        (-2.0, -1.5, 2.0, 1.5, 1),
        (-0.5, 0.0, 0.5, 0.0, 1),     # straight through the door
        (-2.0, 1.0, -0.1, 1.0, 0),    # goal 0.1 m from the wall: too close
        (-2.0, 1.0, 0.0, 1.0, 0),     # goal in the wall
    ])


def narrow_gap():
    m = Map(6.0, 4.0)
    m.border()
    # A wall with a gap of 3 cells (0.15 m): its middle cell is exactly 0.1 m from the wall (not more).
    m.rect(-0.05, -2.0, 0.05, -0.076)
    m.rect(-0.05, 0.076, 0.05, 2.0)
    case("narrow_gap", m, [
        (-2.0, 0.0, 2.0, 0.0, 0),     # the gap is narrower than the robot
        (-2.0, 1.0, -1.0, -1.0, 1),   # same side: fine
        (2.0, 1.5, 2.0, -1.5, 1),
        (-0.3, 0.0, 0.3, 0.0, 0),
    ])


def small_maze():
    m = Map(3.0, 3.0)
    m.border()
    # Walls 0.1 m thick, corridors 0.5 m wide; a closed room in the top right corner.
    m.rect(-1.0, -1.5, -0.9, 0.5)     # vertical walls
    m.rect(-0.4, -1.0, -0.3, 1.5)
    m.rect(0.2, -1.5, 0.3, 0.5)
    m.rect(0.8, -1.0, 0.9, 1.5)
    m.rect(0.8, 0.8, 1.5, 0.9)        # the room's bottom wall (its left wall is the one above)
    m.rect(-1.5, 0.9, -0.9, 1.0)      # a shelf
    case("small_maze", m, [
        (-1.25, -1.25, 1.2, 0.4, 1),  # through every corridor
        (-1.25, 1.25, 0.55, -1.2, 1),
        (-0.65, -1.2, -0.05, 1.2, 1),
        (-1.25, -1.25, 1.2, 1.2, 0),  # into the closed room
        (1.2, 1.2, 1.2, 1.3, 1),      # inside the room
    ])


def unknown_region():
    m = Map(4.0, 4.0, fill=UNK)
    m.rect(-1.0, -1.0, 1.0, 1.0, FREE)  # the known part: a free square in the unknown, no walls
    m.rect(1.0, -0.3, 1.6, 0.3, FREE)    # a known corridor into the unknown
    case("unknown_region", m, [
        (-0.5, -0.5, 0.5, 0.5, 1),
        (0.0, 0.0, 1.4, 0.0, 1),       # into the corridor
        (0.0, 0.0, 1.8, 0.0, 0),       # goal in the unknown (blocked by default)
        (0.0, 0.0, -0.95, 0.0, 0),     # goal within 0.1 m of the unknown
    ])


if __name__ == "__main__":
    open_space()
    wall_door()
    narrow_gap()
    small_maze()
    unknown_region()
