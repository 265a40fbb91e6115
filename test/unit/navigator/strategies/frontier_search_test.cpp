#include "coop_explore/navigator/strategies/frontier_search.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::MakeCostmap;

WavefrontResult WaveFrom(const Costmap& c, int cx, int cy) {
  return ComputeWavefront(c.geometry, c.penalty, {{c.geometry.index(cx, cy), 0, 0}});
}

FrontierSearchOptions AllSizes() {
  FrontierSearchOptions o;
  o.min_frontier_size_m = 0.0;
  return o;
}

// Frontier A at (1,4) is 3.2 m away in a straight line but 7.4 m by travel (around the wall);
// frontier B at (10,3) is 6 m away both ways.
const std::vector<std::string> kWallBetween = {
    "############",  //
    "?.#........#",  //
    "#.#........?",  //
    "#.#........#",  //
    "#..........#",  //
    "############"};

TEST(FrontierSearch, OrdersFrontiersByTravelNotStraightLineDistance) {
  const Costmap c = MakeCostmap(kWallBetween);
  const std::vector<Frontier> f = FindFrontiers(c, WaveFrom(c, 4, 3), AllSizes());
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].closest_cell, c.geometry.index(10, 3));
  EXPECT_NEAR(f[0].travel_distance_m, 6.0, 1e-9);
  EXPECT_EQ(f[1].closest_cell, c.geometry.index(1, 4));
  EXPECT_NEAR(f[1].travel_distance_m, 3.0 + 3.0 + 1.414, 1e-9);
  EXPECT_EQ(f[0].first, 0);
  EXPECT_EQ(f[1].first, 1);
  EXPECT_TRUE(f[0].centroid.isApprox(c.geometry.cellToWorld(10, 3)));
}

TEST(FrontierSearch, FindsOnlyReachableFrontiers) {
  // The unknown cell inside the closed right room borders free cells the robot cannot reach.
  const Costmap c = MakeCostmap({"#########",  //
                                 "#...#...#",  //
                                 "#...#.?.#",  //
                                 "#...#...#",  //
                                 "#########"});
  EXPECT_TRUE(FindFrontiers(c, WaveFrom(c, 1, 2), AllSizes()).empty());
  EXPECT_FALSE(FindFrontiers(c, WaveFrom(c, 5, 2), AllSizes()).empty());
}

TEST(FrontierSearch, MinimumSizeAndConnectivity) {
  // One unknown cell: its four 4-neighbours are frontier cells, touching only diagonally.
  const Costmap c = MakeCostmap({"#######",  //
                                 "#.....#",  //
                                 "#..?..#",  //
                                 "#.....#",  //
                                 "#######"});
  const WavefrontResult wave = WaveFrom(c, 1, 1);
  FrontierSearchOptions o = AllSizes();
  o.connectivity = 8;
  ASSERT_EQ(FindFrontiers(c, wave, o).size(), 1u);
  EXPECT_EQ(FindFrontiers(c, wave, o)[0].cells.size(), 4u);
  o.connectivity = 4;
  EXPECT_EQ(FindFrontiers(c, wave, o).size(), 4u);
  o.connectivity = 8;
  o.min_frontier_size_m = 4.0;  // 4 cells of 1 m
  EXPECT_EQ(FindFrontiers(c, wave, o).size(), 1u);
  o.min_frontier_size_m = 4.5;
  EXPECT_TRUE(FindFrontiers(c, wave, o).empty());
}

TEST(FrontierSearch, FewReachableCellsOfALongFrontierAreNoSpeck) {
  const Costmap c = MakeCostmap(testing::kRoomBehindDoor);
  const WavefrontResult wave = WaveFrom(c, 1, 1);
  FrontierSearchOptions o = AllSizes();
  // The whole frontier: the doorway, the two jamb cells beside the unseen cell, the room's row.
  o.min_frontier_size_m = 10.0;
  std::vector<Frontier> f = FindFrontiers(c, wave, o);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cells, std::vector<int>{c.geometry.index(4, 2)});  // reachable cells only
  EXPECT_EQ(f[0].closest_cell, c.geometry.index(4, 2));
  EXPECT_NEAR(f[0].size_m, 1.0, 1e-12);
  o.connectivity = 4;  // the doorway touches the rest only diagonally
  EXPECT_TRUE(FindFrontiers(c, wave, o).empty());
  o.connectivity = 8;
  o.min_frontier_size_m = 10.5;  // longer than the whole frontier: a speck after all
  EXPECT_TRUE(FindFrontiers(c, wave, o).empty());
}

TEST(FrontierSearch, MapBorderOption) {
  const Costmap c = MakeCostmap({"....",  //
                                 "....",  //
                                 "...."});
  const WavefrontResult wave = WaveFrom(c, 1, 1);
  FrontierSearchOptions o = AllSizes();
  o.map_border_is_frontier = true;
  const std::vector<Frontier> f = FindFrontiers(c, wave, o);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cells.size(), 10u);  // every cell but the two inner ones
  o.map_border_is_frontier = false;
  EXPECT_TRUE(FindFrontiers(c, wave, o).empty());
}

