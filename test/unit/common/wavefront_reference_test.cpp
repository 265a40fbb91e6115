// The wavefront against a textbook Dijkstra over (cost, source position) pairs that implements
// the rules of wavefront.h literally: cost, label, parent and order, on random grids with several
// sources, equal costs (ties) everywhere, clamped penalties and every early stop.
#include <algorithm>
#include <queue>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "coop_explore/common/wavefront.h"

namespace coop_explore {
namespace {

struct Reference {
  std::vector<uint32_t> cost;
  std::vector<int32_t> position;  // of the owning source, -1 unreached
  std::vector<int32_t> label;
  std::vector<int32_t> parent;
  std::vector<int> order;
};

// Step cost from `from` to `to` (neighbours), kUnreached if the move is not allowed.
uint32_t Step(const GridGeometry& g, const std::vector<uint16_t>& penalty, int from, int to) {
  const int dx = g.cellX(to) - g.cellX(from), dy = g.cellY(to) - g.cellY(from);
  if (penalty[to] == kBlocked) return kUnreached;
  if (dx != 0 && dy != 0 &&
      (penalty[g.index(g.cellX(from) + dx, g.cellY(from))] == kBlocked ||
       penalty[g.index(g.cellX(from), g.cellY(from) + dy)] == kBlocked))
    return kUnreached;
  return WavefrontStepCost(dx != 0 && dy != 0 ? kDiagonalStep : kStraightStep, penalty[to]);
}

std::vector<int> Neighbours(const GridGeometry& g, int cell) {
  std::vector<int> out;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = g.cellX(cell) + dx, y = g.cellY(cell) + dy;
      if ((dx || dy) && g.contains(x, y)) out.push_back(g.index(x, y));
    }
  return out;
}

Reference Dijkstra(const GridGeometry& g, const std::vector<uint16_t>& penalty,
                   const std::vector<WavefrontSource>& sources) {
  const size_t n = static_cast<size_t>(g.size());
  Reference r{std::vector<uint32_t>(n, kUnreached), std::vector<int32_t>(n, -1),
              std::vector<int32_t>(n, -1), std::vector<int32_t>(n, -1), {}};
  using Key = std::tuple<uint32_t, int, int>;  // cost, source position, cell
  std::priority_queue<Key, std::vector<Key>, std::greater<Key>> open;
  for (size_t i = 0; i < sources.size(); ++i) {
    const WavefrontSource& s = sources[i];
    if (s.cell < 0 || s.cell >= g.size() || penalty[s.cell] == kBlocked) continue;
    open.push({s.initial_cost, static_cast<int>(i), s.cell});
  }
  std::vector<bool> done(n, false);
  while (!open.empty()) {
    const auto [c, pos, cell] = open.top();
    open.pop();
    if (done[cell]) continue;
    done[cell] = true;
    r.cost[cell] = c;
    r.position[cell] = pos;
    r.label[cell] = sources[pos].label;
    r.order.push_back(cell);  // by (cost, position, cell): re-sorted by (cost, cell) below
    for (const int next : Neighbours(g, cell)) {
      const uint32_t step = Step(g, penalty, cell, next);
      if (step != kUnreached && !done[next]) open.push({c + step, pos, next});
    }
  }
  std::stable_sort(r.order.begin(), r.order.end(), [&r](int a, int b) {
    return r.cost[a] != r.cost[b] ? r.cost[a] < r.cost[b] : a < b;
  });
  // Parents: the smallest-index neighbour on a least-cost path of the same source; -1 where the
  // cell is its owner's own source cell.
  for (int cell = 0; cell < g.size(); ++cell) {
    if (r.cost[cell] == kUnreached) continue;
    const WavefrontSource& owner = sources[r.position[cell]];
    if (owner.cell == cell && owner.initial_cost == r.cost[cell]) continue;
    for (const int p : Neighbours(g, cell)) {  // by increasing index
      if (r.cost[p] == kUnreached || r.position[p] != r.position[cell]) continue;
      const uint32_t step = Step(g, penalty, p, cell);
      if (step != kUnreached && r.cost[p] + step == r.cost[cell]) {
        r.parent[cell] = p;
        break;
      }
    }
  }
  return r;
}

GridGeometry RandomGeometry(std::mt19937& rng) {
  GridGeometry g;
  g.width = std::uniform_int_distribution<int>(1, 40)(rng);
  g.height = std::uniform_int_distribution<int>(1, 40)(rng);
  g.resolution_m = 0.05;
  return g;
}

// Few distinct penalties, so equal costs (ties between sources and between parents) are common.
std::vector<uint16_t> RandomPenalty(const GridGeometry& g, std::mt19937& rng) {
  std::vector<uint16_t> penalty(static_cast<size_t>(g.size()));
  std::uniform_int_distribution<int> pick(0, 99);
  const int blocked = pick(rng) / 3;
  for (uint16_t& p : penalty) {
    const int r = pick(rng);
    p = r < blocked ? kBlocked : r < 60 ? 0 : r < 80 ? 100 : r < 95 ? 41 : 5000 + r;  // > kMaxPenalty: clamped
  }
  return penalty;
}

std::vector<WavefrontSource> RandomSources(const GridGeometry& g, std::mt19937& rng) {
  std::vector<WavefrontSource> sources;
  const int count = std::uniform_int_distribution<int>(1, 5)(rng);
  std::uniform_int_distribution<int> cell(-2, g.size() + 1);  // a few outside the grid
  std::uniform_int_distribution<int> cost(0, 3);
  for (int i = 0; i < count; ++i) {
    WavefrontSource s;
    s.cell = i > 0 && cost(rng) == 0 ? sources.front().cell : cell(rng);  // shared cells too
    s.label = 10 + std::uniform_int_distribution<int>(0, 3)(rng);         // labels may repeat
    s.initial_cost = static_cast<uint32_t>(cost(rng)) * 1000;             // equal costs common
    sources.push_back(s);
  }
  return sources;
}

void ExpectMatches(const Reference& ref, const WavefrontResult& r, const std::string& what) {
  ASSERT_EQ(r.cost, ref.cost) << what;
  ASSERT_EQ(r.label, ref.label) << what;
  ASSERT_EQ(r.parent, ref.parent) << what;
  ASSERT_EQ(r.order, ref.order) << what;
}

// After an early stop: every cell of reference cost <= bound is exact, every reached cell is
// exact (cost, label, parents if recorded), and `order` lists exactly the reached cells, sorted.
// Returns the number of reached cells.
int ExpectEarlyStopExact(const Reference& ref, const WavefrontResult& r, uint32_t bound,
                         const std::string& what) {
  int reached = 0;
  for (size_t i = 0; i < ref.cost.size(); ++i) {
    if (ref.cost[i] <= bound) {
      EXPECT_EQ(r.cost[i], ref.cost[i]) << what << " cell " << i;
    }
    if (r.cost[i] == kUnreached) {
      EXPECT_EQ(r.label[i], -1) << what;
      continue;
    }
    ++reached;
    EXPECT_EQ(r.cost[i], ref.cost[i]) << what;
    EXPECT_EQ(r.label[i], ref.label[i]) << what;
    if (!r.parent.empty()) {
      EXPECT_EQ(r.parent[i], ref.parent[i]) << what;
    }
  }
  EXPECT_EQ(static_cast<int>(r.order.size()), reached) << what;
  EXPECT_TRUE(std::is_sorted(r.order.begin(), r.order.end(), [&](int a, int b) {
    return std::make_pair(r.cost[a], a) < std::make_pair(r.cost[b], b);
  })) << what;
  return reached;
}

TEST(WavefrontReference, FullWaveMatchesTheReferenceExactly) {
  std::mt19937 rng(11);
  Wavefront reused;  // one workspace across grids of every size
  for (int trial = 0; trial < 400; ++trial) {
    const GridGeometry g = RandomGeometry(rng);
    const std::vector<uint16_t> penalty = RandomPenalty(g, rng);
    const std::vector<WavefrontSource> sources = RandomSources(g, rng);
    const Reference ref = Dijkstra(g, penalty, sources);
    const std::string what = "trial " + std::to_string(trial);
    ExpectMatches(ref, ComputeWavefront(g, penalty, sources), what);
    reused.setGrid(g, penalty);
    WavefrontResult r;
    reused.compute(sources, {}, &r);
    ExpectMatches(ref, r, what + " (reused workspace)");
    // Without parents and order the costs and labels are the same.
    WavefrontOptions lean;
    lean.record_parents = false;
    lean.record_order = false;
    reused.compute(sources, lean, &r);
    ASSERT_EQ(r.cost, ref.cost) << what;
    ASSERT_EQ(r.label, ref.label) << what;
    ASSERT_TRUE(r.parent.empty() && r.order.empty()) << what;
    lean.record_labels = false;
    reused.compute(sources, lean, &r);
    ASSERT_EQ(r.cost, ref.cost) << what;
    ASSERT_TRUE(r.label.empty()) << what;
  }
}

// A random grid and penalties, one source (labelled `label`) on a random cell, and the reference.
struct OneSourceTrial {
  GridGeometry g;
  std::vector<uint16_t> penalty;
  std::vector<WavefrontSource> sources;
  Reference ref;
};
OneSourceTrial MakeOneSourceTrial(std::mt19937& rng, int label) {
  OneSourceTrial t;
  t.g = RandomGeometry(rng);
  t.penalty = RandomPenalty(t.g, rng);
  t.sources = {{std::uniform_int_distribution<int>(0, t.g.size() - 1)(rng), label, 0}};
  t.ref = Dijkstra(t.g, t.penalty, t.sources);
  return t;
}

// Towards a goal (A*): the goal's cost is the reference's, every cell settled has its exact
// cost and a parent on a least-cost path from a settled cell, the path to the goal is a least-cost
// path, and the path by the costs alone (pathTo) is the path by the parents; a goal it cannot
// reach leaves the full wave; on open ground it settles a small part.
TEST(WavefrontReference, TowardsAGoalTheGoalsCostAndEverySettledCellAreExact) {
  std::mt19937 rng(23);
  Wavefront reused;
  int reached_goals = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const OneSourceTrial t = MakeOneSourceTrial(rng, 7);
    const auto& [g, penalty, sources, ref] = t;
    std::uniform_int_distribution<int> cell(0, g.size() - 1);
    const int goal = cell(rng);
    const std::string what = "trial " + std::to_string(trial);
    reused.setGrid(g, penalty);
    WavefrontOptions options;
    options.goal_cell = goal;
    options.record_order = false;
    WavefrontResult r;
    (trial % 2 ? reused.compute(sources, options, &r) : reused.recompute(sources, options, &r));
    ASSERT_EQ(r.cost[goal], ref.cost[goal]) << what;
    if (ref.cost[goal] == kUnreached) {  // every reachable cell, as the full wave
      ASSERT_EQ(r.cost, ref.cost) << what;
      ASSERT_EQ(r.parent, ref.parent) << what;
      ASSERT_TRUE(reused.pathTo(r, goal).empty()) << what;
      // The path by the costs to any cell is the one by the parents.
      const int other = cell(rng);
      ASSERT_EQ(reused.pathTo(r, other), ExtractPath(r, other)) << what;
      continue;
    }
    ++reached_goals;
    for (int i = 0; i < g.size(); ++i) {
      if (r.cost[i] == kUnreached) continue;
      ASSERT_EQ(r.cost[i], ref.cost[i]) << what << " cell " << i;
      ASSERT_EQ(r.label[i], 7) << what;
      if (i == sources.front().cell) continue;
      const int p = r.parent[i];
      ASSERT_GE(p, 0) << what;
      ASSERT_NE(r.cost[p], kUnreached) << what;
      ASSERT_EQ(r.cost[p] + Step(g, penalty, p, i), r.cost[i]) << what;
    }
    const std::vector<int> path = ExtractPath(r, goal);
    ASSERT_FALSE(path.empty()) << what;
    // Without parents, the path by the costs is the same.
    WavefrontOptions lean = options;
    lean.record_parents = false;
    WavefrontResult no_parents;
    reused.compute(sources, lean, &no_parents);
    ASSERT_EQ(no_parents.cost, r.cost) << what;
    ASSERT_EQ(reused.pathTo(no_parents, goal), path) << what;
    ASSERT_EQ(path.front(), sources.front().cell) << what;
    uint32_t cost = 0;
    for (size_t k = 1; k < path.size(); ++k) cost += Step(g, penalty, path[k - 1], path[k]);
    ASSERT_EQ(cost, ref.cost[goal]) << what;
  }
  EXPECT_GT(reached_goals, 200);
  // Open ground: a goal 40 cells away, along an axis or a diagonal, settles a narrow band of
  // under 10 cells per cell of the path (0.457 times the Manhattan distance, the heuristic
  // before, settled about 30 along the axis and 60 along the diagonal), not the 200 x 200 grid.
  GridGeometry g;
  g.width = g.height = 200;
  g.resolution_m = 0.05;
  const std::vector<uint16_t> open(static_cast<size_t>(g.size()), 0);
  reused.setGrid(g, open);
  for (const int goal : {g.index(140, 100), g.index(140, 140)}) {
    WavefrontOptions options;
    options.goal_cell = goal;
    WavefrontResult r;
    reused.compute({{g.index(100, 100), 0, 0}}, options, &r);
    ASSERT_EQ(r.cost[goal], goal == g.index(140, 100) ? 40 * kStraightStep : 40 * kDiagonalStep);
    const int settled = static_cast<int>(std::count_if(r.cost.begin(), r.cost.end(), [](uint32_t c) { return c != kUnreached; }));
    EXPECT_LT(settled, 400) << settled;
  }
}

