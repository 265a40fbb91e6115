#include "coop_explore/navigator/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "coop_explore/common/bucket_queue.h"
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


// Octile distance in wavefront cost units: a lower bound of every path's cost (penalties >= 0).
inline uint32_t Octile(int dx, int dy) {
  dx = std::abs(dx);
  dy = std::abs(dy);
  const int lo = std::min(dx, dy), hi = std::max(dx, dy);
  return static_cast<uint32_t>(lo) * kDiagonalStep + static_cast<uint32_t>(hi - lo) * kStraightStep;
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

Planner::Planner(const PlannerOptions& options) : options_(options) {
  for (uint16_t p = 0; p <= kMaxPenalty; ++p) {
    straight_cost_[p] = WavefrontStepCost(kStraightStep, p);
    diagonal_cost_[p] = WavefrontStepCost(kDiagonalStep, p);
  }
}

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

bool Planner::searchAStar(const GridGeometry& g, const std::vector<uint16_t>& penalty, int start,
                          int goal, std::vector<int>* cells, uint32_t* cost) {
  const size_t n = static_cast<size_t>(g.size());
  if (nodes_.size() != n || generation_ >= (std::numeric_limits<uint32_t>::max() >> 3) - 2) {
    nodes_.assign(n, Node{0, 0});
    generation_ = 0;
  }
  generation_ += 2;
  const uint32_t open = generation_, closed = generation_ + 1;
  const int gx = g.cellX(goal), gy = g.cellY(goal), width = g.width;
  // f = g + octile never decreases along the search and grows by at most one step cost plus
  // one diagonal per expansion: Dial's buckets hold it exactly.
  const uint32_t max_step = WavefrontStepCost(kDiagonalStep, kMaxPenalty);
  if (!queue_ || queue_max_increment_ != max_step + kDiagonalStep) {
    queue_max_increment_ = max_step + kDiagonalStep;
    queue_ = std::make_unique<BucketQueue>(queue_max_increment_);
  }
  BucketQueue& queue = *queue_;
  queue.clear();
  const uint32_t start_f = Octile(g.cellX(start) - gx, g.cellY(start) - gy);
  queue.startAt(start_f);
  nodes_[static_cast<size_t>(start)] = Node{0, open << 3};
  queue.push(start_f, start);
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int height = g.height;
  const int offsets[8] = {1, -1, width, -width, width + 1, -width + 1, width - 1, -width - 1};
  const uint16_t* const pen = penalty.data();
  Node* const nodes = nodes_.data();
  const double inverse_width = 1.0 / width;
  // Expansion order, tie-breaking (LIFO per key) and neighbour order are those of the plain
  // formulation; only bounds checks (interior cells need none) and step costs (tables) are cheaper.
  while (!queue.empty()) {
    uint32_t f = 0;
    const int cell = queue.pop(&f);
    const size_t c = static_cast<size_t>(cell);
    Node& here = nodes[c];
    if ((here.tag >> 3) == closed) continue;  // stale entry
    // cell / width without an integer division (exact after the correction).
    int cy = static_cast<int>(static_cast<double>(cell) * inverse_width);
    if (cy * width > cell) --cy;
    if ((cy + 1) * width <= cell) ++cy;
    const int cx = cell - cy * width;
    const uint32_t g_here = here.g;
    if (g_here + Octile(cx - gx, cy - gy) != f) continue;  // stale entry (cost improved since)
    here.tag = (closed << 3) | (here.tag & 7);
    if (cell == goal) {
      *cost = g_here;
      cells->clear();
      for (int k = goal;; k -= offsets[nodes[static_cast<size_t>(k)].tag & 7]) {
        cells->push_back(k);
        if (k == start) break;
      }
      std::reverse(cells->begin(), cells->end());
      return true;
    }
    const bool interior = cx > 0 && cy > 0 && cx < width - 1 && cy < height - 1;
    for (int k = 0; k < 8; ++k) {
      if (!interior && !g.contains(cx + kDx[k], cy + kDy[k])) continue;
      const int next = cell + offsets[k];
      const uint16_t p = pen[next];
      Node& there = nodes[next];
      const uint32_t there_stamp = there.tag >> 3;
      if (there_stamp == closed || p == kBlocked) continue;
      if (k >= 4 && (pen[cell + kDx[k]] == kBlocked || pen[cell + kDy[k] * width] == kBlocked))
        continue;  // no corner cutting, as the wavefront
      const uint32_t candidate =
          g_here + (k < 4 ? straight_cost_ : diagonal_cost_)[std::min<uint16_t>(p, kMaxPenalty)];
      if (there_stamp != open || candidate < there.g) {
        there = Node{candidate, (open << 3) | static_cast<uint32_t>(k)};
        queue.push(candidate + Octile(cx + kDx[k] - gx, cy + kDy[k] - gy), next);
      }
    }
  }
  return false;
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
  std::vector<int> cells;
  uint32_t cost = 0;
  if (goal_passable && searchAStar(g, penalty, start_cell, goal_cell, &cells, &cost))
    return finish(cells, cost);

  // Blocked or not reached: every reachable cell, to move the goal to the nearest of them.
  WavefrontOptions wave_options;
  wave_options.record_order = false;
  wavefront_.setGrid(g, penalty);
  wavefront_.compute({{start_cell, 0, 0}}, wave_options, &wave_);
  const WavefrontResult& wave = wave_;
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
  return finish(ExtractPath(wave, target), wave.cost[static_cast<size_t>(target)]);
}

double PathLength(const std::vector<Eigen::Vector2d>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace coop_explore
