// BuildStrategyInput stops its waves early (the own and target waves once every frontier cell is
// settled; team waves also beyond each frontier's travel cost; the MultiWave runs from the
// teammates only, up to each frontier cell's own cost) and reuses one workspace.
// Here the same inputs are rebuilt from full, fresh ComputeWavefront runs: the arrays agree where
// the contract says so, and every strategy decides exactly the same.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "coop_explore/navigator/strategies/builtin_strategies.h"
#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::Member;

std::vector<uint32_t> FullCostsAt(const StrategyInput& in, const std::vector<WavefrontSource>& s) {
  const WavefrontResult w = ComputeWavefront(in.costmap->geometry, in.costmap->penalty, s);
  std::vector<uint32_t> out;
  for (int j = 0; j < in.frontier_cell_count; ++j) out.push_back(w.cost[in.cellAt(j)]);
  return out;
}

// The input with every wave run in full (what BuildStrategyInput computed before early stops).
StrategyInput WithFullWaves(StrategyInput in, const StrategyNeeds& needs,
                            const StrategyInputOptions& options) {
  const Costmap& c = *in.costmap;
  std::vector<int> team_cells;
  for (const TeamMemberState& m : in.team)
    team_cells.push_back(SnapToPassable(c, m.pose.translation(), options.snap_radius_m));
  if (needs.multiwave) {
    std::vector<std::pair<int, int>> robots = {{in.robot_id, in.robot_cell}};
    for (size_t i = 0; i < in.team.size(); ++i)
      if (team_cells[i] >= 0) robots.emplace_back(in.team[i].robot_id, team_cells[i]);
    std::sort(robots.begin(), robots.end());
    std::vector<WavefrontSource> sources;
    for (const auto& [id, cell] : robots) sources.push_back({cell, id, 0});
    const WavefrontResult w = ComputeWavefront(c.geometry, c.penalty, sources);
    in.multiwave_owner.clear();
    for (int j = 0; j < in.frontier_cell_count; ++j) in.multiwave_owner.push_back(w.label[in.cellAt(j)]);
  }
  const std::vector<uint32_t> unreached(static_cast<size_t>(in.frontier_cell_count), kUnreached);
  if (needs.team_waves) {
    in.team_cost.clear();
    for (size_t i = 0; i < in.team.size(); ++i)
      in.team_cost.push_back(team_cells[i] < 0 ? unreached
                                               : FullCostsAt(in, {{team_cells[i], 0, 0}}));
  }
  if (needs.target_waves) {
    in.target_cost.clear();
    for (const TeamMemberState& m : in.team) {
      const int cell = m.has_target ? SnapToPassable(c, m.target, options.snap_radius_m) : -1;
      in.target_cost.push_back(cell < 0 ? unreached : FullCostsAt(in, {{cell, 0, 0}}));
    }
  }
  return in;
}

// Trial `trial`'s random costmap (sizes and densities vary with it) with penalties of a few
// levels, so equal travel costs (ties between robots) stay common; *free_cells: its passable
// cells, shuffled.
Costmap TrialCostmap(int trial, std::mt19937* rng, std::vector<int>* free_cells) {
  Costmap c = testing::RandomCostmap(15 + trial % 20, 12 + trial % 13,
                                     0.55 + 0.4 * (trial % 5) / 4.0, rng);
  for (uint16_t& p : c.penalty)
    if (p != kBlocked) p = static_cast<uint16_t>((*rng)() % 4 == 0 ? 100 * ((*rng)() % 3) : 0);
  free_cells->clear();
  for (int i = 0; i < c.geometry.size(); ++i)
    if (c.penalty[i] != kBlocked) free_cells->push_back(i);
  std::shuffle(free_cells->begin(), free_cells->end(), *rng);
  return c;
}

// Team members 1..`size` on free_cells[1..size], each with a target on free_cells[r + 4] but
// member 3 (none); members 2 and 4 share a target cell in every other trial (one target wave
// for both).
std::vector<TeamMemberState> TrialTeam(const Costmap& c, const std::vector<int>& free_cells, int trial,
                                       int size) {
  std::vector<TeamMemberState> team;
  for (int r = 1; r <= size; ++r) {
    const Eigen::Vector2d p = c.geometry.indexToWorld(free_cells[r]);
    TeamMemberState m = Member(r, {p.x(), p.y(), 0.0});
    m.has_target = r != 3;
    m.target = c.geometry.indexToWorld(free_cells[r == 4 && trial % 2 == 0 ? 6 : r + 4]);
    team.push_back(m);
  }
  return team;
}