// Towards a box of cells (A* with the distance to the box): every cell it settles has its exact
// cost, every settle cell the wave can reach is settled, and on open ground it settles a band
// between the source and the box, not the grid.
TEST(WavefrontReference, TowardsABoxEverySettleCellAndEverySettledCellAreExact) {
  std::mt19937 rng(29);
  Wavefront reused;
  int reached_all = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const OneSourceTrial t = MakeOneSourceTrial(rng, 4);
    const auto& [g, penalty, sources, ref] = t;
    // A box and up to 6 settle cells, most in it, one maybe outside.
    WavefrontOptions options;
    options.record_order = false;
    std::uniform_int_distribution<int> x(0, g.width - 1), y(0, g.height - 1);
    const int x0 = x(rng), x1 = x(rng), y0 = y(rng), y1 = y(rng);
    options.goal_box = {std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)};
    const int count = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < count; ++k) {
      const bool inside = k + 1 < count || rng() % 2 == 0;
      const int cx = inside ? std::uniform_int_distribution<int>(options.goal_box.min_x,
                                                                 options.goal_box.max_x)(rng)
                            : x(rng);
      const int cy = inside ? std::uniform_int_distribution<int>(options.goal_box.min_y,
                                                                 options.goal_box.max_y)(rng)
                            : y(rng);
      options.settle_cells.push_back(g.index(cx, cy));
    }
    const std::string what = "trial " + std::to_string(trial);
    reused.setGrid(g, penalty);
    WavefrontResult r;
    (trial % 2 ? reused.compute(sources, options, &r) : reused.recompute(sources, options, &r));
    bool all = true;
    for (const int c : options.settle_cells) {
      ASSERT_EQ(r.cost[c], ref.cost[c]) << what << " settle cell " << c;
      all = all && ref.cost[c] != kUnreached;
    }
    reached_all += all;
    for (int i = 0; i < g.size(); ++i)
      if (r.cost[i] != kUnreached) {
        ASSERT_EQ(r.cost[i], ref.cost[i]) << what << " cell " << i;
        ASSERT_EQ(r.parent[i] < 0, i == sources.front().cell) << what << " cell " << i;
      }
  }
  EXPECT_GT(reached_all, 200);
  // Open ground: a 5 x 5 box 40 cells away, its four corners to settle.
  GridGeometry g;
  g.width = g.height = 200;
  g.resolution_m = 0.05;
  const std::vector<uint16_t> open(static_cast<size_t>(g.size()), 0);
  reused.setGrid(g, open);
  WavefrontOptions options;
  options.goal_box = {140, 98, 144, 102};
  options.settle_cells = {g.index(140, 98), g.index(144, 98), g.index(140, 102), g.index(144, 102)};
  WavefrontResult r;
  reused.compute({{g.index(100, 100), 0, 0}}, options, &r);
  EXPECT_EQ(r.cost[g.index(144, 102)], 42 * kStraightStep + 2 * kDiagonalStep);
  const int settled = static_cast<int>(
      std::count_if(r.cost.begin(), r.cost.end(), [](uint32_t c) { return c != kUnreached; }));
  EXPECT_LT(settled, 800) << settled;
}

