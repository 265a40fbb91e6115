#include "coop_explore/navigator/strategies/builtin_strategies.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace coop_explore {
namespace {

int FrontierOf(const StrategyInput& in, int flat_index) {
  auto it = std::upper_bound(in.frontiers.begin(), in.frontiers.end(), flat_index,
                             [](int index, const Frontier& f) { return index < f.first; });
  return static_cast<int>(it - in.frontiers.begin()) - 1;
}

StrategyDecision MakeTarget(const StrategyInput& in, int flat_index, std::string reason) {
  StrategyDecision d;
  d.kind = StrategyDecision::Kind::kTarget;
  d.frontier_index = FrontierOf(in, flat_index);
  d.target_cell = in.cellAt(flat_index);
  d.target = in.costmap->geometry.indexToWorld(d.target_cell);
  d.reason = std::move(reason);
  d.frontiers = in.frontiers;
  return d;
}

StrategyDecision MakeOther(const StrategyInput& in, StrategyDecision::Kind kind,
                           std::string reason) {
  StrategyDecision d;
  d.kind = kind;
  d.reason = std::move(reason);
  d.frontiers = in.frontiers;
  return d;
}

// The decisions every strategy makes the same way: no robot cell, no frontier. nullopt-like:
// returns true and sets *out when it applies.
bool TrivialDecision(const StrategyInput& in, StrategyDecision* out) {
  if (in.costmap == nullptr || in.robot_cell < 0) {
    *out = MakeOther(in, StrategyDecision::Kind::kFailed,
                     "no passable costmap cell near the robot pose");
    return true;
  }
  if (in.frontiers.empty()) {
    *out = MakeOther(in, StrategyDecision::Kind::kFinished,
                     in.blacklisted_cell_count > 0
                         ? "no reachable frontier left but " +
                               std::to_string(in.blacklisted_cell_count) +
                               " blacklisted frontier cells"
                         : "no reachable frontier left");
    return true;
  }
  return false;
}

// The flattened cell of least own travel cost among those `keep` accepts (ties: smaller grid
// index), or -1.
int NearestCell(const StrategyInput& in, const std::function<bool(int)>& keep) {
  int best = -1;
  for (int j = 0; j < in.frontier_cell_count; ++j) {
    if (!keep(j)) continue;
    if (best < 0 || in.own_cost[j] < in.own_cost[best] ||
        (in.own_cost[j] == in.own_cost[best] && in.cellAt(j) < in.cellAt(best)))
      best = j;
  }
  return best;
}

StrategyDecision DecideMultiWave(const StrategyInput& in, bool wait_in_lock) {
  StrategyDecision trivial;
  if (TrivialDecision(in, &trivial)) return trivial;
  const int own = NearestCell(in, [&](int j) { return in.multiwave_owner[j] == in.robot_id; });
  if (own >= 0) return MakeTarget(in, own, "nearest frontier of this robot's region");
  if (wait_in_lock)
    return MakeOther(in, StrategyDecision::Kind::kWait,
                     "lock: every frontier is closer to another robot");
  return MakeTarget(in, in.frontiers.front().first,
                    "lock: every frontier is closer to another robot; nearest frontier");
}

// Selection of the utility strategies: the greatest utility - weight * travel (ties: nearer,
// then flattened order), among the cells `candidates` flags (empty: all).
StrategyDecision DecideUtility(const StrategyInput& in, const std::vector<double>& utility,
                               double weight_per_m, const char* reason,
                               const std::vector<uint8_t>& candidates = {}) {
  int best = -1;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < in.frontier_cell_count; ++j) {
    if (!candidates.empty() && !candidates[static_cast<size_t>(j)]) continue;
    const double score = utility[j] - weight_per_m * in.costToMetres(in.own_cost[j]);
    if (best < 0 || score > best_score ||
        (score == best_score && in.own_cost[j] < in.own_cost[best])) {
      best = j;
      best_score = score;
    }
  }
  return MakeTarget(in, best, reason);
}

}  // namespace

StrategyDecision NearestFrontierStrategy::decide(const StrategyInput& in) {
  StrategyDecision trivial;
  if (TrivialDecision(in, &trivial)) return trivial;
  return MakeTarget(in, in.frontiers.front().first, "nearest frontier");
}

StrategyDecision MultiWaveStrategy::decide(const StrategyInput& in) {
  return DecideMultiWave(in, false);
}

StrategyDecision MultiWaveWaitStrategy::decide(const StrategyInput& in) {
  return DecideMultiWave(in, true);
}

std::vector<int> MinPosRanks(const StrategyInput& in) {
  if (!in.frontier_ranks.empty()) return in.frontier_ranks;
  std::vector<int> ranks(in.frontiers.size(), 0);
  for (size_t f = 0; f < in.frontiers.size(); ++f) {
    const Frontier& frontier = in.frontiers[f];
    const uint32_t own = frontier.travel_cost;
    for (size_t i = 0; i < in.team.size() && i < in.team_cost.size(); ++i) {
      uint32_t d = kUnreached;
      for (size_t k = 0; k < frontier.cells.size(); ++k)
        d = std::min(d, in.team_cost[i][static_cast<size_t>(frontier.first) + k]);
      if (d == kUnreached) continue;
      if (CloserThanThisRobot(d, in.team[i].robot_id, own, in.robot_id)) ++ranks[f];
    }
  }
  return ranks;
}