// Every named strategy decides the same on both inputs; returns how many were compared.
int ExpectSameDecisions(const StrategyInput& early, const StrategyInput& full,
                        const std::vector<std::string>& names, const std::string& what) {
  for (const std::string& name : names) {
    const auto strategy = testing::Configured(name);
    const StrategyDecision a = strategy->decide(early), b = strategy->decide(full);
    EXPECT_EQ(a.kind, b.kind) << what << " " << name;
    EXPECT_EQ(a.target_cell, b.target_cell) << what << " " << name;
    EXPECT_EQ(a.reason, b.reason) << what << " " << name;
  }
  return static_cast<int>(names.size());
}

TEST(EarlyStop, DecisionsAreThoseOfTheFullWaves) {
  std::mt19937 rng(21);
  const StrategyInputOptions options = testing::TestInputOptions();
  StrategyWorkspace workspace;  // reused across maps of different sizes, as the loop does
  int compared = 0, stopped_early = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<int> free_cells;
    const Costmap c = TrialCostmap(trial, &rng, &free_cells);
    if (free_cells.size() < 10) continue;
    const std::vector<TeamMemberState> team = TrialTeam(c, free_cells, trial, 4);
    const Eigen::Vector2d own = c.geometry.indexToWorld(free_cells[0]);
    const Pose2D pose{own.x(), own.y(), 0.0};
    const StrategyNeeds all{true, true, true};
    const StrategyInput early =
        BuildStrategyInput(c, 2, pose, team, 0.0, all, options, {}, &workspace);
    if (early.frontiers.empty()) continue;
    const StrategyInput full = WithFullWaves(early, all, options);
    const std::string what = "trial " + std::to_string(trial);
    EXPECT_EQ(early.multiwave_owner, full.multiwave_owner) << what;
    EXPECT_EQ(early.target_cost, full.target_cost) << what;
    // Team costs: exact up to the travel cost of the cell's frontier, beyond exact or unreached.
    std::vector<uint32_t> bound;
    for (const Frontier& f : early.frontiers) bound.insert(bound.end(), f.cells.size(), f.travel_cost);
    ASSERT_EQ(early.team_cost.size(), full.team_cost.size());
    for (size_t i = 0; i < full.team_cost.size(); ++i)
      for (int j = 0; j < early.frontier_cell_count; ++j) {
        const uint32_t e = early.team_cost[i][j], f = full.team_cost[i][j];
        if (f <= bound[static_cast<size_t>(j)]) {
          EXPECT_EQ(e, f) << what;
        } else {
          EXPECT_TRUE(e == f || e == kUnreached) << what;
          stopped_early += e == kUnreached;
        }
      }
    EXPECT_EQ(MinPosRanks(early), MinPosRanks(full)) << what;
    // The same input without a workspace is the same.
    const StrategyInput fresh = BuildStrategyInput(c, 2, pose, team, 0.0, all, options);
    EXPECT_EQ(fresh.own_cost, early.own_cost) << what;
    EXPECT_EQ(fresh.multiwave_owner, early.multiwave_owner) << what;
    EXPECT_EQ(fresh.team_cost, early.team_cost) << what;
    EXPECT_EQ(fresh.target_cost, early.target_cost) << what;
    compared += ExpectSameDecisions(early, full, BuiltinStrategyNames(), what);
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(stopped_early, 0);  // the bounds did cut some team waves short
}

