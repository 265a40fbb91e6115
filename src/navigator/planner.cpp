#include "coop_explore/navigator/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "coop_explore/common/wavefront.h"

namespace coop_explore {
namespace {

bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

std::string Format(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// Sets blocked cells within `radius_m` of `centre` that `carve(cell)` selects to `value`.
template <typename Pred>
void CarveDisk(const GridGeometry& g, const Eigen::Vector2d& centre, double radius_m, uint16_t value,
               Pred carve, std::vector<uint16_t>* penalty) {
  ForEachCellInDisk(g, centre, radius_m, [&](int i) {
    uint16_t& cell = (*penalty)[static_cast<size_t>(i)];
    if (cell == kBlocked && carve(i)) cell = value;
  });
}


}  // namespace

std::vector<std::string> PlannerOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(robot_clearance_radius_m >= 0.0 && robot_clearance_radius_m < 5.0))
    problems.push_back("robot_clearance_radius_m must be in [0, 5)");
  if (!(team_clearance_radius_m >= 0.0 && team_clearance_radius_m < 5.0))
    problems.push_back("team_clearance_radius_m must be in [0, 5)");
  if (carved_penalty < 0 || carved_penalty > kMaxPenalty)
    problems.push_back("carved_penalty must be in [0, " + std::to_string(kMaxPenalty) + "]");
  if (!(teammate_penalty_radius_m >= 0.0 && teammate_penalty_radius_m < 5.0))
    problems.push_back("teammate_penalty_radius_m must be in [0, 5)");
  if (teammate_penalty < 0 || teammate_penalty > kMaxPenalty)
    problems.push_back("teammate_penalty must be in [0, " + std::to_string(kMaxPenalty) + "]");
  if (!(goal_search_radius_m >= 0.0 && goal_search_radius_m < 50.0))
    problems.push_back("goal_search_radius_m must be in [0, 50)");
  return problems;
}

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kInvalidGoal: return "invalid goal";
    case PlanStatus::kEmptyCostmap: return "no map yet";
    case PlanStatus::kStartOutsideMap: return "start outside the map";
    case PlanStatus::kGoalOutsideMap: return "goal outside the map";
    case PlanStatus::kGoalBlocked: return "goal blocked";
    case PlanStatus::kUnreachable: return "goal unreachable";
  }
  return "unknown";
}

Planner::Planner(const PlannerOptions& options) : options_(options) {}

std::vector<uint16_t> Planner::carvedPenalty(const Costmap& costmap, const Eigen::Vector2d& start,
                                             const std::vector<Eigen::Vector2d>& other_robots,
                                             const std::vector<Eigen::Vector2d>& avoided_robots) const {
  std::vector<uint16_t> penalty = costmap.penalty;
  const uint16_t value = static_cast<uint16_t>(options_.carved_penalty);
  CarveDisk(costmap.geometry, start, options_.robot_clearance_radius_m, value,
            [](int) { return true; }, &penalty);
  for (const Eigen::Vector2d& robot : other_robots) {
    if (!Finite(robot)) continue;
    CarveDisk(costmap.geometry, robot, options_.team_clearance_radius_m, value,
              [&costmap](int i) { return !costmap.isUnknown(i); }, &penalty);
  }
  if (options_.teammate_penalty > 0) {
    const uint16_t teammate = static_cast<uint16_t>(options_.teammate_penalty);
    for (const Eigen::Vector2d& robot : avoided_robots) {
      if (!Finite(robot)) continue;
      ForEachCellInDisk(costmap.geometry, robot, options_.teammate_penalty_radius_m, [&](int i) {
        uint16_t& cell = penalty[static_cast<size_t>(i)];
        if (cell != kBlocked && cell < teammate) cell = teammate;
      });
    }
  }
  return penalty;
}

