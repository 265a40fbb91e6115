#include "coop_explore/navigator/strategies/builtin_strategies.h"

#include <queue>
#include <random>

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace {

using Kind = StrategyDecision::Kind;
using testing::At;
using testing::Configured;
using testing::Decide;
using testing::MakeCostmap;
using testing::Member;
using testing::PoseAt;

// A corridor with a frontier at each end: robots 0 at x=3 and 1 at x=5 are both near the left
// frontier (x=1), the right one (x=28) is far.
const std::vector<std::string> kCorridor = {
    "##############################",  //
    "?............................?",  //
    "?............................?",  //
    "##############################"};

bool IsLeft(const Eigen::Vector2d& p) { return p.x() < 2.0; }
bool IsRight(const Eigen::Vector2d& p) { return p.x() > 28.0; }

TEST(Strategies, NearestFrontierGoesByTravelDistance) {
  // Frontier A (1,4) is nearer in a straight line, B (10,3) by travel.
  const Costmap c = MakeCostmap({"############",  //
                                 "?.#........#",  //
                                 "#.#........?",  //
                                 "#.#........#",  //
                                 "#..........#",  //
                                 "############"});
  auto s = Configured("nearest_frontier");
  const StrategyDecision d = Decide(*s, c, 0, PoseAt(c, 4, 3), {});
  ASSERT_EQ(d.kind, Kind::kTarget);
  EXPECT_EQ(d.target_cell, c.geometry.index(10, 3));
  EXPECT_TRUE(d.target.isApprox(At(c, 10, 3)));
}

TEST(Strategies, TwoRobotsNearOneFrontierSplitUpWithMultiWaveAndMinPos) {
  const Costmap c = MakeCostmap(kCorridor);
  const Pose2D r0 = PoseAt(c, 3, 1), r1 = PoseAt(c, 5, 1);
  for (const std::string name : {"multiwave", "multiwave_wait", "minpos"}) {
    auto s = Configured(name);
    const StrategyDecision d0 = Decide(*s, c, 0, r0, {Member(1, r1)});
    const StrategyDecision d1 = Decide(*s, c, 1, r1, {Member(0, r0)});
    ASSERT_EQ(d0.kind, Kind::kTarget) << name;
    ASSERT_EQ(d1.kind, Kind::kTarget) << name;
    EXPECT_TRUE(IsLeft(d0.target)) << name;
    EXPECT_TRUE(IsRight(d1.target)) << name << ": " << d1.target.transpose();
  }
  auto nearest = Configured("nearest_frontier");
  EXPECT_TRUE(IsLeft(Decide(*nearest, c, 0, r0, {Member(1, r1)}).target));
  EXPECT_TRUE(IsLeft(Decide(*nearest, c, 1, r1, {Member(0, r0)}).target));
}

TEST(Strategies, UtilityStrategiesAvoidAnotherRobotsTarget) {
  const Costmap c = MakeCostmap(kCorridor);
  TeamMemberState other = Member(0, PoseAt(c, 3, 1));
  other.has_target = true;
  other.target = At(c, 1, 1);
  // The far frontier is 19 m further: worth it when a full reduction outweighs 19 m of travel.
  StrategyOptions o;
  o.travel_cost_weight_per_m = 0.02;
  for (const std::string name : {"local_utility", "global_utility"}) {
    auto s = Configured(name, o);
    const StrategyDecision d = Decide(*s, c, 1, PoseAt(c, 5, 1), {other});
    ASSERT_EQ(d.kind, Kind::kTarget) << name;
    EXPECT_TRUE(IsRight(d.target)) << name << ": " << d.target.transpose();
    // Without the shared target the left frontier is best.
    other.has_target = false;
    EXPECT_TRUE(IsLeft(Decide(*s, c, 1, PoseAt(c, 5, 1), {other}).target)) << name;
    other.has_target = true;
  }
}

// Figure 2: robot 0 in the dead end, robot 1 between it and every frontier.
const std::vector<std::string> kDeadEnd = {
    "#####################",  //
    "#...................?",  //
    "#...................?",  //
    "#####################"};

TEST(Strategies, LockFallsBackToNearestFrontierOrWaits) {
  const Costmap c = MakeCostmap(kDeadEnd);
  const Pose2D r0 = PoseAt(c, 1, 1), r1 = PoseAt(c, 4, 1);
  const std::vector<TeamMemberState> team = {Member(1, r1)};
  auto nearest = Configured("nearest_frontier");
  const StrategyDecision expected = Decide(*nearest, c, 0, r0, team);
  ASSERT_EQ(expected.kind, Kind::kTarget);

  auto multiwave = Configured("multiwave");
  const StrategyDecision fallback = Decide(*multiwave, c, 0, r0, team);
  ASSERT_EQ(fallback.kind, Kind::kTarget);
  EXPECT_EQ(fallback.target_cell, expected.target_cell);
  EXPECT_NE(fallback.reason.find("lock"), std::string::npos);

  auto wait = Configured("multiwave_wait");
  const StrategyDecision waiting = Decide(*wait, c, 0, r0, team);
  EXPECT_EQ(waiting.kind, Kind::kWait);
  EXPECT_NE(waiting.reason.find("lock"), std::string::npos);

  // The robot in front is not locked.
  EXPECT_EQ(Decide(*wait, c, 1, r1, {Member(0, r0)}).kind, Kind::kTarget);
  // A robot in front that waits itself claims no region (both waiting would wait forever):
  // robot 0 goes to the frontier, in both multiwave variants.
  const std::vector<TeamMemberState> waiting_team = {Member(1, r1, 0.0, robot_status::kWaiting)};
  for (ExplorationStrategy* s : {multiwave.get(), wait.get()}) {
    const StrategyDecision unlocked = Decide(*s, c, 0, r0, waiting_team);
    ASSERT_EQ(unlocked.kind, Kind::kTarget) << s->name();
    EXPECT_EQ(unlocked.target_cell, expected.target_cell) << s->name();
    EXPECT_EQ(unlocked.reason.find("lock"), std::string::npos) << s->name();
  }
  // The lock resolves when a frontier appears in robot 0's region.
  std::vector<std::string> opened = kDeadEnd;
  opened[1][0] = '?';
  const Costmap c2 = MakeCostmap(opened);
  const StrategyDecision resolved = Decide(*wait, c2, 0, r0, team);
  ASSERT_EQ(resolved.kind, Kind::kTarget);
  EXPECT_TRUE(resolved.target.isApprox(At(c2, 1, 2)));
}

// Textbook Dijkstra with the wavefront's integer costs, on penalty-0 grids.
std::vector<uint32_t> Dijkstra(const Costmap& c, int source) {
  const GridGeometry& g = c.geometry;
  std::vector<uint32_t> dist(g.size(), kUnreached);
  using Entry = std::pair<uint32_t, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  dist[source] = 0;
  open.push({0, source});
  const auto passable = [&](int x, int y) { return c.penalty[g.index(x, y)] != kBlocked; };
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (d != dist[cell]) continue;
    const int x = g.cellX(cell), y = g.cellY(cell);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((!dx && !dy) || !g.contains(x + dx, y + dy) || !passable(x + dx, y + dy)) continue;
        if (dx && dy && (!passable(x + dx, y) || !passable(x, y + dy))) continue;
        const uint32_t nd = d + ((dx && dy) ? kDiagonalStep : kStraightStep);
        const int next = g.index(x + dx, y + dy);
        if (nd < dist[next]) {
          dist[next] = nd;
          open.push({nd, next});
        }
      }
  }
  return dist;
}