// With needs.until_decided the MultiWave also stops once MultiWave's answer is certain: the
// decisions are those of the full waves, and the arrays hold what StrategyNeeds::until_decided
// promises.
TEST(EarlyStop, DecisionsUntilDecidedAreThoseOfTheFullWaves) {
  std::mt19937 rng(22);
  const StrategyInputOptions options = testing::TestInputOptions();
  StrategyWorkspace workspace;
  int compared = 0, owners_cut = 0, locks = 0, rank_zero = 0, ranked = 0, ranked_after_hint = 0,
      waves_left_out = 0;
  bool hint_before = false;
  for (int trial = 0; trial < 120; ++trial) {
    std::vector<int> free_cells;
    const Costmap c = TrialCostmap(trial, &rng, &free_cells);
    if (free_cells.size() < 10) continue;
    std::vector<int> member_cells(free_cells.begin() + 1, free_cells.begin() + 5);
    const int x = c.geometry.cellX(free_cells[0]), y = c.geometry.cellY(free_cells[0]);
    const bool boxed_in = trial % 3 == 0 && x > 0 && y > 0 && x + 1 < c.geometry.width &&
                          y + 1 < c.geometry.height;
    if (boxed_in)  // members on the 4 axis neighbours are closer to every other cell: a lock
      member_cells = {c.geometry.index(x + 1, y), c.geometry.index(x - 1, y),
                      c.geometry.index(x, y + 1), c.geometry.index(x, y - 1)};
    std::vector<TeamMemberState> team;
    for (int r = 0; r < (boxed_in ? 4 : 1 + trial % 4); ++r) {  // ids around the own id 2
      const Eigen::Vector2d p = c.geometry.indexToWorld(member_cells[r]);
      team.push_back(Member(r < 2 ? r : r + 1, {p.x(), p.y(), 0.0}));
    }
    const Eigen::Vector2d own = c.geometry.indexToWorld(free_cells[0]);
    const Pose2D pose{own.x(), own.y(), 0.0};
    const StrategyInput full =
        BuildStrategyInput(c, 2, pose, team, 0.0, {true, true, false, false}, options);
    const StrategyInput early =
        BuildStrategyInput(c, 2, pose, team, 0.0, {true, true, false, true}, options, {}, &workspace);
    if (full.frontiers.empty()) continue;
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_EQ(early.frontier_cell_count, full.frontier_cell_count) << what;
    compared += ExpectSameDecisions(early, full, {"multiwave", "multiwave_wait", "minpos"}, what);
    // Owners: exact up to the own cost of the chosen cell; beyond, the true owner or this robot.
    const auto mine = [&](const StrategyInput& in, int j) { return in.multiwave_owner[j] == 2; };
    int chosen = -1;
    for (int j = 0; j < full.frontier_cell_count; ++j)
      if (mine(full, j) && (chosen < 0 || full.own_cost[j] < full.own_cost[chosen] ||
                            (full.own_cost[j] == full.own_cost[chosen] &&
                             full.cellAt(j) < full.cellAt(chosen))))
        chosen = j;
    locks += chosen < 0;
    // Owners: this robot's cells exact up to the own cost of the chosen cell, the others read
    // kAnotherRobot; beyond, also this robot where the wave stopped before them.
    for (int j = 0; j < full.frontier_cell_count; ++j) {
      const int32_t expected = mine(full, j) ? 2 : kAnotherRobot;
      if (chosen < 0 || full.own_cost[j] <= full.own_cost[chosen]) {
        EXPECT_EQ(early.multiwave_owner[j], expected) << what << " cell " << j;
      } else {
        EXPECT_TRUE(early.multiwave_owner[j] == expected || mine(early, j)) << what;
        owners_cut += early.multiwave_owner[j] != expected;
      }
    }
    // MinPos: one wave of the whole team finds the first frontier of rank 0; the ranks are
    // computed (exactly) when there is none, or at once after a workspace's lock (the hint
    // carries over from trial to trial here).
    const std::vector<int> ranks = MinPosRanks(full);
    const auto zero = std::find(ranks.begin(), ranks.end(), 0);
    const bool hinted = hint_before;
    hint_before = workspace.team_was_closer_everywhere;
    EXPECT_EQ(hint_before, zero == ranks.end()) << what;
    // The ranks come without team_cost: from member waves that stop a little beyond this robot
    // where they find a cell of its path to a frontier that the member is closer to, and from
    // waves out to the travel costs for the other frontiers.
    EXPECT_TRUE(early.team_cost.empty()) << what;
    if (early.rank_zero_frontier >= 0) {
      ASSERT_NE(zero, ranks.end()) << what;
      EXPECT_EQ(early.rank_zero_frontier, zero - ranks.begin()) << what;
      EXPECT_TRUE(early.frontier_ranks.empty()) << what;
      EXPECT_FALSE(hinted) << what;
      ++rank_zero;
    } else {
      EXPECT_EQ(early.frontier_ranks, ranks) << what;
      EXPECT_TRUE(hinted || zero == ranks.end()) << what;
      ranked += zero == ranks.end();
      ranked_after_hint += hinted && zero != ranks.end();
      waves_left_out += static_cast<int>(team.size()) - early.full_team_waves;
    }
  }
  EXPECT_GT(waves_left_out, 0);  // the near waves alone ranked some members
  EXPECT_GT(compared, 200);
  // Both cases came up: the stop cut waves short, and locks occurred.
  EXPECT_GT(owners_cut, 0);
  EXPECT_GT(locks, 0);
  EXPECT_GT(rank_zero, 0);  // MinPos skipped the ranks, needed them, and computed them at once
  EXPECT_GT(ranked, 0);     // after a lock
  EXPECT_GT(ranked_after_hint, 0);
}

