#ifndef COOP_EXPLORE_COMMON_WAVEFRONT_H_
#define COOP_EXPLORE_COMMON_WAVEFRONT_H_

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "coop_explore/common/grid.h"

namespace coop_explore {

// The wavefront primitive that serves the planner and every exploration strategy: a multi-source
// Dijkstra over a grid, 8-connected, with Euclidean step lengths weighted by a per-cell penalty.
//
// Costs are integers, so the search is exact (no float ties):
//   step cost into cell n = round(L * (kPenaltyScale + penalty[n]) / kPenaltyScale),
//   L = kStraightStep for the 4 axis neighbours, kDiagonalStep for the 4 diagonal ones.
// With all penalties 0 a cost divided by kStraightStep is the travel distance in cells.
// Diagonal steps may not cut a blocked corner (both axis neighbours must be passable).
//
// Each source carries a label. A cell's cost is its least cost from any source (initial cost +
// path cost). A cell belongs to the source, among those reaching it at that least cost, that comes
// first in the `sources` list; waves do not pass through cells that belong to another source.
// With one source per robot this is MultiWave (each cell belongs to the robot closest to it by
// travel, equal travel: the one listed first); with one source it is a plain distance map. Several
// sources on one cell: the smaller initial cost wins, then the one listed first.
// The recorded parent of a cell is, among its neighbours that lie on a least-cost path from the
// cell's source (neighbour cost + step == cell cost, same source), the one of smallest index.
// All of this is fixed by the inputs alone (no dependence on queue order), so a textbook
// Dijkstra over (cost, source position) pairs gives the same results.
constexpr uint16_t kBlocked = std::numeric_limits<uint16_t>::max();
constexpr uint32_t kUnreached = std::numeric_limits<uint32_t>::max();
constexpr uint32_t kStraightStep = 1000;
constexpr uint32_t kDiagonalStep = 1414;  // 1000 * sqrt(2), error 1.5e-5
constexpr uint32_t kPenaltyScale = 100;   // penalty 100 doubles a cell's step cost
constexpr uint16_t kMaxPenalty = 1000;    // larger penalties (but kBlocked) are clamped

// The step cost into a cell of penalty `penalty` along a step of `length` (kStraightStep or
// kDiagonalStep): the one formula the wavefront and every search on its cost model use.
inline uint32_t WavefrontStepCost(uint32_t length, uint16_t penalty) {
  const uint32_t p = penalty < kMaxPenalty ? penalty : kMaxPenalty;
  return (length * (kPenaltyScale + p) + kPenaltyScale / 2) / kPenaltyScale;
}

struct WavefrontSource {
  int cell = -1;               // index in the grid; sources outside it or on blocked cells are skipped
  int label = 0;               // e.g. the robot id
  uint32_t initial_cost = 0;
};

struct WavefrontOptions {
  // Cells whose cost would exceed this are not settled.
  uint32_t max_cost = kUnreached - 1;
  // Stop once this cell is settled (-1: settle everything reachable).
  int stop_cell = -1;
  // A* towards this cell (-1: none; one source only, else ignored): the wave settles cells in
  // the order of cost + 90-93 % of the octile distance to it (a consistent heuristic, so
  // every settled cell has its exact cost and parent, as above) and stops once it is settled; the
  // cells it settles are those of cost + heuristic below the goal's (to a tenth of a cell), a
  // small part of the grid where the way to the goal is direct. Where the goal is not reached it
  // settles every reachable cell, as without it. With it, stop_cell and record_order are
  // ignored and settle_bounds and stop_before never consulted (their bounds are on the cost).
  int goal_cell = -1;
  // A* towards a region (goal_cell -1, one source only, settle_cells not empty; else ignored):
  // as towards goal_cell, with the octile distance to the nearest cell of this box, and the wave
  // stops once every settle cell is settled (each with its exact cost). For several cells at
  // once that lie in or near the box: a wave from a teammate's target to the frontier cells a
  // strategy still needs settles little beyond the ellipse between the two.
  struct CellBox {
    int min_x = 0, min_y = 0, max_x = -1, max_y = -1;  // cell coordinates, inclusive
    bool empty() const { return max_x < min_x || max_y < min_y; }
  };
  CellBox goal_box;
  // Stop once every one of these cells is settled (cells outside the grid or never reached do not
  // hold the wave up: it then ends as without them). Empty: no such stop.
  std::vector<int> settle_cells;
  // Empty, or one bound per settle_cells entry: the wave need not settle settle_cells[k] beyond
  // settle_bounds[k], so the stop above also counts a cell as done once the wave has settled
  // every cell of cost <= its bound without reaching it (its cost is then > the bound).
  std::vector<uint32_t> settle_bounds;
  // Empty, or asked before the wave settles the cells of cost >= `bound` (a multiple of
  // kStraightStep), when every cell of cost < bound is settled: their result entries are final
  // (cost, parent and, with several valid sources, label as the position in `sources` while the
  // wave runs); those of other cells may be tentative (cost >= bound tells them). Returning true
  // stops the wave there: for a caller that knows its answer early (branch and bound).
  std::function<bool(uint64_t bound)> stop_before;
  // Remember each cell's parent (for ExtractPath); off saves memory and time.
  bool record_parents = true;
  // Fill WavefrontResult::order; off saves time (a sort per cost bucket).
  bool record_order = true;
  // Fill WavefrontResult::label; off leaves it empty and saves a pass over the grid. Off with
  // record_parents off and several sources: the costs alone (the least over the sources), at
  // the cost of a one-source wave (no owner is tracked while running).
  bool record_labels = true;
};

// After an early stop (stop_cell, settle_cells, max_cost, stop_before) every cell whose cost is at
// most the cost of the last cell the stop waited for (or max_cost; with settle_bounds: the largest
// min(cost, bound) over the settle cells; with stop_before: every cell of cost < its bound) is
// settled with its exact cost and label; cells a little beyond may be settled too; all others
// read kUnreached / -1.
struct WavefrontResult {
  GridGeometry geometry;
  std::vector<uint32_t> cost;   // kUnreached where no wave arrived
  std::vector<int32_t> label;   // label of the settling source, -1 if unreached (empty if not
                                // recorded)
  std::vector<int32_t> parent;  // predecessor cell, -1 at sources (empty if not recorded)
  std::vector<int> order;       // settled cells by increasing cost, equal cost by increasing
                                // index (empty if not recorded)
  // The settled cells in the order the wave settled them, filled by Wavefront::recompute() only
  // (empty after compute(), and when the wave settled over 1/16 of a large grid: one pass over
  // the grid is then cheaper): what the next recompute() into this result resets.
  std::vector<int> settled;