TEST(Strategies, MinPosRanksMatchBruteForceOverAllRobotFrontierPairs) {
  std::mt19937 rng(5);
  int checked_frontiers = 0, nonzero_ranks = 0;
  for (int trial = 0; trial < 25; ++trial) {
    Costmap c = testing::RandomCostmap(18, 14, 0.75, &rng);
    std::vector<int> free_cells;
    for (int i = 0; i < c.geometry.size(); ++i)
      if (c.penalty[i] != kBlocked) free_cells.push_back(i);
    std::shuffle(free_cells.begin(), free_cells.end(), rng);
    const int robots = 2 + trial % 4;
    ASSERT_GE(free_cells.size(), static_cast<size_t>(robots));
    const int self = trial % robots;
    std::vector<TeamMemberState> team;
    for (int r = 0; r < robots; ++r) {
      const Eigen::Vector2d p = c.geometry.indexToWorld(free_cells[r]);
      if (r != self) team.push_back(Member(r, {p.x(), p.y(), 0.0}));
    }
    const Eigen::Vector2d own = c.geometry.indexToWorld(free_cells[self]);
    const StrategyInput in = BuildStrategyInput(c, self, {own.x(), own.y(), 0.0}, team, 0.0,
                                                {false, true, false}, testing::TestInputOptions());
    const std::vector<int> ranks = MinPosRanks(in);
    ASSERT_EQ(ranks.size(), in.frontiers.size());
    size_t best = 0;
    for (size_t f = 0; f < in.frontiers.size(); ++f) {
      // Every robot's distance to the frontier: from each frontier cell, the cost to the robot.
      std::vector<uint32_t> d(robots, kUnreached);
      for (const int cell : in.frontiers[f].cells) {
        const std::vector<uint32_t> from_cell = Dijkstra(c, cell);
        for (int r = 0; r < robots; ++r) d[r] = std::min(d[r], from_cell[free_cells[r]]);
      }
      int rank = 0;
      for (int r = 0; r < robots; ++r)
        if (r != self && d[r] != kUnreached && (d[r] < d[self] || (d[r] == d[self] && r < self)))
          ++rank;
      EXPECT_EQ(ranks[f], rank) << "trial " << trial << " frontier " << f;
      EXPECT_EQ(in.frontiers[f].travel_cost, d[self]);
      ++checked_frontiers;
      nonzero_ranks += rank > 0;
      if (rank < ranks[best] || (rank == ranks[best] && d[self] < in.frontiers[best].travel_cost))
        best = f;
    }
    if (in.frontiers.empty()) continue;
    auto s = Configured("minpos");
    const StrategyDecision decision = s->decide(in);
    ASSERT_EQ(decision.kind, Kind::kTarget);
    EXPECT_EQ(decision.frontier_index, static_cast<int>(best)) << "trial " << trial;
    EXPECT_EQ(decision.target_cell, in.frontiers[best].closest_cell);
  }
  // The random worlds exercise both outcomes.
  EXPECT_GT(checked_frontiers, 100);
  EXPECT_GT(nonzero_ranks, 20);
}