StrategyDecision MinPosStrategy::decide(const StrategyInput& in) {
  StrategyDecision trivial;
  if (TrivialDecision(in, &trivial)) return trivial;
  if (in.rank_zero_frontier >= 0 && in.team_cost.empty())  // the waves found it: no ranks needed
    return MakeTarget(in, in.frontiers[static_cast<size_t>(in.rank_zero_frontier)].first,
                      "frontier of lowest rank 0");
  const std::vector<int> ranks = MinPosRanks(in);
  size_t best = 0;
  for (size_t f = 1; f < in.frontiers.size(); ++f)
    if (ranks[f] < ranks[best] ||
        (ranks[f] == ranks[best] && in.frontiers[f].travel_cost < in.frontiers[best].travel_cost))
      best = f;
  return MakeTarget(in, in.frontiers[best].first,
                    "frontier of lowest rank " + std::to_string(ranks[best]));
}

std::vector<double> LocalUtilities(const StrategyInput& in, const StrategyOptions& options) {
  std::vector<double> utility(static_cast<size_t>(in.frontier_cell_count),
                              options.initial_utility);
  if (in.costmap == nullptr) return utility;
  const GridGeometry& g = in.costmap->geometry;
  for (int j = 0; j < in.frontier_cell_count; ++j) {
    const Eigen::Vector2d p = g.indexToWorld(in.cellAt(j));
    for (const TeamMemberState& member : in.team)
      if (member.has_target && (p - member.target).norm() < options.utility_radius_m)
        utility[j] -= options.utility_reduction;
  }
  return utility;
}

std::vector<double> GlobalUtilities(const StrategyInput& in, const StrategyOptions& options) {
  std::vector<double> utility(static_cast<size_t>(in.frontier_cell_count),
                              options.initial_utility);
  for (const std::vector<uint32_t>& from_target : in.target_cost)
    for (int j = 0; j < in.frontier_cell_count; ++j) {
      if (from_target[j] == kUnreached) continue;
      const double ratio = in.costToMetres(from_target[j]) / options.global_utility_scale_m;
      utility[j] -= options.utility_reduction / (1.0 + ratio * ratio);
    }
  return utility;
}

std::vector<uint8_t> GlobalUtilityCandidates(const StrategyInput& in,
                                             const StrategyOptions& options) {
  const size_t n = static_cast<size_t>(in.frontier_cell_count);
  std::vector<uint8_t> candidates(n, 1);
  if (in.costmap == nullptr || n == 0) return candidates;
  const GridGeometry& g = in.costmap->geometry;
  std::vector<double> most(n), least(n);
  double best_least = -std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < n; ++j) {
    const int cell = in.cellAt(static_cast<int>(j));
    most[j] = options.initial_utility -
              options.travel_cost_weight_per_m * in.costToMetres(in.own_cost[j]);
    least[j] = most[j];
    for (const int target : in.target_start_cells) {
      if (target < 0) continue;
      const uint32_t dx = static_cast<uint32_t>(std::abs(g.cellX(cell) - g.cellX(target)));
      const uint32_t dy = static_cast<uint32_t>(std::abs(g.cellY(cell) - g.cellY(target)));
      // The octile distance in cost units: no path between the two costs less.
      const uint32_t octile =
          kStraightStep * std::max(dx, dy) + (kDiagonalStep - kStraightStep) * std::min(dx, dy);
      const double ratio = in.costToMetres(octile) / options.global_utility_scale_m;
      least[j] -= options.utility_reduction / (1.0 + ratio * ratio);
    }
    best_least = std::max(best_least, least[j]);
  }
  // A margin for the rounding of the scores (they are sums of doubles).
  const double margin = 1e-9 * (1.0 + std::abs(best_least));
  for (size_t j = 0; j < n; ++j) candidates[j] = most[j] >= best_least - margin;
  return candidates;
}

StrategyNeeds GlobalUtilityStrategy::needs() const {
  StrategyNeeds needs;
  needs.target_waves = true;
  needs.until_decided = true;
  const StrategyOptions options = options_;
  needs.target_cells = [options](const StrategyInput& in) {
    return GlobalUtilityCandidates(in, options);
  };
  return needs;
}

StrategyDecision LocalUtilityStrategy::decide(const StrategyInput& in) {
  StrategyDecision trivial;
  if (TrivialDecision(in, &trivial)) return trivial;
  return DecideUtility(in, LocalUtilities(in, options_), options_.travel_cost_weight_per_m,
                       "greatest local utility minus travel cost");
}

StrategyDecision GlobalUtilityStrategy::decide(const StrategyInput& in) {
  StrategyDecision trivial;
  if (TrivialDecision(in, &trivial)) return trivial;
  return DecideUtility(in, GlobalUtilities(in, options_), options_.travel_cost_weight_per_m,
                       "greatest global utility minus travel cost", in.target_cost_cells);
}

const std::vector<std::string>& BuiltinStrategyNames() {
  static const std::vector<std::string> names = {"nearest_frontier", "multiwave",
                                                 "multiwave_wait",   "minpos",
                                                 "local_utility",    "global_utility"};
  return names;
}

std::unique_ptr<ExplorationStrategy> CreateStrategy(const std::string& name) {
  if (name == "nearest_frontier") return std::make_unique<NearestFrontierStrategy>();
  if (name == "multiwave") return std::make_unique<MultiWaveStrategy>();
  if (name == "multiwave_wait") return std::make_unique<MultiWaveWaitStrategy>();
  if (name == "minpos") return std::make_unique<MinPosStrategy>();
  if (name == "local_utility") return std::make_unique<LocalUtilityStrategy>();
  if (name == "global_utility") return std::make_unique<GlobalUtilityStrategy>();
  return nullptr;
}

}  // namespace coop_explore
