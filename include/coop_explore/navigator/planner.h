#ifndef COOP_EXPLORE_NAVIGATOR_PLANNER_H_
#define COOP_EXPLORE_NAVIGATOR_PLANNER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"
#include "coop_explore/common/wavefront.h"

namespace coop_explore {

struct PlannerOptions {
  // Blocked cells (lethal or unknown) within this distance of the robot's own position become
  // passable at `carved_penalty`: the robot's own cell is never blocked by its own footprint.
  // Other robots seen in the map are not permanent obstacles either (the operator avoids them):
  // Default: the Pioneer 3-AT's circumscribed radius, sqrt(0.313^2 + 0.2525^2) = 0.40 m, + margin.
  double robot_clearance_radius_m = 0.45;
  // Lethal cells this close to another robot are carved (its mapped body, 0.40 m, plus the
  // lethal radius around it, 0.40 m).
  double team_clearance_radius_m = 0.85;
  int carved_penalty = kMaxPenalty;
  // Passable cells this close to an avoided robot (plan()'s `avoided_robots`: those that will
  // not get out of the way) cost at least `teammate_penalty`: paths go around them where there
  // is room (a robot that plans through one has to turn next to it, which a robot packed among
  // others cannot do), yet still pass one in a door. Default: two circumscribed radii (0.40 m)
  // plus a margin; 300 quadruples a cell's step cost. 0: off.
  double teammate_penalty_radius_m = 1.0;
  int teammate_penalty = 300;
  // A goal that is blocked, unknown or unreachable moves to the nearest (Euclidean) reachable cell
  // within this distance; with none there, the goal is refused.
  double goal_search_radius_m = 1.0;

  std::vector<std::string> Validate() const;
};

// Why a plan failed. Mapped to action results / RobotState reasons by the node.
enum class PlanStatus {
  kOk,
  kInvalidGoal,      // NaN / inf in the start or goal
  kEmptyCostmap,     // no map received yet
  kStartOutsideMap,
  kGoalOutsideMap,
  kGoalBlocked,      // goal on a blocked or unknown cell and no reachable cell within the radius
  kUnreachable,      // goal passable but not connected to the start, nothing reachable near it
};
const char* ToString(PlanStatus status);

struct Plan {
  PlanStatus status = PlanStatus::kEmptyCostmap;
  std::string reason;                   // human-readable, empty if ok
  std::vector<Eigen::Vector2d> points;  // cell centres from the start cell to the goal cell (map frame)
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // the goal planned to (moved if it had to be)
  bool goal_moved = false;
  double length_m = 0.0;                // Euclidean length of `points`
  uint32_t cost = 0;                    // wavefront cost of the path (penalties included)

  bool ok() const { return status == PlanStatus::kOk; }
};

// Plans optimal paths on a Costmap with the common wavefront (8-connected, Euclidean steps
// weighted by the penalty, no corner cutting): one wave from the start towards the goal
// (WavefrontOptions::goal_cell, A* on the wave's buckets) gives a path of exactly the cost the
// full wave would give, settling fewer cells where the way is direct; the path follows the costs
// back (Wavefront::pathTo: the smallest-index rule, so a plan is a function of its inputs). When
// the goal is blocked or not reached, the same wave has settled every reachable cell, and the
// goal moves to the nearest of them within goal_search_radius_m (or is refused).
// Keeps scratch buffers between calls (no other state): not thread-safe.
class Planner {
 public:
  explicit Planner(const PlannerOptions& options);

  // `other_robots`: positions of other robots in the map frame (may be empty), carved out;
  // `avoided_robots`: those of them the path goes around where there is room.
  Plan plan(const Costmap& costmap, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
            const std::vector<Eigen::Vector2d>& other_robots = {},
            const std::vector<Eigen::Vector2d>& avoided_robots = {});

  // The penalty the planner searches: the costmap's with the robot carvings and the avoided
  // robots' penalties applied.
  std::vector<uint16_t> carvedPenalty(const Costmap& costmap, const Eigen::Vector2d& start,
                                      const std::vector<Eigen::Vector2d>& other_robots,
                                      const std::vector<Eigen::Vector2d>& avoided_robots = {}) const;

  const PlannerOptions& options() const { return options_; }

 private:
  const PlannerOptions options_;
  // The search: the wave towards the goal (A*), which where the goal is blocked or not reached
  // leaves every reachable cell's cost, for the nearest one to the goal.
  Wavefront wavefront_;
  WavefrontResult wave_;
};

// Euclidean length of a polyline.
double PathLength(const std::vector<Eigen::Vector2d>& points);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_PLANNER_H_