// One row of frontier cells (unknown above, wall below), 1 m cells.
const std::vector<std::string> kRow = {
    "???????????",  //
    "...........",  //
    "###########"};

int FlatIndexOfCell(const StrategyInput& in, int cell) {
  for (int j = 0; j < in.frontier_cell_count; ++j)
    if (in.cellAt(j) == cell) return j;
  return -1;
}

TEST(Strategies, LocalUtilityReductionsMatchHandComputation) {
  const Costmap c = MakeCostmap(kRow);
  TeamMemberState a = Member(1, PoseAt(c, 0, 1)), b = Member(2, PoseAt(c, 10, 1));
  a.has_target = b.has_target = true;
  a.target = At(c, 2, 1);  // (2.5, 1.5)
  b.target = At(c, 4, 1);  // (4.5, 1.5)
  StrategyOptions o;
  o.initial_utility = 1.0;
  o.utility_radius_m = 1.5;
  o.utility_reduction = 0.4;
  o.travel_cost_weight_per_m = 0.01;
  const StrategyInput in = BuildStrategyInput(c, 0, PoseAt(c, 5, 1), {a, b}, 0.0, {},
                                              testing::TestInputOptions());
  ASSERT_EQ(in.frontier_cell_count, 11);
  const std::vector<double> u = LocalUtilities(in, o);
  // Within 1.5 m of a: x = 1, 2, 3; of b: x = 3, 4, 5.
  const double expected[11] = {1.0, 0.6, 0.6, 0.2, 0.6, 0.6, 1.0, 1.0, 1.0, 1.0, 1.0};
  for (int x = 0; x < 11; ++x)
    EXPECT_NEAR(u[FlatIndexOfCell(in, c.geometry.index(x, 1))], expected[x], 1e-12) << x;
  // From x=5: its own cell scores 0.6, x=6 scores 1 - 0.01.
  auto s = Configured("local_utility", o);
  const StrategyDecision d = s->decide(in);
  ASSERT_EQ(d.kind, Kind::kTarget);
  EXPECT_EQ(d.target_cell, c.geometry.index(6, 1));
}