TEST(WavefrontReference, TiesGoToTheSourceListedFirst) {
  GridGeometry g;
  g.width = 9;
  g.height = 1;
  const std::vector<uint16_t> penalty(9, 0);
  // Cell 4 is 4 steps from both ends.
  WavefrontResult a = ComputeWavefront(g, penalty, {{0, 7, 0}, {8, 3, 0}});
  WavefrontResult b = ComputeWavefront(g, penalty, {{8, 3, 0}, {0, 7, 0}});
  EXPECT_EQ(a.label[4], 7);
  EXPECT_EQ(b.label[4], 3);
  EXPECT_EQ(a.cost[4], 4 * kStraightStep);
  // Two sources on one cell at equal cost: the first listed owns it.
  WavefrontResult c = ComputeWavefront(g, penalty, {{2, 5, 0}, {2, 6, 0}});
  EXPECT_EQ(c.label[2], 5);
  EXPECT_EQ(c.label[8], 5);
}

// Every early stop leaves every cell within its bound exact, and nothing unsettled marked reached.
TEST(WavefrontReference, EarlyStopsKeepEverySettledCellExact) {
  std::mt19937 rng(12);
  Wavefront wavefront;
  WavefrontResult r;
  int cut_by_bounds = 0, stopped_by_check = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const GridGeometry g = RandomGeometry(rng);
    const std::vector<uint16_t> penalty = RandomPenalty(g, rng);
    const std::vector<WavefrontSource> sources = RandomSources(g, rng);
    const Reference ref = Dijkstra(g, penalty, sources);
    wavefront.setGrid(g, penalty);
    const std::string what = "trial " + std::to_string(trial);
    std::uniform_int_distribution<int> cell(0, g.size() - 1);

    // max_cost: exactly the cells within it.
    WavefrontOptions bounded;
    bounded.max_cost = std::uniform_int_distribution<uint32_t>(0, 30000)(rng);
    wavefront.compute(sources, bounded, &r);
    for (int i = 0; i < g.size(); ++i) {
      const bool inside = ref.cost[i] <= bounded.max_cost;
      ASSERT_EQ(r.cost[i], inside ? ref.cost[i] : kUnreached) << what << " cell " << i;
      ASSERT_EQ(r.label[i], inside ? ref.label[i] : -1) << what;
      ASSERT_EQ(r.parent[i], inside ? ref.parent[i] : -1) << what;
    }
    std::vector<int> expected_order;
    for (const int c : ref.order)
      if (ref.cost[c] <= bounded.max_cost) expected_order.push_back(c);
    ASSERT_EQ(r.order, expected_order) << what;

    // settle_cells / stop_cell: every cell up to the dearest awaited one is exact; the others are
    // exact or unreached, and `order` lists exactly the reached cells. With settle_bounds a settle
    // cell is awaited only up to its bound (cells may repeat: the larger bound counts).
    for (int variant = 0; variant < 3; ++variant) {
      WavefrontOptions stop;
      uint32_t bound = 0;
      if (variant == 0) {
        for (int k = 0; k < 4; ++k) stop.settle_cells.push_back(cell(rng));
        for (const int c : stop.settle_cells)
          if (ref.cost[c] != kUnreached) bound = std::max(bound, ref.cost[c]);
      } else if (variant == 2) {
        stop.record_parents = trial % 2 == 0;
        for (int k = 0; k < 6; ++k) {
          stop.settle_cells.push_back(k == 5 ? stop.settle_cells.front() : cell(rng));
          stop.settle_bounds.push_back(std::uniform_int_distribution<uint32_t>(0, 20000)(rng));
          const int c = stop.settle_cells.back();
          if (ref.cost[c] != kUnreached)
            bound = std::max(bound, std::min(ref.cost[c], stop.settle_bounds.back()));
        }
      } else {
        stop.stop_cell = cell(rng);
        bound = ref.cost[stop.stop_cell];
      }
      wavefront.compute(sources, stop, &r);
      const int reached =
          ExpectEarlyStopExact(ref, r, bound, what + " variant " + std::to_string(variant));
      if (variant == 2)
        cut_by_bounds += reached < static_cast<int>(std::count_if(
                                       ref.cost.begin(), ref.cost.end(),
                                       [](uint32_t c) { return c != kUnreached; }));
    }

    // stop_before: asked at increasing multiples of kStraightStep, with every cell cheaper than
    // the bound already final; stopping at a bound leaves every cell cheaper than it exact.
    WavefrontOptions asked;
    asked.record_parents = trial % 2 == 1;
    const uint64_t stop_at = std::uniform_int_distribution<uint32_t>(0, 30000)(rng);
    const auto valid_sources = std::count_if(sources.begin(), sources.end(), [&](const auto& s) {
      return s.cell >= 0 && s.cell < g.size() && penalty[static_cast<size_t>(s.cell)] != kBlocked;
    });
    uint64_t last = 0, stopped_at = 0;
    int calls = 0;
    asked.stop_before = [&](uint64_t bound) {
      EXPECT_EQ(bound % kStraightStep, 0u) << what;
      EXPECT_TRUE(calls == 0 || bound > last) << what;
      for (int i = 0; i < g.size(); ++i)
        if (ref.cost[i] < bound) {
          EXPECT_EQ(r.cost[i], ref.cost[i]) << what << " cell " << i;
          if (valid_sources > 1) {  // while running: the source's position in the list
            EXPECT_EQ(sources[static_cast<size_t>(r.label[i])].label, ref.label[i]) << what;
          }
        }
      last = bound;
      ++calls;
      stopped_at = bound;
      return bound >= stop_at;
    };
    wavefront.compute(sources, asked, &r);
    if (stopped_at >= stop_at && stopped_at > 0) {
      ExpectEarlyStopExact(ref, r, static_cast<uint32_t>(stopped_at - 1), what + " stop_before");
      stopped_by_check += 1;
    }
  }
  EXPECT_GT(cut_by_bounds, 50);  // settle_bounds did stop waves early
  EXPECT_GT(stopped_by_check, 50);  // stop_before did stop waves early
}