// Global utility's target waves run only to the cells that can still be its choice
// (GlobalUtilityCandidates, A* towards them): the decision is that of the full waves, with the
// default options and with options that make the travel weigh more (more cells ruled out on
// these small maps), the target costs at the candidates are exact, and the others read kUnreached.
TEST(EarlyStop, GlobalUtilityNeedsTheTargetWavesOnlyAtItsCandidates) {
  std::mt19937 rng(24);
  const StrategyInputOptions options = testing::TestInputOptions();
  StrategyWorkspace workspace;
  StrategyOptions steep;  // 2 per metre of travel against targets' reductions over 0.3 m
  steep.travel_cost_weight_per_m = 2.0;
  steep.global_utility_scale_m = 0.3;
  int compared = 0, ruled_out = 0, kept = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::vector<int> free_cells;
    const Costmap c = TrialCostmap(trial, &rng, &free_cells);
    if (free_cells.size() < 10) continue;
    const std::vector<TeamMemberState> team = TrialTeam(c, free_cells, trial, 1 + trial % 4);
    const Eigen::Vector2d own = c.geometry.indexToWorld(free_cells[0]);
    const Pose2D pose{own.x(), own.y(), 0.0};
    for (const StrategyOptions& o : {StrategyOptions(), steep}) {
      const auto strategy = testing::Configured("global_utility", o);
      StrategyNeeds full_needs = strategy->needs();
      full_needs.until_decided = false;
      const StrategyInput early =
          BuildStrategyInput(c, 0, pose, team, 0.0, strategy->needs(), options, {}, &workspace);
      const StrategyInput full = BuildStrategyInput(c, 0, pose, team, 0.0, full_needs, options);
      if (full.frontiers.empty()) continue;
      const std::string what = "trial " + std::to_string(trial);
      ASSERT_TRUE(full.target_cost_cells.empty()) << what;
      ASSERT_EQ(early.target_cost_cells.size(), static_cast<size_t>(early.frontier_cell_count))
          << what;
      ASSERT_EQ(early.target_cost.size(), full.target_cost.size()) << what;
      for (size_t i = 0; i < full.target_cost.size(); ++i)
        for (int j = 0; j < full.frontier_cell_count; ++j)
          EXPECT_EQ(early.target_cost[i][j],
                    early.target_cost_cells[j] ? full.target_cost[i][j] : kUnreached)
              << what << " target " << i << " cell " << j;
      const StrategyDecision a = strategy->decide(early), b = strategy->decide(full);
      EXPECT_EQ(a.kind, b.kind) << what;
      EXPECT_EQ(a.target_cell, b.target_cell) << what;
      EXPECT_EQ(a.reason, b.reason) << what;
      ++compared;
      for (const uint8_t flag : early.target_cost_cells) (flag ? kept : ruled_out) += 1;
    }
  }
  EXPECT_GT(compared, 150);
  EXPECT_GT(ruled_out, kept / 10);  // the bound does rule cells out
}

