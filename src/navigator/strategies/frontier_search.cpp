#include "coop_explore/navigator/strategies/frontier_search.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace coop_explore {

std::vector<std::string> FrontierSearchOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(min_frontier_size_m >= 0.0))
    problems.push_back("min_frontier_size_m must be >= 0 (got " +
                       std::to_string(min_frontier_size_m) + ")");
  if (connectivity != 4 && connectivity != 8)
    problems.push_back("frontier_connectivity must be 4 or 8 (got " +
                       std::to_string(connectivity) + ")");
  return problems;
}

namespace {
// The 8 neighbours of a cell, its 4-neighbours first: the first 4 define a frontier cell, all 8
// (or the first 4, with connectivity 4) join frontier cells into frontiers.
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
}  // namespace

bool IsFrontierCell(const Costmap& costmap, int cell, bool map_border_is_frontier) {
  if (!costmap.isFree(cell)) return false;
  const GridGeometry& g = costmap.geometry;
  const int cx = g.cellX(cell), cy = g.cellY(cell);
  for (int k = 0; k < 4; ++k) {
    const int nx = cx + kDx[k], ny = cy + kDy[k];
    if (!g.contains(nx, ny)) {
      if (map_border_is_frontier) return true;
      continue;
    }
    if (costmap.isUnknown(g.index(nx, ny))) return true;
  }
  return false;
}

Eigen::Vector2d DirectionToUnknown(const Costmap& costmap, int cell) {
  const GridGeometry& g = costmap.geometry;
  const int cx = g.cellX(cell), cy = g.cellY(cell);
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();
  for (int k = 0; k < 4; ++k)
    if (g.contains(cx + kDx[k], cy + kDy[k]) && costmap.isUnknown(g.index(cx + kDx[k], cy + kDy[k])))
      direction += Eigen::Vector2d(kDx[k], kDy[k]);
  return direction;
}

namespace {

// The frontier cells among the cells `reached` accepts, by increasing index. Interior cells are
// tested inline, border cells by IsFrontierCell.
template <typename Reached>
std::vector<int> FrontierCellsWhere(const Costmap& costmap, bool map_border_is_frontier,
                                    Reached&& reached) {
  const GridGeometry& g = costmap.geometry;
  std::vector<int> cells;
  const int width = g.width, height = g.height;
  const int8_t* const occupancy = costmap.occupancy.data();
  for (int cy = 0; cy < height; ++cy)
    for (int cx = 0; cx < width; ++cx) {
      const int cell = cy * width + cx;
      if (occupancy[cell] != kFree || !reached(cell)) continue;
      const bool frontier =
          cx > 0 && cy > 0 && cx < width - 1 && cy < height - 1
              ? occupancy[cell - 1] == kUnknown || occupancy[cell + 1] == kUnknown ||
                    occupancy[cell - width] == kUnknown || occupancy[cell + width] == kUnknown
              : IsFrontierCell(costmap, cell, map_border_is_frontier);
      if (frontier) cells.push_back(cell);
    }
  return cells;
}

}  // namespace

