#include "coop_explore/navigator/costmap_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace coop_explore {
namespace {

struct Rect {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};

int8_t Normalize(int8_t value, int occupied_threshold) {
  if (value < 0) return kUnknown;
  return value >= occupied_threshold ? kOccupied : kFree;
}

// Cells of influence: an obstacle changes the penalty of cells up to this many cells away.
int InfluenceCells(const CostmapOptions& o, double resolution_m) {
  return static_cast<int>(std::ceil((o.lethalRadius() + o.penalty_band_m) / resolution_m)) + 1;
}

uint16_t PenaltyAt(double distance_m, const CostmapOptions& o) {
  if (distance_m <= o.lethalRadius()) return kBlocked;
  const double beyond = distance_m - o.lethalRadius();
  if (beyond >= o.penalty_band_m) return 0;
  return static_cast<uint16_t>(std::lround(o.max_band_penalty * (1.0 - beyond / o.penalty_band_m)));
}

// Recomputes costmap.penalty inside `region` from costmap.occupancy, looking at obstacles up to
// `influence` cells around it.
void RecomputeRegion(const Rect& region, int influence, const CostmapOptions& o, Costmap* costmap) {
  const GridGeometry& g = costmap->geometry;
  const Rect window{std::max(0, region.x0 - influence), std::max(0, region.y0 - influence),
                    std::min(g.width, region.x1 + influence), std::min(g.height, region.y1 + influence)};
  const int ww = window.x1 - window.x0, wh = window.y1 - window.y0;
  cv::Mat src(wh, ww, CV_8UC1);
  bool any_obstacle = false;
  for (int y = 0; y < wh; ++y) {
    const int8_t* occ = &costmap->occupancy[static_cast<size_t>(g.index(window.x0, window.y0 + y))];
    uint8_t* row = src.ptr<uint8_t>(y);
    for (int x = 0; x < ww; ++x) {
      const bool obstacle = occ[x] == kOccupied;
      row[x] = obstacle ? 0 : 255;
      any_obstacle |= obstacle;
    }
  }
  cv::Mat distance;
  if (any_obstacle) cv::distanceTransform(src, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int y = region.y0; y < region.y1; ++y) {
    const float* drow = any_obstacle ? distance.ptr<float>(y - window.y0) : nullptr;
    for (int x = region.x0; x < region.x1; ++x) {
      const size_t i = static_cast<size_t>(g.index(x, y));
      if (costmap->occupancy[i] == kUnknown) {
        costmap->penalty[i] = kBlocked;
        continue;
      }
      const double d_m = drow ? drow[x - window.x0] * g.resolution_m
                              : std::numeric_limits<double>::infinity();
      costmap->penalty[i] = PenaltyAt(d_m, o);
    }
  }
}

}  // namespace

std::vector<std::string> CostmapOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(inscribed_radius_m >= 0.0 && inscribed_radius_m < 5.0))
    problems.push_back("inscribed_radius_m must be in [0, 5)");
  if (!(lethal_margin_m >= 0.0 && lethal_margin_m < 5.0)) problems.push_back("lethal_margin_m must be in [0, 5)");
  if (!(penalty_band_m >= 0.0 && penalty_band_m < 10.0))
    problems.push_back("penalty_band_m must be in [0, 10)");
  if (max_band_penalty < 0 || max_band_penalty > kMaxPenalty)
    problems.push_back("max_band_penalty must be in [0, " + std::to_string(kMaxPenalty) + "]");
  if (occupied_threshold < 1 || occupied_threshold > 100)
    problems.push_back("occupied_threshold must be in [1, 100]");
  if (tile_size_cells < 8 || tile_size_cells > 4096)
    problems.push_back("tile_size_cells must be in [8, 4096]");
  if (!(full_rebuild_fraction >= 0.0 && full_rebuild_fraction <= 1.0))
    problems.push_back("full_rebuild_fraction must be in [0, 1]");
  return problems;
}