// Without all_frontier_costs (nearest frontier) the own wave grows only until it holds a
// frontier: on long corridors with openings into the unknown far apart, specks below the
// minimum size and blacklisted openings near the robot (so that the wave must grow, some of
// them several times), the first frontier and the decision are those of the full wave, and so
// is the frontier list but for the costs beyond the first.
TEST(EarlyStop, TheNearestFrontierNeedsTheWaveOnlyUpToIt) {
  std::mt19937 rng(23);
  StrategyWorkspace workspace;
  const auto nearest = testing::Configured("nearest_frontier");
  StrategyNeeds near_only = nearest->needs();
  ASSERT_FALSE(near_only.all_frontier_costs);
  const StrategyNeeds all;
  int compared = 0, grown = 0, cut = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int width = 150 + 23 * trial;
    std::vector<std::string> rows(7, std::string(static_cast<size_t>(width), '.'));
    for (auto& row : rows) row.front() = row.back() = '#';
    rows.front() = rows.back() = std::string(static_cast<size_t>(width), '#');
    std::uniform_int_distribution<int> x_of(1, width - 2);
    for (int k = 0; k < 2 + trial % 4; ++k) {  // openings 1 to 3 cells wide into the unknown
      const int x = x_of(rng), len = 1 + k % 3;
      for (int i = x; i < std::min(x + len, width - 1); ++i) rows[k % 2 == 0 ? 0 : 6][static_cast<size_t>(i)] = '?';
    }
    for (int k = 0; k < 30; ++k) rows[1 + k % 5][static_cast<size_t>(x_of(rng))] = '#';  // clutter
    Costmap c = testing::MakeCostmap(rows);
    for (uint16_t& p : c.penalty)
      if (p != kBlocked) p = static_cast<uint16_t>(rng() % 4 == 0 ? 100 * (rng() % 3) : 0);
    StrategyInputOptions options = testing::TestInputOptions();
    if (trial % 2 == 1) options.frontier_search.min_frontier_size_m = 1.5;  // 1-cell specks out
    int robot_x = x_of(rng);
    while (c.penalty[c.geometry.index(robot_x, 3)] == kBlocked) robot_x = x_of(rng);
    const Pose2D pose = testing::PoseAt(c, robot_x, 3);
    std::vector<BlacklistedPoint> blacklist;
    const StrategyInput probe = BuildStrategyInput(c, 0, pose, {}, 0.0, all, options);
    if (probe.frontiers.empty()) continue;
    if (trial % 3 == 0)  // the nearest opening is blacklisted: the wave must grow past it
      blacklist.push_back({c.geometry.indexToWorld(probe.frontiers.front().closest_cell), 2.5});
    const StrategyInput full = BuildStrategyInput(c, 0, pose, {}, 0.0, all, options, blacklist);
    const StrategyInput early =
        BuildStrategyInput(c, 0, pose, {}, 0.0, near_only, options, blacklist, &workspace);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_EQ(early.frontiers.size(), full.frontiers.size()) << what;
    EXPECT_EQ(early.blacklisted_cell_count, full.blacklisted_cell_count) << what;
    if (full.frontiers.empty()) continue;
    EXPECT_EQ(early.frontiers.front().closest_cell, full.frontiers.front().closest_cell) << what;
    EXPECT_EQ(early.frontiers.front().travel_cost, full.frontiers.front().travel_cost) << what;
    // Every frontier is listed; those the wave reached with their full costs, in order.
    std::vector<std::vector<int>> early_sets, full_sets;
    for (size_t f = 0; f < full.frontiers.size(); ++f) {
      const Frontier& e = early.frontiers[f];
      if (e.travel_cost != kUnreached) {
        EXPECT_EQ(e.travel_cost, full.frontiers[f].travel_cost) << what;
        EXPECT_EQ(e.closest_cell, full.frontiers[f].closest_cell) << what;
      } else {
        ++cut;
      }
      std::vector<int> a = e.cells, b = full.frontiers[f].cells;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      early_sets.push_back(a);
      full_sets.push_back(b);
    }
    std::sort(early_sets.begin(), early_sets.end());
    std::sort(full_sets.begin(), full_sets.end());
    EXPECT_EQ(early_sets, full_sets) << what;
    grown += full.frontiers.front().travel_cost > 160 * kStraightStep;
    const StrategyDecision a = nearest->decide(early), b = nearest->decide(full);
    EXPECT_EQ(a.kind, b.kind) << what;
    EXPECT_EQ(a.target_cell, b.target_cell) << what;
    EXPECT_EQ(a.reason, b.reason) << what;
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_GT(grown, 3);  // the first step did not reach the nearest frontier
  EXPECT_GT(cut, 10);   // and the wave stopped short of farther ones
}

}  // namespace
}  // namespace coop_explore