// Without labels and parents several sources run as one wave (no owner tracked): the costs are
// the reference's, in full (FullWaveMatchesTheReferenceExactly) and after early stops, with odd
// initial costs too (MinPos's team wave offsets sources by 1 to break ties by robot id).
TEST(WavefrontReference, SeveralSourcesWithoutLabelsOrParentsStopEarlyExactly) {
  std::mt19937 rng(16);
  Wavefront wavefront;
  WavefrontResult r;
  int several = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const GridGeometry g = RandomGeometry(rng);
    const std::vector<uint16_t> penalty = RandomPenalty(g, rng);
    std::vector<WavefrontSource> sources = RandomSources(g, rng);
    for (WavefrontSource& s : sources) s.initial_cost += static_cast<uint32_t>(rng() % 2);
    const Reference ref = Dijkstra(g, penalty, sources);
    wavefront.setGrid(g, penalty);
    several += sources.size() > 1;
    WavefrontOptions stop;
    stop.record_labels = false;
    stop.record_parents = false;
    uint32_t bound = 0;
    std::uniform_int_distribution<int> cell(0, g.size() - 1);
    for (int k = 0; k < 5; ++k) {
      stop.settle_cells.push_back(cell(rng));
      stop.settle_bounds.push_back(std::uniform_int_distribution<uint32_t>(0, 20000)(rng));
      const int c = stop.settle_cells.back();
      if (ref.cost[c] != kUnreached)
        bound = std::max(bound, std::min(ref.cost[c], stop.settle_bounds.back()));
    }
    wavefront.recompute(sources, stop, &r);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_TRUE(r.label.empty() && r.parent.empty()) << what;
    for (int i = 0; i < g.size(); ++i) {
      if (ref.cost[i] <= bound) {
        ASSERT_EQ(r.cost[i], ref.cost[i]) << what << " cell " << i;
      }
      ASSERT_TRUE(r.cost[i] == ref.cost[i] || r.cost[i] == kUnreached) << what << " cell " << i;
    }
  }
  EXPECT_GT(several, 100);
}

