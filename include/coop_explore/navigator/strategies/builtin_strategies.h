#ifndef COOP_EXPLORE_NAVIGATOR_STRATEGIES_BUILTIN_STRATEGIES_H_
#define COOP_EXPLORE_NAVIGATOR_STRATEGIES_BUILTIN_STRATEGIES_H_

#include <string>

#include "coop_explore/navigator/strategies/strategy.h"

// The six strategies of Kasperski et al. 2013, section IV. Each is stateless between decisions.
// With no frontier in the input every one returns kFinished; with no robot cell, kFailed.
namespace coop_explore {

// Common base: holds the options.
class BuiltinStrategy : public ExplorationStrategy {
 public:
  void configure(const StrategyOptions& options) override { options_ = options; }

 protected:
  StrategyOptions options_;
};

// IV.A: the frontier cell nearest by travel distance (the first frontier's closest cell).
class NearestFrontierStrategy : public BuiltinStrategy {
 public:
  StrategyNeeds needs() const override {
    StrategyNeeds needs;
    needs.all_frontier_costs = false;  // the first frontier is the answer
    return needs;
  }
  StrategyDecision decide(const StrategyInput& input) override;
  std::string name() const override { return "nearest_frontier"; }
};

// IV.B: waves from every robot at once; the nearest frontier cell of this robot's region. In the
// lock (no frontier cell in the region, Figure 2) it falls back to the nearest frontier.
class MultiWaveStrategy : public BuiltinStrategy {
 public:
  StrategyNeeds needs() const override { return {true, false, false, true}; }
  StrategyDecision decide(const StrategyInput& input) override;
  std::string name() const override { return "multiwave"; }
};

// IV.B, "+Wait": as MultiWave, but in the lock the robot waits (kWait) until a frontier cell
// falls into its region.
class MultiWaveWaitStrategy : public BuiltinStrategy {
 public:
  StrategyNeeds needs() const override { return {true, false, false, true}; }
  StrategyDecision decide(const StrategyInput& input) override;
  std::string name() const override { return "multiwave_wait"; }
};

// IV.C, MinPos (Bautin & Simonin 2012): a robot's distance to a frontier is its travel cost to
// the frontier's nearest cell; its rank there is the number of team members closer to it (equal
// cost: the smaller robot id counts as closer). It goes to the frontier of lowest rank, ties by
// its own travel cost, then frontier order.
class MinPosStrategy : public BuiltinStrategy {
 public:
  // until_decided: the ranks are computed only when no frontier has rank 0.
  StrategyNeeds needs() const override { return {false, true, false, true}; }
  StrategyDecision decide(const StrategyInput& input) override;
  std::string name() const override { return "minpos"; }
};

// IV.D, local: utility(c) = initial_utility - utility_reduction * #{team targets t :
// |c - t| < utility_radius_m}; the frontier cell of greatest
// utility(c) - travel_cost_weight_per_m * travel_m(c) (ties: nearer, then flattened order).
class LocalUtilityStrategy : public BuiltinStrategy {
 public:
  StrategyNeeds needs() const override { return {}; }
  StrategyDecision decide(const StrategyInput& input) override;
  std::string name() const override { return "local_utility"; }
};

// IV.D, global: utility(c) = initial_utility - sum over team targets t of
// utility_reduction / (1 + (d_t(c) / global_utility_scale_m)^2), d_t = travel distance from t
// (a wave from each shared target; unreached: no reduction); same selection as local.
// The target waves run only until they have the cells that can still be the choice
// (GlobalUtilityCandidates).
class GlobalUtilityStrategy : public BuiltinStrategy {
 public:
  StrategyNeeds needs() const override;
  StrategyDecision decide(const StrategyInput& input) override;
  std::string name() const override { return "global_utility"; }
};

// The ranks MinPos uses, exposed for tests: rank[f] for every frontier f of the input,
// frontier_ranks if it is set, else from team_cost (all 0 where both are empty: see
// StrategyInput::rank_zero_frontier).
std::vector<int> MinPosRanks(const StrategyInput& input);
// The utilities the utility strategies use (before travel cost), one per flattened frontier cell.
std::vector<double> LocalUtilities(const StrategyInput& input, const StrategyOptions& options);
std::vector<double> GlobalUtilities(const StrategyInput& input, const StrategyOptions& options);
// The flattened frontier cells global_utility's choice can be among, from the own travel costs and
// the target wave's start cells alone: a cell scores at most initial_utility - weight * travel (no
// reduction) and at least that less the reductions at the octile distance from each target
// cell (no travel cost is less); a cell whose most is below the greatest least is not the choice.
std::vector<uint8_t> GlobalUtilityCandidates(const StrategyInput& input,
                                             const StrategyOptions& options);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_STRATEGIES_BUILTIN_STRATEGIES_H_
