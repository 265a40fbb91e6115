#ifndef COOP_EXPLORE_TEST_UNIT_NAVIGATOR_STRATEGIES_TEST_HELPERS_H_
#define COOP_EXPLORE_TEST_UNIT_NAVIGATOR_STRATEGIES_TEST_HELPERS_H_

#include <random>
#include <string>
#include <vector>

#include "coop_explore/common/costmap.h"
#include "coop_explore/navigator/strategies/exploration_loop.h"
#include "coop_explore/navigator/strategies/strategy.h"

namespace coop_explore {
namespace testing {

// A costmap from rows of text, the first row at the top (largest y): '.' free, '#' occupied,
// '?' unknown, '-' free but lethal (inside an obstacle's inflation: blocked). Cells are
// `resolution_m` wide, origin (0, 0). Occupied and unknown cells are blocked, '.' cells have
// penalty 0 (no inflation unless drawn: tests state distances in cells).
inline Costmap MakeCostmap(const std::vector<std::string>& rows, double resolution_m = 1.0) {
  Costmap c;
  c.geometry.resolution_m = resolution_m;
  c.geometry.width = static_cast<int>(rows.front().size());
  c.geometry.height = static_cast<int>(rows.size());
  c.occupancy.assign(static_cast<size_t>(c.geometry.size()), kUnknown);
  c.penalty.assign(static_cast<size_t>(c.geometry.size()), kBlocked);
  for (int r = 0; r < c.geometry.height; ++r) {
    const int cy = c.geometry.height - 1 - r;
    for (int cx = 0; cx < c.geometry.width; ++cx) {
      const char ch = rows[static_cast<size_t>(r)].at(static_cast<size_t>(cx));
      const int i = c.geometry.index(cx, cy);
      if (ch == '.') {
        c.occupancy[i] = kFree;
        c.penalty[i] = 0;
      } else if (ch == '-') {
        c.occupancy[i] = kFree;
      } else if (ch == '#') {
        c.occupancy[i] = kOccupied;
      }
    }
  }
  return c;
}

// A room seen from the corridor (bottom row) through a door: the cells right behind the door are
// unseen, and the seen part of the room lies in the inflation of the door's jambs ('-'). Of the
// room's long frontier (10 cells) only the doorway cell (4, 2) is reachable: the way into the
// room, not a speck.
inline const std::vector<std::string> kRoomBehindDoor = {
    "#########",  //
    "#???????#",  //
    "#-------#",  //
    "#---?---#",  //
    "####.####",  //
    "#.......#",  //
    "#########"};

// A random map: free with probability p_free, else half occupied / half unknown; a border of
// unknown on the left edge so there is always something to explore.
inline Costmap RandomCostmap(int width, int height, double p_free, std::mt19937* rng) {
  std::vector<std::string> rows(static_cast<size_t>(height), std::string(width, '.'));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& row : rows)
    for (char& ch : row) {
      const double x = u(*rng);
      ch = x < p_free ? '.' : (x < p_free + (1.0 - p_free) / 2 ? '#' : '?');
    }
  return MakeCostmap(rows);
}

// The centre of cell (cx, cy) of a costmap.
inline Eigen::Vector2d At(const Costmap& c, int cx, int cy) { return c.geometry.cellToWorld(cx, cy); }
inline Pose2D PoseAt(const Costmap& c, int cx, int cy) {
  const Eigen::Vector2d p = At(c, cx, cy);
  return {p.x(), p.y(), 0.0};
}

inline TeamMemberState Member(int id, const Pose2D& pose, double stamp_s = 0.0,
                              uint8_t status = robot_status::kExploring) {
  TeamMemberState s;
  s.robot_id = id;
  s.pose = pose;
  s.stamp_s = stamp_s;
  s.status = status;
  return s;
}

// Input options of the tests: the shipped defaults, but single-cell frontiers count.
inline StrategyInputOptions TestInputOptions() {
  StrategyInputOptions o;
  o.frontier_search.min_frontier_size_m = 0.0;
  return o;
}

// Builds the input the named strategy needs and runs it.
inline StrategyDecision Decide(ExplorationStrategy& strategy, const Costmap& costmap, int robot_id,
                               const Pose2D& pose, const std::vector<TeamMemberState>& team,
                               const StrategyInputOptions& options = TestInputOptions()) {
  const StrategyInput input =
      BuildStrategyInput(costmap, robot_id, pose, team, 0.0, strategy.needs(), options);
  return strategy.decide(input);
}

inline std::unique_ptr<ExplorationStrategy> Configured(const std::string& name,
                                                       const StrategyOptions& options = {}) {
  std::unique_ptr<ExplorationStrategy> s = CreateStrategy(name);
  if (s) s->configure(options);
  return s;
}

}  // namespace testing
}  // namespace coop_explore

#endif  // COOP_EXPLORE_TEST_UNIT_NAVIGATOR_STRATEGIES_TEST_HELPERS_H_
