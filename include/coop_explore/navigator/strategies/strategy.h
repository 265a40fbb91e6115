#ifndef COOP_EXPLORE_NAVIGATOR_STRATEGIES_STRATEGY_H_
#define COOP_EXPLORE_NAVIGATOR_STRATEGIES_STRATEGY_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"
#include "coop_explore/common/pose2d.h"
#include "coop_explore/navigator/strategies/frontier_search.h"

namespace coop_explore {

// The status values of coop_explore/RobotState (the navigator's conversions static_assert them).
namespace robot_status {
constexpr uint8_t kIdle = 0;
constexpr uint8_t kNavigating = 1;
constexpr uint8_t kExploring = 2;
constexpr uint8_t kWaiting = 3;
constexpr uint8_t kFinished = 4;
constexpr uint8_t kFailed = 5;
}  // namespace robot_status

// Whether a team member whose travel cost to a frontier cell (or frontier) is `theirs` is closer
// to it than this robot at `mine`: cheaper, or as cheap with the smaller robot id. The one rule
// of MultiWave's owners and MinPos's ranks.
inline bool CloserThanThisRobot(uint32_t theirs, int their_id, uint32_t mine, int my_id) {
  return theirs < mine || (theirs == mine && their_id < my_id);
}

// StrategyInput::multiwave_owner of a cell some team member owns, when the waves were asked to
// decide only (StrategyNeeds::until_decided).
constexpr int32_t kAnotherRobot = -2;

// Another robot, as its last RobotState said (pose and target in the map frame).
struct TeamMemberState {
  int robot_id = -1;
  Pose2D pose;
  bool has_target = false;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  double stamp_s = 0.0;
  uint8_t status = robot_status::kIdle;
  bool yielding = false;             // RobotState::yielding
  bool waives_right_of_way = false;  // RobotState::waives_right_of_way
};

struct StrategyInput;

// What a strategy needs precomputed beyond the own wave and the frontiers (BuildStrategyInput
// computes only what is asked for, so nearest_frontier costs one wave).
struct StrategyNeeds {
  bool multiwave = false;     // one wave, one labelled source per robot (MultiWave)
  bool team_waves = false;    // one wave per team member (MinPos)
  bool target_waves = false;  // one wave per shared target (global utility)
  // The MultiWave may stop as soon as MultiWave's rule has its answer (branch and bound: the
  // full wave would make the same decision): once the nearest frontier cell (least own cost,
  // then smaller grid index) that this robot owns is known; cells of greater own cost may then
  // read this robot as owner, and cells of another robot read kAnotherRobot (the wave tracks no
  // owners). Off (the default, e.g. for plugins): multiwave_owner is complete.
  // With team_waves (MinPos): one wave from all team members together first looks for a
  // frontier none of them is at least as close to as this robot (rank 0, MinPos's answer when
  // there is one: the first such in `frontiers`); the ranks (StrategyInput::frontier_ranks,
  // team_cost left empty) are computed only if there is none (see
  // StrategyInput::rank_zero_frontier).
  bool until_decided = false;
  // The own travel cost of every frontier cell. Off (nearest frontier): the own wave stops at
  // the first frontier, whose closest cell and travel_cost are exact. Every frontier is still
  // listed with all its cells, but cells beyond the wave read kUnreached in own_cost and come
  // last in their frontier (by index), and frontiers beyond it come last, with travel_cost
  // kUnreached (by their smallest cell index).
  bool all_frontier_costs = true;
  // With target_waves and until_decided: the flattened frontier cells the strategy needs target
  // costs at (one flag per cell), asked of the input built so far (everything but target_cost,
  // with target_start_cells); the target waves then run only until those cells are settled, as
  // A* towards their bounding box. Unset (or until_decided off): every cell.
  std::function<std::vector<uint8_t>(const StrategyInput&)> target_cells = nullptr;
};

// Everything a decision may read, built once per decision by BuildStrategyInput and passed
// const. Strategies run no search of their own. All per-cell arrays below are indexed by the
// flattened frontier cells: frontier f's k-th cell is entry f.first + k.
struct StrategyInput {
  const Costmap* costmap = nullptr;  // not owned; outlives the decision
  int robot_id = 0;
  Pose2D pose;
  std::vector<TeamMemberState> team;  // fresh states of the other robots that take part
  double now_s = 0.0;

