#ifndef COOP_EXPLORE_NAVIGATOR_STRATEGIES_FRONTIER_SEARCH_H_
#define COOP_EXPLORE_NAVIGATOR_STRATEGIES_FRONTIER_SEARCH_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"
#include "coop_explore/common/wavefront.h"

namespace coop_explore {

struct FrontierSearchOptions {
  // Frontiers shorter than this (cells * resolution) are specks and ignored. A frontier's
  // length counts the unreachable frontier cells joined to its reachable ones too: a few
  // reachable cells of a long frontier (a doorway into a room whose seen edge lies in the jambs'
  // inflation) are the way to a large unknown area, not a speck.
  double min_frontier_size_m = 0.3;
  // Whether a free cell on the edge of the costmap counts as a frontier (the world goes on
  // beyond the mapped rectangle, so by default it does).
  bool map_border_is_frontier = true;
  // 4 or 8: how frontier cells connect into one frontier. (A frontier cell is always one with an
  // unknown 4-neighbour.)
  int connectivity = 8;

  // Every problem, one line each; empty when valid.
  std::vector<std::string> Validate() const;
};

// A connected set of frontier cells, all reachable from the robot.
struct Frontier {
  std::vector<int> cells;            // grid indices, by increasing travel cost from the robot
  int closest_cell = -1;             // == cells.front(): the cell the robot reaches first
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // mean of the cell centres (map frame, m)
  double travel_distance_m = 0.0;    // travel to closest_cell (wavefront cost in metres,
                                     // penalties included)
  uint32_t travel_cost = 0;          // the wavefront cost of closest_cell
  double size_m = 0.0;               // cells.size() * resolution, before blacklisting
  int first = 0;                     // index of cells[0] in StrategyInput's per-cell arrays
};

// Frontier search on a wave that started at the robot (`from_robot`, computed on `costmap`'s
// penalty). A frontier cell is a free cell of the costmap that the wave reached and that has an
// unknown 4-neighbour (or lies on the grid border, if map_border_is_frontier). Frontier cells
// are joined into frontiers with `connectivity`; frontiers shorter than min_frontier_size_m are
// dropped, their length measured over the free cells with an unknown 4-neighbour (reachable or
// not) joined to them with `connectivity`. Returns the frontiers by increasing travel cost of their closest cell (ties: smaller
// cell index), each frontier's cells by increasing cost (ties: smaller index). `first` is set
// to the running offset of the concatenated cells. Runs no search: it reads the wave.
// Precondition (asserted): from_robot.geometry == costmap.geometry.
std::vector<Frontier> FindFrontiers(const Costmap& costmap, const WavefrontResult& from_robot,
                                    const FrontierSearchOptions& options);

// The two halves of FindFrontiers, for a caller that knows the reachable cells before the wave
// runs (BuildStrategyInput: its own wave then stops once the frontier cells are settled).
// FindFrontierCells: the frontier cells among the cells marked in `reachable` (one entry per
// cell, non-zero = reachable), by increasing index. GroupFrontiers: FindFrontiers on those cells
// (`frontier_cells` by increasing index, as FindFrontierCells returns them); `from_robot` need
// only hold the exact cost of each of them. FindFrontiers(c, w, o) ==
// GroupFrontiers(c, w, FindFrontierCells(c, <cells w reached>, o.map_border_is_frontier), o).
std::vector<int> FindFrontierCells(const Costmap& costmap, const std::vector<uint8_t>& reachable,
                                   bool map_border_is_frontier);
std::vector<Frontier> GroupFrontiers(const Costmap& costmap, const WavefrontResult& from_robot,
                                     const std::vector<int>& frontier_cells,
                                     const FrontierSearchOptions& options);
// The two halves of GroupFrontiers: the connected sets of `frontier_cells` that pass the size
// rule (no costs needed), then the frontiers they make, ordered by `from_robot`'s costs (cells
// it did not reach come last, by index).
std::vector<std::vector<int>> ConnectFrontierCells(const Costmap& costmap,
                                                   const std::vector<int>& frontier_cells,
                                                   const FrontierSearchOptions& options);
std::vector<Frontier> OrderFrontiers(const Costmap& costmap, const WavefrontResult& from_robot,
                                     std::vector<std::vector<int>> groups);

// True if `cell` is a frontier cell by the rule above (the reachability test aside).
bool IsFrontierCell(const Costmap& costmap, int cell, bool map_border_is_frontier);

// The sum of the unit steps from `cell` to those of its 4 neighbours (inside the grid) that are
// unknown: the direction from a frontier cell into the unknown (zero if none).
Eigen::Vector2d DirectionToUnknown(const Costmap& costmap, int cell);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_STRATEGIES_FRONTIER_SEARCH_H_