  bool reached(int cell) const { return cost[static_cast<size_t>(cell)] != kUnreached; }
  // Travel distance in metres along the grid with penalties removed is not stored; this converts
  // a cost to metres as if all penalties on the way were 0 (exact for unpenalised paths).
  double costToMetres(uint32_t c) const {
    return static_cast<double>(c) / kStraightStep * geometry.resolution_m;
  }
};

// A reusable wavefront workspace: setGrid() prepares one penalty grid (a compact copy with the
// grid border marked, so the inner loop needs no bounds checks), compute() runs waves on it, as
// many as needed, reusing its buckets and the result's buffers (a decision that runs five waves
// on a 1.6M-cell map allocates nothing after the first one).
//
// The queue is a ring of buckets kStraightStep wide: no step is cheaper than kStraightStep, so
// every cell in the lowest bucket already has its final cost and labels and parents follow the
// order-free rules above; ties never depend on the processing order.
// Not thread-safe (one per thread); movable, not copyable (the buffers are large).
class Wavefront {
 public:
  Wavefront();
  Wavefront(const Wavefront&) = delete;
  Wavefront& operator=(const Wavefront&) = delete;
  Wavefront(Wavefront&&) = default;
  Wavefront& operator=(Wavefront&&) = default;

  // Prepares `penalty` (one entry per cell of `geometry`, kBlocked = impassable) for compute().
  // Precondition (asserted): penalty.size() == geometry.size().
  void setGrid(const GridGeometry& geometry, const std::vector<uint16_t>& penalty);
  const GridGeometry& geometry() const { return geometry_; }

  // Runs the wave on the grid of the last setGrid() into *result (its vectors are resized and
  // overwritten, their capacity reused).
  void compute(const std::vector<WavefrontSource>& sources, const WavefrontOptions& options,
               WavefrontResult* result);
  // The same result as compute(), for waves that stop early on a large grid: when *result holds
  // the last recompute() into it on a grid of the same geometry, only the cells that wave settled
  // are reset (result->settled, if it settled under 1/16 of a large grid), not the whole grid,
  // and labels are mapped at the settled cells only, so a small wave costs what it settles. Precondition (unchecked): nothing but recompute()
  // wrote into *result since its last recompute() (any other writer: call compute() first).
  void recompute(const std::vector<WavefrontSource>& sources, const WavefrontOptions& options,
                 WavefrontResult* result);