// recompute() into one result, wave after wave (early stops, labels, parents on and off, grids
// of several sizes), gives what compute() gives into a fresh result each time.
TEST(WavefrontReference, RecomputeEqualsComputeWaveAfterWave) {
  std::mt19937 rng(15);
  Wavefront incremental, fresh;
  WavefrontResult reused;
  int resets_by_cell = 0;
  for (int grid = 0; grid < 40; ++grid) {
    const GridGeometry g = RandomGeometry(rng);
    const std::vector<uint16_t> penalty = RandomPenalty(g, rng);
    incremental.setGrid(g, penalty);
    fresh.setGrid(g, penalty);
    std::uniform_int_distribution<int> cell(0, g.size() - 1);
    for (int wave = 0; wave < 8; ++wave) {
      const std::vector<WavefrontSource> sources = RandomSources(g, rng);
      WavefrontOptions o;
      o.record_parents = rng() % 2 == 0;
      o.record_order = rng() % 2 == 0;
      o.record_labels = rng() % 3 != 0;
      if (rng() % 2 == 0) o.max_cost = std::uniform_int_distribution<uint32_t>(0, 20000)(rng);
      if (rng() % 2 == 0)
        for (int k = 0; k < 3; ++k) {
          o.settle_cells.push_back(cell(rng));
          o.settle_bounds.push_back(std::uniform_int_distribution<uint32_t>(0, 20000)(rng));
        }
      resets_by_cell += !reused.settled.empty() && reused.cost.size() == static_cast<size_t>(g.size());
      incremental.recompute(sources, o, &reused);
      WavefrontResult expected;
      fresh.compute(sources, o, &expected);
      const std::string what = "grid " + std::to_string(grid) + " wave " + std::to_string(wave);
      ASSERT_EQ(reused.cost, expected.cost) << what;
      ASSERT_EQ(reused.label, expected.label) << what;
      ASSERT_EQ(reused.parent, expected.parent) << what;
      ASSERT_EQ(reused.order, expected.order) << what;
      std::vector<int> settled = reused.settled;
      std::sort(settled.begin(), settled.end());
      std::vector<int> reached;
      for (int i = 0; i < g.size(); ++i)
        if (expected.reached(i)) reached.push_back(i);
      // Listed: every settled cell; not listed: more than 1/16 of the grid (or none).
      if (!settled.empty()) {
        ASSERT_EQ(settled, reached) << what;
      } else {
        ASSERT_TRUE(reached.empty() || reached.size() > static_cast<size_t>(g.size()) / 16) << what;
      }
    }
  }
  EXPECT_GT(resets_by_cell, 50);  // of 320 waves: the others reset the whole grid
}