// Brute force: the frontier cells are exactly the free cells the wave reached with an unknown
// 4-neighbour; frontiers are the 8-connected components of them; orders as documented.
TEST(FrontierSearch, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    Costmap c = testing::RandomCostmap(15 + trial % 7, 12 + trial % 5, 0.7, &rng);
    const int start = c.geometry.index(c.geometry.width / 2, c.geometry.height / 2);
    c.occupancy[start] = kFree;
    c.penalty[start] = 0;
    const WavefrontResult wave = ComputeWavefront(c.geometry, c.penalty, {{start, 0, 0}});
    FrontierSearchOptions o = AllSizes();
    o.map_border_is_frontier = trial % 2 == 0;
    const std::vector<Frontier> frontiers = FindFrontiers(c, wave, o);

    const GridGeometry& g = c.geometry;
    std::set<int> expected;
    for (int cell = 0; cell < g.size(); ++cell) {
      if (!wave.reached(cell) || c.occupancy[cell] != kFree) continue;
      bool frontier = false;
      const int cx = g.cellX(cell), cy = g.cellY(cell);
      const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        if (!g.contains(cx + dx[k], cy + dy[k]))
          frontier |= o.map_border_is_frontier;
        else
          frontier |= c.occupancy[g.index(cx + dx[k], cy + dy[k])] == kUnknown;
      }
      if (frontier) expected.insert(cell);
    }
    std::set<int> found;
    std::vector<int> component(g.size(), -1);
    for (size_t f = 0; f < frontiers.size(); ++f)
      for (const int cell : frontiers[f].cells) {
        EXPECT_TRUE(found.insert(cell).second) << "cell in two frontiers";
        component[cell] = static_cast<int>(f);
      }
    ASSERT_EQ(found, expected) << "trial " << trial;
    int first = 0;
    for (size_t f = 0; f < frontiers.size(); ++f) {
      const Frontier& fr = frontiers[f];
      EXPECT_EQ(fr.first, first);
      first += static_cast<int>(fr.cells.size());
      EXPECT_EQ(fr.closest_cell, fr.cells.front());
      for (size_t k = 1; k < fr.cells.size(); ++k)
        EXPECT_LE(wave.cost[fr.cells[k - 1]], wave.cost[fr.cells[k]]);
      if (f > 0) {
        EXPECT_LE(frontiers[f - 1].travel_cost, fr.travel_cost);
      }
      // No 8-neighbour of a frontier cell lies in another frontier (components are maximal).
      for (const int cell : fr.cells)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = g.cellX(cell) + dx, ny = g.cellY(cell) + dy;
            if (g.contains(nx, ny) && component[g.index(nx, ny)] >= 0) {
              EXPECT_EQ(component[g.index(nx, ny)], static_cast<int>(f));
            }
          }
    }
  }
}

// BuildStrategyInput's path: the reachable cells first (Wavefront::markReachable), their frontier
// cells, a wave that stops once those are settled, then the grouping: the same frontiers, in
// the same order, with the same costs, as FindFrontiers on the full wave.
TEST(FrontierSearch, FrontierCellsOfTheReachableCellsGroupLikeTheFullSearch) {
  std::mt19937 rng(12);
  int stopped_early = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Costmap c = testing::RandomCostmap(10 + trial % 23, 8 + trial % 17, 0.55 + 0.1 * (trial % 4), &rng);
    const int start = c.geometry.index(c.geometry.width / 2, c.geometry.height / 2);
    c.occupancy[start] = kFree;
    c.penalty[start] = 0;
    for (uint16_t& p : c.penalty)
      if (p != kBlocked && rng() % 3 == 0) p = static_cast<uint16_t>(rng() % 200);
    FrontierSearchOptions o = AllSizes();
    o.map_border_is_frontier = trial % 2 == 0;
    o.connectivity = trial % 3 == 0 ? 4 : 8;
    const WavefrontResult full = ComputeWavefront(c.geometry, c.penalty, {{start, 0, 0}});
    const std::vector<Frontier> expected = FindFrontiers(c, full, o);

    Wavefront wavefront;
    wavefront.setGrid(c.geometry, c.penalty);
    std::vector<uint8_t> reachable;
    const int count = wavefront.markReachable(start, &reachable);
    int reached = 0;
    for (int i = 0; i < c.geometry.size(); ++i) {
      ASSERT_EQ(reachable[i] != 0, full.reached(i)) << "trial " << trial << " cell " << i;
      reached += full.reached(i);
    }
    ASSERT_EQ(count, reached);
    const std::vector<int> cells = FindFrontierCells(c, reachable, o.map_border_is_frontier);
    WavefrontOptions stop;
    stop.settle_cells = cells;
    WavefrontResult early;
    wavefront.compute({{start, 0, 0}}, stop, &early);
    int settled = 0;
    for (int i = 0; i < c.geometry.size(); ++i) settled += early.reached(i);
    stopped_early += settled < reached;
    const std::vector<Frontier> found = GroupFrontiers(c, early, cells, o);
    ASSERT_EQ(found.size(), expected.size()) << "trial " << trial;
    for (size_t f = 0; f < found.size(); ++f) {
      EXPECT_EQ(found[f].cells, expected[f].cells) << "trial " << trial;
      EXPECT_EQ(found[f].travel_cost, expected[f].travel_cost);
      EXPECT_EQ(found[f].first, expected[f].first);
      EXPECT_EQ(found[f].centroid, expected[f].centroid);
    }
  }
  EXPECT_GT(stopped_early, 5);  // the settle stop did cut waves short
}

TEST(FrontierSearch, OptionsValidate) {
  FrontierSearchOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.connectivity = 6;
  o.min_frontier_size_m = -1.0;
  EXPECT_EQ(o.Validate().size(), 2u);
}

}  // namespace
}  // namespace coop_explore