TEST(Strategies, GlobalUtilityReductionsMatchHandComputation) {
  const Costmap c = MakeCostmap(kRow);
  TeamMemberState a = Member(1, PoseAt(c, 0, 1)), b = Member(2, PoseAt(c, 10, 1));
  a.has_target = b.has_target = true;
  a.target = At(c, 2, 1);
  b.target = At(c, 8, 1);
  StrategyOptions o;
  o.initial_utility = 1.0;
  o.utility_reduction = 0.5;
  o.global_utility_scale_m = 2.0;
  const StrategyInput in = BuildStrategyInput(c, 0, PoseAt(c, 5, 1), {a, b}, 0.0,
                                              {false, false, true}, testing::TestInputOptions());
  const std::vector<double> u = GlobalUtilities(in, o);
  for (int x = 0; x < 11; ++x) {
    // Travel along the row from (2,1) and (8,1) is |x - 2| and |x - 8| metres.
    const double da = std::abs(x - 2) / 2.0, db = std::abs(x - 8) / 2.0;
    const double expected = 1.0 - 0.5 / (1.0 + da * da) - 0.5 / (1.0 + db * db);
    EXPECT_NEAR(u[FlatIndexOfCell(in, c.geometry.index(x, 1))], expected, 1e-12) << x;
  }
}

TEST(Strategies, GlobalUtilityUsesTravelDistanceFromTheTarget) {
  // A target at (4,4) is 3 m from frontier cell (1,4) in a straight line, 8.414 m by travel.
  const Costmap c = MakeCostmap({"############",  //
                                 "?..#.......#",  //
                                 "#..#.......?",  //
                                 "#..#.......#",  //
                                 "#..........#",  //
                                 "############"});
  TeamMemberState a = Member(1, PoseAt(c, 6, 2));
  a.has_target = true;
  a.target = At(c, 4, 4);
  StrategyOptions o;
  o.utility_reduction = 1.0;
  o.global_utility_scale_m = 4.0;
  const StrategyInput in = BuildStrategyInput(c, 0, PoseAt(c, 5, 3), {a}, 0.0,
                                              {false, false, true}, testing::TestInputOptions());
  const int flat = FlatIndexOfCell(in, c.geometry.index(1, 4));
  ASSERT_GE(flat, 0);
  // Down to (4,1), left to (2,1) (the wall's corner forbids the diagonals), then 1 diagonal and
  // 2 straight steps up to (1,4): 3 + 2 + 1.414 + 2.
  const double d = (7.0 + 1.414) / 4.0;
  EXPECT_NEAR(GlobalUtilities(in, o)[flat], 1.0 - 1.0 / (1.0 + d * d), 1e-12);
}

TEST(Strategies, OptionsValidate) {
  StrategyOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.utility_radius_m = 0.0;
  o.global_utility_scale_m = -1.0;
  o.travel_cost_weight_per_m = std::nan("");
  EXPECT_EQ(o.Validate().size(), 3u);
}

}  // namespace
}  // namespace coop_explore