// markReachable marks exactly the cells a full wave reaches.
TEST(WavefrontReference, MarkReachableIsWhatTheWaveReaches) {
  std::mt19937 rng(14);
  Wavefront wavefront;
  std::vector<uint8_t> reachable;
  for (int trial = 0; trial < 300; ++trial) {
    const GridGeometry g = RandomGeometry(rng);
    const std::vector<uint16_t> penalty = RandomPenalty(g, rng);
    const int start = std::uniform_int_distribution<int>(-1, g.size())(rng);
    wavefront.setGrid(g, penalty);
    const int count = wavefront.markReachable(start, &reachable);
    const Reference ref = Dijkstra(g, penalty, {{start, 0, 0}});
    ASSERT_EQ(reachable.size(), static_cast<size_t>(g.size()));
    int expected = 0;
    for (int i = 0; i < g.size(); ++i) {
      ASSERT_EQ(reachable[i] != 0, ref.cost[i] != kUnreached) << "trial " << trial << " cell " << i;
      expected += ref.cost[i] != kUnreached;
    }
    ASSERT_EQ(count, expected) << "trial " << trial;
  }
}

TEST(WavefrontReference, SettleCellsStopTheWaveEarly) {
  GridGeometry g;
  g.width = g.height = 200;
  const std::vector<uint16_t> penalty(static_cast<size_t>(g.size()), 0);
  WavefrontOptions options;
  options.settle_cells = {g.index(10, 0), g.index(0, 20)};
  const WavefrontResult r = ComputeWavefront(g, penalty, {{0, 0, 0}}, options);
  EXPECT_EQ(r.cost[g.index(0, 20)], 20 * kStraightStep);
  EXPECT_EQ(r.cost[g.index(10, 0)], 10 * kStraightStep);
  EXPECT_FALSE(r.reached(g.index(199, 199)));
  EXPECT_LT(r.order.size(), 1000u);  // a quarter disc of radius ~21 cells, not 40000 cells
}

}  // namespace
}  // namespace coop_explore