  int robot_cell = -1;  // passable cell the own wave started from (-1: none near the pose)
  std::vector<Frontier> frontiers;  // reachable, not blacklisted, by increasing travel cost
  int frontier_cell_count = 0;      // total cells over all frontiers
  // How many frontier cells the blacklist removed (so "finished" can tell them apart).
  int blacklisted_cell_count = 0;
  // Only computed when no frontier is reachable: frontier cells of the costmap the own wave did
  // not reach (e.g. the robot is boxed in by teammates its map shows as obstacles).
  int unreachable_frontier_cell_count = 0;

  std::vector<uint32_t> own_cost;  // this robot's travel cost to each frontier cell
  // needs.multiwave: robot id whose wave settles each frontier cell in the MultiWave (sources:
  // this robot and every team member, by robot id), -1 if none. With needs.until_decided only
  // this robot's cells are told apart: the others read kAnotherRobot.
  std::vector<int32_t> multiwave_owner;
  // needs.team_waves: team_cost[i][j] = travel cost of team[i] to frontier cell j, exact where it
  // is <= the travel_cost of j's frontier (own cost of the frontier's closest cell), else exact
  // or kUnreached (its wave stops there: enough to rank robots, a member farther from a frontier
  // than this robot does not count), and kUnreached where its wave does not get (e.g. no
  // passable cell near its pose).
  std::vector<std::vector<uint32_t>> team_cost;
  // needs.team_waves with needs.until_decided: the first frontier (index into `frontiers`) that
  // no team member is at least as close to as this robot (MinPos's rule: equal cost counts for
  // the smaller robot id), and team_cost is then left empty; -1 if every frontier has a member
  // that close or the ranks were computed at once (frontier_ranks then holds them; see
  // StrategyWorkspace::team_was_closer_everywhere), or it was not asked for.
  int rank_zero_frontier = -1;
  // needs.team_waves with needs.until_decided, when no frontier has rank 0: MinPos's rank of every
  // frontier (the number of members closer to it than this robot; team_cost is left empty).
  // A member that is closer than this robot to a cell of this robot's least-cost path to a
  // frontier is closer to the frontier (it can go on along the path): a small wave from it finds
  // such cells when the team stands together, and only for the other frontiers does it need a
  // wave out to their travel costs.
  std::vector<int> frontier_ranks;
  // How many member waves out to the frontiers' travel costs the team costs or ranks took (for
  // tests and benchmarks).
  int full_team_waves = 0;
  // needs.target_waves: target_cost[i][j] = travel cost from team[i]'s target to frontier cell j
  // (all kUnreached if team[i] has no target or it is not near a passable cell).
  std::vector<std::vector<uint32_t>> target_cost;
  // needs.target_waves: the cell team[i]'s target wave starts from (its target snapped to a
  // passable cell; -1: no target, or no passable cell near it).
  std::vector<int> target_start_cells;
  // needs.target_cells (with until_decided): the cells target_cost holds (1; the others read
  // kUnreached), as needs.target_cells returned them; empty: every cell.
  std::vector<uint8_t> target_cost_cells;
  double resolution_m = 0.05;  // to turn costs into metres: cost / kStraightStep * resolution_m

  double costToMetres(uint32_t cost) const {
    return static_cast<double>(cost) / kStraightStep * resolution_m;
  }
  // The frontier cell at a flattened index.
  int cellAt(int flat_index) const;
};

struct StrategyDecision {
  enum class Kind { kTarget, kWait, kFinished, kFailed };
  Kind kind = Kind::kFailed;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // centre of target_cell (kTarget only)
  int target_cell = -1;
  int frontier_index = -1;  // into `frontiers` (kTarget only)
  std::string reason;       // why: e.g. "lock: every frontier is closer to another robot"
  std::vector<Frontier> frontiers;  // the frontiers the decision was made on (for display)
};

// Parameters of the built-in strategies (one struct: pluginlib strategies are configured by
// one configure() call). Defaults: utility values of Burgard et al. 2005 normalised to 1.
struct StrategyOptions {
  // local_utility / global_utility: every frontier cell starts with this utility.
  double initial_utility = 1.0;
  // local_utility: cells closer than this (straight line) to another robot's target lose
  // utility_reduction.
  double utility_radius_m = 5.0;
  double utility_reduction = 1.0;
  // global_utility: a target reduces a cell at travel distance d by
  // utility_reduction / (1 + (d / global_utility_scale_m)^2), summed over all shared targets.
  double global_utility_scale_m = 5.0;
  // Both: score = utility - travel_cost_weight_per_m * travel distance (m).
  double travel_cost_weight_per_m = 0.05;