  // Sets (*reachable)[i] = 1 for every cell a wave from `cell` reaches with no bound and 0 for
  // all others (resized to the grid), and returns their count: the passable cells 4-connected
  // to `cell` (a diagonal step needs both axis neighbours passable, so diagonals connect nothing
  // that axis steps do not). A blocked or outside `cell` reaches nothing. A search over the
  // grid's runs of passable cells per row (found once per setGrid()), not over cells: the cells
  // are touched only to mark them, far cheaper than the wave itself.
  int markReachable(int cell, std::vector<uint8_t>* reachable);

  // The cells from a source to `goal` (both included) along least costs, for a result of a wave
  // on this grid, with or without parents: from the goal, each step back goes to the neighbour of
  // smallest index whose cost plus the step is the cell's (the parent rule above, among the
  // settled cells). Empty if `goal` was not reached. For waves that skip recording parents (the
  // planner: parents cost a third of its wave) and need one path.
  std::vector<int> pathTo(const WavefrontResult& result, int goal) const;

 private:
  struct Entry {
    uint32_t cost;
    int32_t cell;
  };
  // Sorts one bucket's entries (costs in [base, base + kStraightStep)) by cost, then cell.
  void sortBucket(uint32_t base, Entry* begin, size_t count);
  void run(const std::vector<WavefrontSource>& sources, const WavefrontOptions& options,
           WavefrontResult* result, bool incremental);
  template <bool kMulti, bool kParents, bool kGoal = false>
  void run(const WavefrontOptions& options, WavefrontResult* result);

  GridGeometry geometry_;
  // Per cell: the clamped penalty (0..kMaxPenalty), | kBorderFlag on the grid border, | a flag on
  // settle cells while a wave runs, or kBlocked.
  std::vector<uint16_t> graph_;
  std::array<uint32_t, 1024> straight_cost_{};
  std::array<uint32_t, 1024> diagonal_cost_{};
  std::vector<std::vector<Entry>> ring_;  // bucket storage (its size is the capacity)
  std::vector<uint32_t> ring_size_;       // entries in use per bucket
  std::vector<Entry> sorted_;     // sortBucket's scratch
  std::vector<uint32_t> count_;   // sortBucket's scratch
  int settle_remaining_ = 0;
  // settle_bounds as (bound, cell), by increasing bound; next_bound_ the first not yet passed.
  std::vector<std::pair<uint32_t, int32_t>> bounds_;
  size_t next_bound_ = 0;
  // Gives up, before the bucket of costs from `base`, the settle cells whose bound is below it.
  void passBounds(uint64_t base);
  // markReachable's graph: the maximal runs of passable cells of each row, by row and then
  // column; row y's are runs_[row_first_run_[y] .. row_first_run_[y + 1]). Built on demand.
  struct Run {
    int32_t row;
    int32_t begin;  // first column
    int32_t end;    // one past the last column
  };
  void buildRuns();
  bool runs_ready_ = false;
  std::vector<Run> runs_;
  std::vector<int32_t> row_first_run_;
  std::vector<uint8_t> run_seen_;
  std::vector<int32_t> fill_stack_;  // markReachable's runs to visit
  bool stop_at_once_ = false;
  std::vector<int>* settled_ = nullptr;  // recompute(): where run<> lists the settled cells
  size_t settled_cap_ = 0;  // beyond this many the list is dropped (a full reset is cheaper)
  // Sources after validation: (initial cost, position in the sources list, cell, label).
  struct Start {
    uint32_t cost;
    int32_t position;
    int32_t cell;
    int32_t label;
  };
  std::vector<Start> starts_;
};

// Runs the wave once (a temporary Wavefront). `penalty` has one entry per cell of `geometry`
// (kBlocked = impassable). Precondition (asserted): penalty.size() == geometry.size().
WavefrontResult ComputeWavefront(const GridGeometry& geometry, const std::vector<uint16_t>& penalty,
                                 const std::vector<WavefrontSource>& sources,
                                 const WavefrontOptions& options = {});

// The cells from the settling source to `goal` (both included), following recorded parents.
// Empty if `goal` was not reached or parents were not recorded.
std::vector<int> ExtractPath(const WavefrontResult& result, int goal);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_WAVEFRONT_H_