Plan Planner::plan(const Costmap& costmap, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                   const std::vector<Eigen::Vector2d>& other_robots,
                   const std::vector<Eigen::Vector2d>& avoided_robots) {
  Plan plan;
  plan.goal = goal;
  const GridGeometry& g = costmap.geometry;
  auto fail = [&plan](PlanStatus status, const std::string& reason) {
    plan.status = status;
    plan.reason = reason;
    return plan;
  };
  if (!Finite(start) || !Finite(goal)) return fail(PlanStatus::kInvalidGoal, "start or goal is not finite");
  if (g.size() == 0) return fail(PlanStatus::kEmptyCostmap, "no map received yet");
  const int start_cell = g.worldToIndex(start);
  if (start_cell < 0) return fail(PlanStatus::kStartOutsideMap, "start " + Format(start) + " is outside the map");
  const int goal_cell = g.worldToIndex(goal);
  if (goal_cell < 0) return fail(PlanStatus::kGoalOutsideMap, "goal " + Format(goal) + " is outside the map");

  const std::vector<uint16_t> penalty = carvedPenalty(costmap, start, other_robots, avoided_robots);
  const bool goal_passable = penalty[static_cast<size_t>(goal_cell)] != kBlocked;
  auto finish = [&plan, &g](const std::vector<int>& cells, uint32_t cost) {
    plan.points.reserve(cells.size());
    for (int cell : cells) plan.points.push_back(g.indexToWorld(cell));
    plan.length_m = PathLength(plan.points);
    plan.cost = cost;
    plan.status = PlanStatus::kOk;
    return plan;
  };
  // A* towards a passable goal; where it is blocked, or not reached, the wave has settled every
  // reachable cell, to move the goal to the nearest of them.
  WavefrontOptions wave_options;
  wave_options.record_order = false;
  wave_options.record_labels = false;
  wave_options.record_parents = false;  // one path, found by the costs (Wavefront::pathTo)
  wave_options.goal_cell = goal_passable ? goal_cell : -1;
  wavefront_.setGrid(g, penalty);
  wavefront_.recompute({{start_cell, 0, 0}}, wave_options, &wave_);
  const WavefrontResult& wave = wave_;
  if (goal_passable && wave.reached(goal_cell))
    return finish(wavefront_.pathTo(wave, goal_cell), wave.cost[static_cast<size_t>(goal_cell)]);

  int target = goal_cell;
  {
    // Nearest reached cell to the goal within the search radius (ties: the cheaper to reach).
    const double radius = options_.goal_search_radius_m;
    const Eigen::Vector2i c = g.worldToCell(goal);
    const int r = static_cast<int>(std::ceil(radius / g.resolution_m));
    double best_d2 = std::numeric_limits<double>::infinity();
    uint32_t best_cost = kUnreached;
    target = -1;
    for (int y = c.y() - r; y <= c.y() + r; ++y)
      for (int x = c.x() - r; x <= c.x() + r; ++x) {
        if (!g.contains(x, y)) continue;
        const int i = g.index(x, y);
        if (!wave.reached(i)) continue;
        const double d2 = (g.cellToWorld(x, y) - goal).squaredNorm();
        if (d2 > radius * radius) continue;
        const uint32_t cost = wave.cost[static_cast<size_t>(i)];
        if (d2 < best_d2 || (d2 == best_d2 && cost < best_cost)) {
          best_d2 = d2;
          best_cost = cost;
          target = i;
        }
      }
    if (target < 0) {
      std::ostringstream reason;
      reason << "goal " << Format(goal) << " is "
             << (costmap.isUnknown(goal_cell) ? "in unknown space"
                 : !goal_passable             ? "in an obstacle"
                                              : "not connected to the robot")
             << " and no reachable free cell lies within " << radius << " m of it";
      return fail(goal_passable ? PlanStatus::kUnreachable : PlanStatus::kGoalBlocked, reason.str());
    }
    plan.goal_moved = true;
    plan.goal = g.indexToWorld(target);
  }
  return finish(wavefront_.pathTo(wave, target), wave.cost[static_cast<size_t>(target)]);
}

double PathLength(const std::vector<Eigen::Vector2d>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace coop_explore