  std::vector<std::string> Validate() const;
};

// The pluginlib base class (default-constructible; configure() is called once, right after
// construction, before any decide()). Implementations keep no state between decisions unless
// documented; decide() must not depend on anything but its input and the options.
class ExplorationStrategy {
 public:
  virtual ~ExplorationStrategy() = default;
  // Stores the options. Precondition: options.Validate() is empty (the node checks at start-up).
  virtual void configure(const StrategyOptions& options) = 0;
  // What BuildStrategyInput must precompute for decide().
  virtual StrategyNeeds needs() const = 0;
  // kTarget (a frontier cell), kWait, kFinished (no frontier left) or kFailed (with a reason).
  virtual StrategyDecision decide(const StrategyInput& input) = 0;
  // The name CreateStrategy knows it by (e.g. "minpos").
  virtual std::string name() const = 0;
};

// The built-in strategies by name: nearest_frontier, multiwave, multiwave_wait, minpos,
// local_utility, global_utility. nullptr for any other name. The result is not configured yet.
std::unique_ptr<ExplorationStrategy> CreateStrategy(const std::string& name);
const std::vector<std::string>& BuiltinStrategyNames();

// Builds the input of one decision: snaps the pose to a passable cell (within snap_radius_m),
// runs the own wave, finds the frontiers, removes frontier cells within blacklist radius of a
// blacklisted point, and runs exactly the waves `needs` asks for. `team` must already be
// filtered (fresh, other robots only: see FilterTeamStates in exploration_loop.h).
struct BlacklistedPoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double radius_m = 0.5;
};
struct StrategyInputOptions {
  FrontierSearchOptions frontier_search;
  // A robot (or target) on a blocked cell (inside the inflation) starts its wave from the nearest
  // passable cell within this radius; none: the robot has no wave.
  double snap_radius_m = 0.6;
};
// Scratch buffers BuildStrategyInput reuses from one decision to the next (waves over a
// 1.6M-cell map need not reallocate their arrays every time). Holds no result: any workspace, or
// none, gives the same decisions, and the same input but for which of MinPos's two forms
// (rank_zero_frontier or frontier_ranks) it takes. One per exploration loop; not thread-safe.
struct StrategyWorkspace {
  Wavefront wavefront;
  std::vector<uint8_t> reachable;  // the cells the own wave can reach (Wavefront::markReachable)
  WavefrontResult own;    // the robot's own wave
  WavefrontResult other;  // the multiwave, team and target waves, one after the other
  // A hint on the order of MinPos's waves: the last input built here had a team member closer
  // than this robot to every frontier (no rank 0). Such a lock lasts (a team starting side by
  // side), so the next input computes the ranks at once, without first the team's wave that
  // looks for a frontier of rank 0 (which would then cost one wave more than the ranks alone).
  bool team_was_closer_everywhere = false;
};
// The waves stop as soon as they have what the input needs: the own wave once it has settled
// every frontier cell (the reachable cells are found first, by Wavefront::markReachable), or
// without all_frontier_costs once it has settled the first frontier's closest cell; the
// target waves once they have settled every frontier cell (one wave per distinct target cell);
// the team waves (MinPos) also at each frontier's travel_cost, and with until_decided one wave of
// all members (costs only) at the first frontier of rank 0; the MultiWave runs from the
// teammates only (the own costs are the own wave's) and stops at each frontier cell's own cost.
StrategyInput BuildStrategyInput(const Costmap& costmap, int robot_id, const Pose2D& pose,
                                 const std::vector<TeamMemberState>& team, double now_s,
                                 const StrategyNeeds& needs, const StrategyInputOptions& options,
                                 const std::vector<BlacklistedPoint>& blacklist = {},
                                 StrategyWorkspace* workspace = nullptr);

// The nearest passable cell to `point` within radius_m (inclusive; straight line to the cell
// centre; ties: smaller index), or -1. A passable cell holding the point is returned as is.
int SnapToPassable(const Costmap& costmap, const Eigen::Vector2d& point, double radius_m);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_STRATEGIES_STRATEGY_H_