CostmapBuilder::CostmapBuilder(const CostmapOptions& options) : options_(options) {}

Costmap BuildCostmap(const OccupancyGrid& grid, const CostmapOptions& options) {
  Costmap costmap;
  costmap.geometry = grid.geometry;
  costmap.occupancy.resize(grid.cells.size());
  for (size_t i = 0; i < grid.cells.size(); ++i)
    costmap.occupancy[i] = Normalize(grid.cells[i], options.occupied_threshold);
  costmap.penalty.assign(grid.cells.size(), kBlocked);
  if (grid.geometry.size() > 0)
    RecomputeRegion({0, 0, grid.geometry.width, grid.geometry.height},
                    InfluenceCells(options, grid.geometry.resolution_m), options, &costmap);
  return costmap;
}

const Costmap& CostmapBuilder::update(const OccupancyGrid& grid, UpdateStats* stats) {
  UpdateStats local;
  UpdateStats& st = stats ? *stats : local;
  st = UpdateStats{};
  const GridGeometry& ng = grid.geometry;
  const GridGeometry& og = costmap_.geometry;
  const double res = ng.resolution_m;
  bool reusable = !empty() && og.resolution_m == res && ng.size() > 0;
  int shift_x = 0, shift_y = 0;  // old cell (x, y) is new cell (x + shift_x, y + shift_y)
  if (reusable) {
    const double sx = (og.origin.x() - ng.origin.x()) / res, sy = (og.origin.y() - ng.origin.y()) / res;
    shift_x = static_cast<int>(std::lround(sx));
    shift_y = static_cast<int>(std::lround(sy));
    reusable = std::abs(sx - shift_x) < 1e-3 && std::abs(sy - shift_y) < 1e-3;
  }
  if (!reusable) {
    costmap_ = BuildCostmap(grid, options_);
    st.full_rebuild = true;
    st.changed_cells = ng.size();
    return costmap_;
  }

  const int tile = options_.tile_size_cells;
  const int tiles_x = (ng.width + tile - 1) / tile, tiles_y = (ng.height + tile - 1) / tile;
  std::vector<uint8_t> changed_tile(static_cast<size_t>(tiles_x) * tiles_y, 0);
  Costmap next;
  next.geometry = ng;
  next.occupancy.resize(grid.cells.size());
  next.penalty.assign(grid.cells.size(), kBlocked);
  // Normalize by table, and per row the span of cells inside the old map found once (this loop
  // over every cell of every map each navigator gets was a third of its map handling).
  std::array<int8_t, 256> normalized;
  for (int v = -128; v < 128; ++v)
    normalized[static_cast<uint8_t>(v)] = Normalize(static_cast<int8_t>(v), options_.occupied_threshold);
  for (int y = 0; y < ng.height; ++y) {
    const int oy = y - shift_y;
    // Old cell (x - shift_x, oy) exists for x in [inside_begin, inside_end).
    int inside_begin = ng.width, inside_end = ng.width;
    if (oy >= 0 && oy < og.height) {
      inside_begin = std::clamp(shift_x, 0, ng.width);
      inside_end = std::clamp(og.width + shift_x, inside_begin, ng.width);
    }
    const size_t row = static_cast<size_t>(ng.index(0, y));
    const auto changed = [&](int x) {
      ++st.changed_cells;
      changed_tile[static_cast<size_t>((y / tile) * tiles_x + x / tile)] = 1;
    };
    for (int x = 0; x < ng.width; ++x) {
      const size_t i = row + static_cast<size_t>(x);
      const int8_t value = normalized[static_cast<uint8_t>(grid.cells[i])];
      next.occupancy[i] = value;
      if (x < inside_begin || x >= inside_end) {
        if (value != kUnknown) changed(x);
        continue;
      }
      const size_t oi = static_cast<size_t>(og.index(x - shift_x, oy));
      if (value != costmap_.occupancy[oi])
        changed(x);
      else
        next.penalty[i] = costmap_.penalty[oi];
    }
  }
  if (st.changed_cells == 0 && ng == og) return costmap_;  // nothing to do

  // A change influences cells up to `influence` away: dilate the changed tiles by that much.
  const int influence = InfluenceCells(options_, res);
  const int reach = (influence + tile - 1) / tile;
  std::vector<uint8_t> dirty(changed_tile.size(), 0);
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx) {
      if (!changed_tile[static_cast<size_t>(ty * tiles_x + tx)]) continue;
      for (int dy = std::max(0, ty - reach); dy <= std::min(tiles_y - 1, ty + reach); ++dy)
        for (int dx = std::max(0, tx - reach); dx <= std::min(tiles_x - 1, tx + reach); ++dx)
          dirty[static_cast<size_t>(dy * tiles_x + dx)] = 1;
    }
  const int dirty_count = static_cast<int>(std::count(dirty.begin(), dirty.end(), 1));
  costmap_ = std::move(next);
  if (dirty_count > options_.full_rebuild_fraction * static_cast<double>(dirty.size())) {
    RecomputeRegion({0, 0, ng.width, ng.height}, influence, options_, &costmap_);
    st.full_rebuild = true;
    st.recomputed_tiles = static_cast<int>(dirty.size());
    return costmap_;
  }
  // Recompute runs of dirty tiles along each tile row, one region for a run that the rows below
  // repeat (the same first and last tile): each region's window reaches `influence` beyond it, so
  // a block of dirty tiles as one region transforms less than row by row. The penalties do not
  // depend on the window (it holds every obstacle within reach of the region's cells).
  const auto dirty_at = [&](int tx, int ty) {
    return tx >= 0 && tx < tiles_x && dirty[static_cast<size_t>(ty * tiles_x + tx)] != 0;
  };
  const auto same_run = [&](int tx, int end, int ty) {
    if (dirty_at(tx - 1, ty) || dirty_at(end, ty)) return false;
    for (int x = tx; x < end; ++x)
      if (!dirty_at(x, ty)) return false;
    return true;
  };
  for (int ty = 0; ty < tiles_y; ++ty) {
    int tx = 0;
    while (tx < tiles_x) {
      if (!dirty_at(tx, ty)) {
        ++tx;
        continue;
      }
      int end = tx;
      while (dirty_at(end, ty)) ++end;
      int bottom = ty + 1;
      for (; bottom < tiles_y && same_run(tx, end, bottom); ++bottom)
        std::fill(&dirty[static_cast<size_t>(bottom * tiles_x + tx)], &dirty[static_cast<size_t>(bottom * tiles_x + end)], 0);
      const Rect region{tx * tile, ty * tile, std::min(ng.width, end * tile),
                        std::min(ng.height, bottom * tile)};
      RecomputeRegion(region, influence, options_, &costmap_);
      st.recomputed_tiles += (end - tx) * (bottom - ty);
      tx = end;
    }
  }
  return costmap_;
}

int ClearRobotBodies(const std::vector<Eigen::Vector2d>& positions, double radius_m, int occupied_threshold,
                     OccupancyGrid* grid) {
  int cleared = 0;
  for (const Eigen::Vector2d& p : positions)
    ForEachCellInDisk(grid->geometry, p, radius_m, [&](int i) {
      int8_t& cell = grid->cells[static_cast<size_t>(i)];
      if (cell >= occupied_threshold) {
        cell = kFree;
        ++cleared;
      }
    });
  return cleared;
}

void MarkRobotBodies(const std::vector<Eigen::Vector2d>& positions, double radius_m,
                     OccupancyGrid* grid) {
  for (const Eigen::Vector2d& p : positions)
    ForEachCellInDisk(grid->geometry, p, radius_m,
                      [&](int i) { grid->cells[static_cast<size_t>(i)] = kOccupied; });
}

}  // namespace coop_explore