std::vector<int> FindFrontierCells(const Costmap& costmap, const std::vector<uint8_t>& reachable,
                                   bool map_border_is_frontier) {
  assert(reachable.size() == static_cast<size_t>(costmap.geometry.size()));
  // The test of FrontierCellsWhere, eight cells at a time away from the grid border (the grid
  // is large, frontier cells are few).
  const GridGeometry& g = costmap.geometry;
  const int width = g.width, height = g.height;
  const int8_t* const occupancy = costmap.occupancy.data();
  const uint8_t* const r = reachable.data();
  std::vector<int> cells;
  // Eight cells at a time where all eight and their 4-neighbours lie inside the grid: byte masks
  // (0x80 in each byte where the test holds) of free, reachable and "an unknown 4-neighbour".
  constexpr uint64_t kLow7 = 0x7f7f7f7f7f7f7f7full, kHigh = 0x8080808080808080ull;
  const auto load = [](const void* p) {
    uint64_t word;
    std::memcpy(&word, p, sizeof(word));
    return word;
  };
  const auto zero_bytes = [](uint64_t v) { return ~(((v & kLow7) + kLow7) | v | kLow7); };
  static_assert(kFree == 0 && kUnknown == -1, "the byte masks below test 0 and 0xff");
  const auto test_cell = [&](int cell, int cx, bool inner_row) {
    if (!r[cell] || occupancy[cell] != kFree) return;
    const bool frontier =
        inner_row && cx > 0 && cx < width - 1
            ? occupancy[cell - 1] == kUnknown || occupancy[cell + 1] == kUnknown ||
                  occupancy[cell - width] == kUnknown || occupancy[cell + width] == kUnknown
            : IsFrontierCell(costmap, cell, map_border_is_frontier);
    if (frontier) cells.push_back(cell);
  };
  for (int cy = 0; cy < height; ++cy) {
    const int row = cy * width;
    const bool inner_row = cy > 0 && cy < height - 1;
    int cx = 0;
    if (inner_row) {
      test_cell(row, 0, true);
      for (cx = 1; cx + 8 < width; cx += 8) {
        const int cell = row + cx;
        const uint64_t reach = load(r + cell);
        if (reach == 0) continue;
        const uint64_t unknown_next =
            zero_bytes(~load(occupancy + cell - 1)) | zero_bytes(~load(occupancy + cell + 1)) |
            zero_bytes(~load(occupancy + cell - width)) | zero_bytes(~load(occupancy + cell + width));
        uint64_t hits = zero_bytes(load(occupancy + cell)) & ~zero_bytes(reach) & unknown_next &
                        kHigh;
        for (; hits != 0; hits &= hits - 1)
          cells.push_back(cell + __builtin_ctzll(hits) / 8);  // little-endian: byte k = cell + k
      }
    }
    for (; cx < width; ++cx) test_cell(row + cx, cx, inner_row);
  }
  return cells;
}

std::vector<Frontier> FindFrontiers(const Costmap& costmap, const WavefrontResult& from_robot,
                                    const FrontierSearchOptions& options) {
  assert(from_robot.geometry == costmap.geometry);
  const uint32_t* const cost = from_robot.cost.data();
  return GroupFrontiers(costmap, from_robot,
                        FrontierCellsWhere(costmap, options.map_border_is_frontier,
                                           [cost](int cell) { return cost[cell] != kUnreached; }),
                        options);
}

namespace {

// Whether the reachable frontier cells `cells` (one group of GroupFrontiers) belong to a
// frontier at least min_frontier_size_m long when its unreachable frontier cells count too: the
// free cells with an unknown neighbour that join them, reachable or not. A speck is a small
// unknown patch; a few reachable cells of a long frontier are the way to a large unknown area
// whose edge lies mostly in the inflation (a room seen through a door from the corridor: the
// unseen cells right behind the door leave only a handful of reachable frontier cells in the
// doorway, and the frontier along the room's seen part lies beyond the lethal band of the
// jambs). The search stops once it has counted enough cells.
bool PartOfLongFrontier(const Costmap& costmap, const std::vector<int>& cells,
                        const FrontierSearchOptions& options) {
  const GridGeometry& g = costmap.geometry;
  const size_t needed =
      static_cast<size_t>(std::ceil(options.min_frontier_size_m / g.resolution_m - 1e-9));
  const int neighbours = options.connectivity == 4 ? 4 : 8;
  std::vector<int> seen(cells.begin(), cells.end());  // few: the search stops at `needed`
  std::vector<int> stack(cells.begin(), cells.end());
  while (!stack.empty() && seen.size() < needed) {
    const int cell = stack.back();
    stack.pop_back();
    const int cx = g.cellX(cell), cy = g.cellY(cell);
    for (int k = 0; k < neighbours && seen.size() < needed; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (!g.contains(nx, ny)) continue;
      const int next = g.index(nx, ny);
      if (std::find(seen.begin(), seen.end(), next) != seen.end() ||
          !IsFrontierCell(costmap, next, options.map_border_is_frontier))
        continue;
      seen.push_back(next);
      stack.push_back(next);
    }
  }
  return seen.size() >= needed;
}

}  // namespace

