"""Occupancy grids as numpy arrays, and moving one grid's cells onto another grid's geometry.

Values follow nav_msgs/OccupancyGrid: 0 free, 100 occupied, -1 unknown; row-major, x fastest,
cell (0, 0) has its lower-left corner at `origin` (no rotation), as common/grid.h.
"""

import math
from dataclasses import dataclass

import numpy as np

FREE = 0
OCCUPIED = 100
UNKNOWN = -1


@dataclass
class Grid:
    """An occupancy grid: `data` is an int8 array of shape (height, width)."""
    data: np.ndarray
    resolution_m: float
    origin_x: float = 0.0
    origin_y: float = 0.0

    @property
    def width(self):
        return self.data.shape[1]

    @property
    def height(self):
        return self.data.shape[0]

    def cell_of(self, x, y):
        """The (column, row) of the cell holding a world point; may lie outside the grid."""
        return (int(math.floor((x - self.origin_x) / self.resolution_m)),
                int(math.floor((y - self.origin_y) / self.resolution_m)))

    def contains(self, col, row):
        return 0 <= col < self.width and 0 <= row < self.height

    def cell_centres_x(self):
        return self.origin_x + (np.arange(self.width) + 0.5) * self.resolution_m

    def cell_centres_y(self):
        return self.origin_y + (np.arange(self.height) + 0.5) * self.resolution_m

    def extent(self):
        """(left, right, bottom, top) in metres, for matplotlib's imshow(origin='lower')."""
        return (self.origin_x, self.origin_x + self.width * self.resolution_m,
                self.origin_y, self.origin_y + self.height * self.resolution_m)


def grid_problems(grid):
    """Everything wrong with a grid (empty list: usable)."""
    problems = []
    if not (grid.resolution_m > 0 and math.isfinite(grid.resolution_m)):
        problems.append("resolution %r is not a positive number" % grid.resolution_m)
    if grid.data.ndim != 2 or grid.data.size == 0:
        problems.append("grid has no cells (shape %s)" % (grid.data.shape,))
    if not (math.isfinite(grid.origin_x) and math.isfinite(grid.origin_y)):
        problems.append("origin (%r, %r) is not finite" % (grid.origin_x, grid.origin_y))
    return problems


class Sampler:
    """Looks up, for a fixed set of target points, the cells of any source grid.

    Built once for the points (e.g. the centres of the ground truth's reachable cells); `sample`
    then costs one vectorised gather per source grid. Points outside a source grid read UNKNOWN.
    The cell index of every point is kept per source geometry (origin, resolution, size), so a
    map that arrives again with the same geometry (most of a robot's map updates) costs only the
    gather.
    """

    MAX_GEOMETRIES = 32  # kept indexes; beyond, the oldest is dropped

    def __init__(self, xs, ys):
        self.xs = np.asarray(xs, dtype=np.float64)
        self.ys = np.asarray(ys, dtype=np.float64)
        self._indexes = {}

    def _index(self, grid):
        key = (grid.origin_x, grid.origin_y, grid.resolution_m, grid.width, grid.height)
        index = self._indexes.get(key)
        if index is None:
            cols = np.floor((self.xs - grid.origin_x) / grid.resolution_m).astype(np.int64)
            rows = np.floor((self.ys - grid.origin_y) / grid.resolution_m).astype(np.int64)
            inside = (cols >= 0) & (rows >= 0) & (cols < grid.width) & (rows < grid.height)
            index = (inside, rows[inside] * grid.width + cols[inside])
            if len(self._indexes) >= self.MAX_GEOMETRIES:
                del self._indexes[next(iter(self._indexes))]
            self._indexes[key] = index
        return index

    def sample(self, grid):
        inside, flat = self._index(grid)
        out = np.full(self.xs.shape, UNKNOWN, dtype=np.int8)
        out[inside] = grid.data.reshape(-1)[flat]
        return out


def resample(source, target):
    """`source`'s values at the centres of `target`'s cells, as an array shaped like target."""
    xs, ys = np.meshgrid(target.cell_centres_x(), target.cell_centres_y())
    return Sampler(xs.ravel(), ys.ravel()).sample(source).reshape(target.data.shape)


def union(values):
    """The team's union of several maps sampled at the same cells: occupied if any map says
    occupied, else free if any says free, else unknown."""
    values = list(values)
    if not values:
        raise ValueError("union of no maps")
    out = np.full(values[0].shape, UNKNOWN, dtype=np.int8)
    for v in values:
        out[(v == FREE) & (out == UNKNOWN)] = FREE
    for v in values:
        out[v == OCCUPIED] = OCCUPIED
    return out


def classify(values):
    """Maps any occupancy value to FREE / OCCUPIED / UNKNOWN (0 free, 1..100 occupied, <0
    unknown), the way the rest of the project reads maps that are not strictly 0/100/-1."""
    v = np.asarray(values).astype(np.int16)
    out = np.full(v.shape, UNKNOWN, dtype=np.int8)
    out[v == 0] = FREE
    out[v > 0] = OCCUPIED
    return out


def parse_starts(text):
    """'x y yaw; x y yaw; ...' -> [(x, y, yaw), ...]; raises ValueError with the reason."""
    poses = []
    for i, part in enumerate(p for p in text.split(";")):
        part = part.strip()
        if not part:
            continue
        fields = part.split()
        if len(fields) != 3:
            raise ValueError("start pose %d '%s' has %d fields, expected 'x y yaw'"
                             % (i, part, len(fields)))
        try:
            pose = tuple(float(f) for f in fields)
        except ValueError:
            raise ValueError("start pose %d '%s' is not three numbers" % (i, part))
        if not all(math.isfinite(f) for f in pose):
            raise ValueError("start pose %d '%s' is not finite" % (i, part))
        poses.append(pose)
    return poses


def format_starts(poses):
    return "; ".join("%g %g %g" % tuple(p) for p in poses)