std::vector<std::vector<int>> ConnectFrontierCells(const Costmap& costmap,
                                                   const std::vector<int>& candidates,
                                                   const FrontierSearchOptions& options) {
  const GridGeometry& g = costmap.geometry;
  assert(std::is_sorted(candidates.begin(), candidates.end()));
  // Per candidate: grouped yet. Neighbours are looked up in the sorted candidates (no grid-sized
  // array: frontier cells are few, the grid is large).
  std::vector<uint8_t> grouped(candidates.size(), 0);
  const auto position = [&candidates](int cell) {
    const auto it = std::lower_bound(candidates.begin(), candidates.end(), cell);
    return it != candidates.end() && *it == cell ? it - candidates.begin() : -1;
  };
  const int neighbours = options.connectivity == 4 ? 4 : 8;
  std::vector<std::vector<int>> groups;
  std::vector<int> stack;
  // Each group is the connected set of its seed.
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (grouped[k]) continue;
    std::vector<int> cells;
    grouped[k] = 1;
    stack.assign(1, candidates[k]);
    while (!stack.empty()) {
      const int cell = stack.back();
      stack.pop_back();
      cells.push_back(cell);
      const int cx = g.cellX(cell), cy = g.cellY(cell);
      for (int k = 0; k < neighbours; ++k) {
        const int nx = cx + kDx[k], ny = cy + kDy[k];
        if (!g.contains(nx, ny)) continue;
        const int next = g.index(nx, ny);
        const auto at = position(next);
        if (at < 0 || grouped[static_cast<size_t>(at)]) continue;
        grouped[static_cast<size_t>(at)] = 1;
        stack.push_back(next);
      }
    }
    const double size_m = static_cast<double>(cells.size()) * g.resolution_m;
    if (size_m + 1e-9 < options.min_frontier_size_m && !PartOfLongFrontier(costmap, cells, options))
      continue;
    groups.push_back(std::move(cells));
  }
  return groups;
}

std::vector<Frontier> OrderFrontiers(const Costmap& costmap, const WavefrontResult& from_robot,
                                     std::vector<std::vector<int>> groups) {
  assert(from_robot.geometry == costmap.geometry);
  const GridGeometry& g = costmap.geometry;
  const auto by_cost = [&](int a, int b) {
    const uint32_t ca = from_robot.cost[static_cast<size_t>(a)];
    const uint32_t cb = from_robot.cost[static_cast<size_t>(b)];
    return ca != cb ? ca < cb : a < b;
  };
  std::vector<Frontier> frontiers;
  for (std::vector<int>& cells : groups) {
    Frontier f;
    f.cells = std::move(cells);
    f.size_m = static_cast<double>(f.cells.size()) * g.resolution_m;
    std::sort(f.cells.begin(), f.cells.end(), by_cost);
    f.closest_cell = f.cells.front();
    f.travel_cost = from_robot.cost[static_cast<size_t>(f.closest_cell)];
    f.travel_distance_m = from_robot.costToMetres(f.travel_cost);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const int cell : f.cells) sum += g.indexToWorld(cell);
    f.centroid = sum / static_cast<double>(f.cells.size());
    frontiers.push_back(std::move(f));
  }
  std::sort(frontiers.begin(), frontiers.end(), [&](const Frontier& a, const Frontier& b) {
    return by_cost(a.closest_cell, b.closest_cell);
  });
  int first = 0;
  for (Frontier& f : frontiers) {
    f.first = first;
    first += static_cast<int>(f.cells.size());
  }
  return frontiers;
}

std::vector<Frontier> GroupFrontiers(const Costmap& costmap, const WavefrontResult& from_robot,
                                     const std::vector<int>& candidates,
                                     const FrontierSearchOptions& options) {
  return OrderFrontiers(costmap, from_robot, ConnectFrontierCells(costmap, candidates, options));
}

}  // namespace coop_explore
