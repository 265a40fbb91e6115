#include "coop_explore/common/wavefront.h"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <cstring>

namespace coop_explore {
namespace {

// The prepared grid: a passable cell holds its clamped penalty, with kBorderFlag set on the grid
// border (the only cells whose neighbours need a bounds check).
constexpr uint16_t kBorderFlag = 0x4000;
// Set on the settle_cells not yet settled while a wave runs (the wave reads the cell's entry
// anyway), cleared again before compute() returns.
constexpr uint16_t kSettleFlag = 0x2000;
constexpr uint16_t kPenaltyMask = 0x03ff;  // kMaxPenalty < 1024
static_assert(kMaxPenalty <= kPenaltyMask, "clamped penalties must fit the mask");
// Buckets of kStraightStep: no step is cheaper, so a bucket's cells cannot improve each other.
// The ring must span the dearest step: 15554 / 1000 -> 16 buckets ahead; 32 leaves room.
constexpr size_t kRingSize = 32;
constexpr size_t kRingMask = kRingSize - 1;
constexpr uint32_t kFeedAhead = 16;
// Towards a goal (WavefrontOptions::goal_cell) the buckets hold cost + heuristic, the heuristic
// at a cell dx, dy cells from the goal being kGoalMajorWeight * max(dx, dy) + kGoalMinorWeight *
// min(dx, dy): the octile distance (1000 * max + 414 * min) less kGoalBucket per cell of the
// larger offset. An axis step changes it by at most kGoalMajorWeight, a diagonal by at most
// kGoalMajorWeight + kGoalMinorWeight, each a step's length less kGoalBucket, so cost +
// heuristic grows by at least kGoalBucket per step (consistent, hence exact, and admissible):
// buckets kGoalBucket wide cannot improve each other. The narrower the buckets, the nearer the
// octile distance and the fewer cells settled (100: 93 % of it on a diagonal, 90 % along an
// axis); the full octile distance would need one-key buckets (a heap's order), as a step
// straight towards the goal would add nothing.
constexpr uint32_t kGoalBucket = 100;
constexpr uint32_t kGoalMajorWeight = kStraightStep - kGoalBucket;
constexpr uint32_t kGoalMinorWeight = kDiagonalStep - kStraightStep;
static_assert(kGoalMinorWeight <= kGoalMajorWeight, "the heuristic's bound per step assumes this");
// The ring must span the dearest step plus the heuristic's change over it, in buckets.
constexpr size_t kGoalRingSize = 256;
constexpr size_t kGoalRingMask = kGoalRingSize - 1;
static_assert(((kDiagonalStep * (kPenaltyScale + kMaxPenalty) + kPenaltyScale / 2) / kPenaltyScale +
               kGoalMajorWeight + kGoalMinorWeight) / kGoalBucket + 2 < kGoalRingSize,
              "the goal ring must span the dearest step plus the heuristic's change");
// On grids larger than the caches the wave prefetches the rows of the entry this many places ahead
// in the bucket (2, 4 and 8 tried: 4 is 4-19 % faster than none, 8 no faster; on a grid that
// fits in L2 the wave is no faster per cell, so the rest of its cost is the relaxations).
constexpr size_t kPrefetchAhead = 4;
// Queued costs lie within kFeedAhead buckets of the current one (sources are fed that far ahead).
static_assert((kDiagonalStep * (kPenaltyScale + kMaxPenalty) + kPenaltyScale / 2) / kPenaltyScale /
                      kStraightStep + 1 <= kFeedAhead && kFeedAhead < kRingSize,
              "the bucket ring must span the dearest step");

// All ones for a blocked cell, else 0: OR-ed into a step's candidate cost it makes the step
// kUnreached (no improvement) without a branch.
inline uint32_t Unless(uint16_t p) { return p == kBlocked ? kUnreached : 0u; }

}  // namespace

Wavefront::Wavefront() : ring_(kGoalRingSize), ring_size_(kGoalRingSize, 0) {
  for (uint16_t p = 0; p < straight_cost_.size(); ++p) {
    straight_cost_[p] = WavefrontStepCost(kStraightStep, p);
    diagonal_cost_[p] = WavefrontStepCost(kDiagonalStep, p);
  }
}

void Wavefront::setGrid(const GridGeometry& geometry, const std::vector<uint16_t>& penalty) {
  assert(penalty.size() == static_cast<size_t>(geometry.size()));
  geometry_ = geometry;
  runs_ready_ = false;
  const int width = geometry.width, height = geometry.height;
  const size_t n = static_cast<size_t>(geometry.size());
  graph_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint16_t p = penalty[i];
    graph_[i] = p == kBlocked ? kBlocked : std::min<uint16_t>(p, kMaxPenalty);
  }
  const auto mark = [this](size_t i) {
    if (graph_[i] != kBlocked) graph_[i] |= kBorderFlag;
  };
  for (int x = 0; x < width; ++x) {
    mark(static_cast<size_t>(x));
    mark(static_cast<size_t>(height - 1) * width + x);
  }
  for (int y = 0; y < height; ++y) {
    mark(static_cast<size_t>(y) * width);
    mark(static_cast<size_t>(y) * width + width - 1);
  }
}

void Wavefront::compute(const std::vector<WavefrontSource>& sources, const WavefrontOptions& options,
                        WavefrontResult* result) {
  run(sources, options, result, false);
}

void Wavefront::recompute(const std::vector<WavefrontSource>& sources,
                          const WavefrontOptions& options, WavefrontResult* result) {
  run(sources, options, result, true);
}

void Wavefront::run(const std::vector<WavefrontSource>& sources, const WavefrontOptions& options,
                    WavefrontResult* result, bool incremental) {
  const size_t n = graph_.size();
  // Incremental: every entry but those of the previous wave's settled cells already reads
  // kUnreached / -1 (the early-stop clean-up resets the tentative ones).
  const bool reuse = incremental && !result->settled.empty() && result->geometry == geometry_ &&
                     result->cost.size() == n;
  const auto reset = [&](auto& values, auto unset) {
    if (reuse && values.size() == n) {
      for (const int cell : result->settled) values[static_cast<size_t>(cell)] = unset;
    } else {
      values.assign(n, unset);
    }
  };
  result->geometry = geometry_;
  reset(result->cost, kUnreached);
  if (options.record_parents)
    reset(result->parent, -1);
  else
    result->parent.clear();
  // Labels: reset below where they are used (several sources, or one with record_labels).
  if (reuse && result->label.size() == n)
    for (const int cell : result->settled) result->label[static_cast<size_t>(cell)] = -1;
  else
    result->label.clear();
  result->order.clear();
  result->settled.clear();
  settled_ = incremental ? &result->settled : nullptr;
  settled_cap_ = std::max<size_t>(n / 16, 1024);

  starts_.clear();
  for (size_t i = 0; i < sources.size(); ++i) {
    const WavefrontSource& s = sources[i];
    if (s.cell < 0 || static_cast<size_t>(s.cell) >= n || graph_[s.cell] == kBlocked ||
        s.initial_cost > options.max_cost)
      continue;
    starts_.push_back({s.initial_cost, static_cast<int32_t>(i), s.cell, s.label});
  }
  // Several sources: `label` tracks the owners while running (the parents' tie rule needs them
  // too); with neither labels nor parents asked for, the wave is one from a virtual source
  // joined to them all, which leaves the costs the same and skips the label array. One source:
  // labels filled at the end.
  const bool multi =
      starts_.size() > 1 && (options.record_labels || options.record_parents);
  if ((multi || options.record_labels) && result->label.size() != n) result->label.assign(n, -1);
  if (!starts_.empty()) {
    std::sort(starts_.begin(), starts_.end(), [](const Start& a, const Start& b) {
      return a.cost != b.cost ? a.cost < b.cost : a.position < b.position;
    });
    settle_remaining_ = 0;
    for (const int cell : options.settle_cells)
      if (cell >= 0 && static_cast<size_t>(cell) < n && graph_[cell] != kBlocked &&
          !(graph_[cell] & kSettleFlag)) {
        graph_[cell] |= kSettleFlag;
        ++settle_remaining_;
      }
    bounds_.clear();
    next_bound_ = 0;
    if (!options.settle_bounds.empty()) {
      assert(options.settle_bounds.size() == options.settle_cells.size());
      for (size_t k = 0; k < options.settle_cells.size(); ++k) {
        const int cell = options.settle_cells[k];
        if (cell >= 0 && static_cast<size_t>(cell) < n && graph_[cell] != kBlocked &&
            (graph_[cell] & kSettleFlag))
          bounds_.emplace_back(options.settle_bounds[k], cell);
      }
      // A cell listed twice is waited for up to the larger of its bounds.
      std::sort(bounds_.begin(), bounds_.end(), [](const auto& a, const auto& b) {
        return a.second != b.second ? a.second < b.second : a.first > b.first;
      });
      bounds_.erase(std::unique(bounds_.begin(), bounds_.end(),
                                [](const auto& a, const auto& b) { return a.second == b.second; }),
                    bounds_.end());
      std::sort(bounds_.begin(), bounds_.end());
    }
    stop_at_once_ = !options.settle_cells.empty() && settle_remaining_ == 0;
    const bool towards_goal =
        starts_.size() == 1 &&
        ((options.goal_cell >= 0 && static_cast<size_t>(options.goal_cell) < n) ||
         (options.goal_cell < 0 && !options.goal_box.empty() && !options.settle_cells.empty()));
    if (towards_goal)
      options.record_parents ? run<false, true, true>(options, result) : run<false, false, true>(options, result);
    else if (multi)
      options.record_parents ? run<true, true>(options, result) : run<true, false>(options, result);
    else
      options.record_parents ? run<false, true>(options, result) : run<false, false>(options, result);
    for (const int cell : options.settle_cells)
      if (cell >= 0 && static_cast<size_t>(cell) < n && graph_[cell] != kBlocked)
        graph_[cell] &= static_cast<uint16_t>(~kSettleFlag);
  }

  // Whether result->settled lists every settled cell (recompute(), unless the wave grew large).
  const bool listed = settled_ != nullptr;
  if (!options.record_labels) {
    result->label.clear();
  } else if (multi) {  // the wave ran on source positions: back to the sources' labels
    const auto relabel = [&](int32_t& l) {
      if (l >= 0) l = sources[static_cast<size_t>(l)].label;
    };
    if (listed)
      for (const int cell : result->settled) relabel(result->label[static_cast<size_t>(cell)]);
    else
      for (int32_t& l : result->label) relabel(l);
  } else if (!starts_.empty()) {  // one source: its label wherever it arrived
    const int32_t l = starts_.front().label;
    int32_t* const label = result->label.data();
    if (listed) {
      for (const int cell : result->settled) label[cell] = l;
    } else {
      const uint32_t* const cost = result->cost.data();
      for (size_t i = 0; i < n; ++i) label[i] = cost[i] != kUnreached ? l : -1;
    }
  }
  settled_ = nullptr;
}

void Wavefront::sortBucket(uint32_t base, Entry* begin, size_t m) {
  const auto by_cost_then_cell = [](const Entry& a, const Entry& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.cell < b.cell;
  };
  const auto insertion_sort = [&](Entry* first, Entry* last) {
    for (Entry* i = first + 1; i < last; ++i)
      for (Entry* j = i; j > first && by_cost_then_cell(*j, *(j - 1)); --j) std::swap(*j, *(j - 1));
  };
  if (m <= 32) {
    insertion_sort(begin, begin + m);
    return;
  }
  // Counting sort on cost - base (< kStraightStep), then each run of equal cost by cell.
  count_.assign(kStraightStep + 1, 0);
  for (size_t i = 0; i < m; ++i) ++count_[begin[i].cost - base + 1];
  for (size_t k = 1; k <= kStraightStep; ++k) count_[k] += count_[k - 1];
  sorted_.resize(m);
  for (size_t i = 0; i < m; ++i) sorted_[count_[begin[i].cost - base]++] = begin[i];
  for (size_t i = 0; i < m;) {
    size_t j = i + 1;
    while (j < m && sorted_[j].cost == sorted_[i].cost) ++j;
    if (j - i <= 16)
      insertion_sort(sorted_.data() + i, sorted_.data() + j);
    else
      std::sort(sorted_.begin() + i, sorted_.begin() + j, by_cost_then_cell);
    i = j;
  }
  std::copy(sorted_.begin(), sorted_.end(), begin);
}

void Wavefront::passBounds(uint64_t base) {
  // Every cell of cost < base is settled: a settle cell still waiting with a bound below base
  // costs more than its bound, so the wave need not wait for it.
  for (; next_bound_ < bounds_.size() && bounds_[next_bound_].first < base; ++next_bound_) {
    const int cell = bounds_[next_bound_].second;
    if (graph_[cell] & kSettleFlag) {
      graph_[cell] &= static_cast<uint16_t>(~kSettleFlag);
      --settle_remaining_;
    }
  }
}

void Wavefront::buildRuns() {
  const int width = geometry_.width, height = geometry_.height;
  runs_.clear();
  row_first_run_.assign(static_cast<size_t>(height) + 1, 0);
  // Four cells per 64-bit word where possible: all blocked (every lane 0xffff) or none (no lane
  // 0xffff) skips the word at once; most of a map is long stretches of one or the other.
  constexpr uint64_t kOnes = 0x0001000100010001ull, kHighs = 0x8000800080008000ull;
  const auto word_at = [](const uint16_t* p) {
    uint64_t word;
    std::memcpy(&word, p, sizeof(word));
    return word;
  };
  const auto any_blocked = [&](uint64_t word) {
    const uint64_t inverted = ~word;  // a blocked lane is 0 here
    return ((inverted - kOnes) & ~inverted & kHighs) != 0;
  };
  for (int y = 0; y < height; ++y) {
    row_first_run_[static_cast<size_t>(y)] = static_cast<int32_t>(runs_.size());
    const uint16_t* const row = graph_.data() + static_cast<size_t>(y) * width;
    int x = 0;
    while (x < width) {
      while (x + 4 <= width && word_at(row + x) == ~uint64_t{0}) x += 4;
      while (x < width && row[x] == kBlocked) ++x;
      if (x == width) break;
      const int begin = x;
      while (x + 4 <= width && !any_blocked(word_at(row + x))) x += 4;
      while (x < width && row[x] != kBlocked) ++x;
      runs_.push_back({y, begin, x});
    }
  }
  row_first_run_[static_cast<size_t>(height)] = static_cast<int32_t>(runs_.size());
  runs_ready_ = true;
}

int Wavefront::markReachable(int cell, std::vector<uint8_t>* reachable) {
  const int width = geometry_.width, height = geometry_.height;
  reachable->assign(graph_.size(), 0);
  if (cell < 0 || static_cast<size_t>(cell) >= graph_.size() || graph_[cell] == kBlocked) return 0;
  if (!runs_ready_) buildRuns();
  const auto row_runs = [this](int y) {
    return std::make_pair(runs_.begin() + row_first_run_[static_cast<size_t>(y)],
                          runs_.begin() + row_first_run_[static_cast<size_t>(y) + 1]);
  };
  // The run holding `cell`: the last of its row that begins at or before it.
  const int cy = cell / width, cx = cell % width;
  const auto [first, last] = row_runs(cy);
  const auto holder = std::upper_bound(first, last, cx, [](int x, const Run& r) { return x < r.begin; }) - 1;
  run_seen_.assign(runs_.size(), 0);
  uint8_t* const mark = reachable->data();
  int count = 0;
  fill_stack_.assign(1, static_cast<int32_t>(holder - runs_.begin()));
  run_seen_[static_cast<size_t>(fill_stack_.back())] = 1;
  while (!fill_stack_.empty()) {
    const Run run = runs_[static_cast<size_t>(fill_stack_.back())];
    fill_stack_.pop_back();
    const size_t row_start = static_cast<size_t>(run.row) * width;
    std::fill(mark + row_start + run.begin, mark + row_start + run.end, uint8_t{1});
    count += run.end - run.begin;
    // 4-connected: the runs of the rows below and above that share a column with this one.
    for (const int y : {run.row - 1, run.row + 1}) {
      if (y < 0 || y >= height) continue;
      const auto [begin, end] = row_runs(y);
      for (auto it = std::upper_bound(begin, end, run.begin, [](int x, const Run& r) { return x < r.end; });
           it != end && it->begin < run.end; ++it) {
        const size_t index = static_cast<size_t>(it - runs_.begin());
        if (run_seen_[index]) continue;
        run_seen_[index] = 1;
        fill_stack_.push_back(static_cast<int32_t>(index));
      }
    }
  }
  return count;
}

template <bool kMulti, bool kParents, bool kGoal>
void Wavefront::run(const WavefrontOptions& options, WavefrontResult* result) {
  const int width = geometry_.width;
  constexpr uint32_t kBucketWidth = kGoal ? kGoalBucket : kStraightStep;
  constexpr size_t kMask = kGoal ? kGoalRingMask : kRingMask;
  // The goal as a box (goal_cell: a box of one cell); the heuristic's offsets are those to the
  // box's nearest cell, which change by at most one per step as those to a cell do.
  WavefrontOptions::CellBox box = options.goal_box;
  if (kGoal && options.goal_cell >= 0)
    box = {options.goal_cell % width, options.goal_cell / width, options.goal_cell % width,
           options.goal_cell / width};
  const auto heuristic = [box](int x, int y) -> uint32_t {
    const uint32_t dx = static_cast<uint32_t>(x < box.min_x   ? box.min_x - x
                                              : x > box.max_x ? x - box.max_x
                                                              : 0);
    const uint32_t dy = static_cast<uint32_t>(y < box.min_y   ? box.min_y - y
                                              : y > box.max_y ? y - box.max_y
                                                              : 0);
    return dx > dy ? kGoalMajorWeight * dx + kGoalMinorWeight * dy : kGoalMajorWeight * dy + kGoalMinorWeight * dx;
  };
  uint32_t* const cost = result->cost.data();
  // Multi-source: the source's position in the list while running (it decides ties). One
  // source: not written here (compute() fills it).
  int32_t* const label = result->label.data();
  int32_t* const parent = kParents ? result->parent.data() : nullptr;
  // Towards a goal the buckets are not by cost: no order.
  std::vector<int>* const order = options.record_order && !kGoal ? &result->order : nullptr;
  const uint16_t* const graph = graph_.data();
  const size_t grid_cells = graph_.size();
  const uint32_t* const straight = straight_cost_.data();
  const uint32_t* const diagonal = diagonal_cost_.data();
  const uint32_t max_cost = options.max_cost;
  const int stop_cell = kGoal ? options.goal_cell : options.stop_cell;
  const std::function<bool(uint64_t)>& stop_before = options.stop_before;
  size_t pending = 0;
  std::vector<Entry>* const ring = ring_.data();
  uint32_t* const ring_size = ring_size_.data();

  // Appends (c, cell) to the bucket of c + h (h: the heuristic at `cell` towards a goal, else 0).
  const auto push = [&](uint32_t c, uint32_t h, int cell) {
    const size_t b = ((c + h) / kBucketWidth) & kMask;
    std::vector<Entry>& bucket = ring[b];
    if (ring_size[b] == bucket.size()) bucket.resize(2 * bucket.size() + 64);
    bucket[ring_size[b]] = {c, cell};
    ++ring_size[b];
    ++pending;
  };
  // The settled cell's coordinates, towards a goal.
  int cx = 0, cy = 0;
  // `owner`: the source position of the wave arriving (several sources); (dx, dy): the step from
  // the settled cell (for the heuristic at `next`, towards a goal: computed only on improvement).
  const auto relax = [&](int next, uint32_t candidate, int cell, int32_t owner, int dx, int dy) {
    uint32_t& t = cost[next];
    const auto h = [&]() -> uint32_t { return kGoal ? heuristic(cx + dx, cy + dy) : 0; };
    if (!kMulti && !kParents) {
      if (candidate < t) {
        t = candidate;
        push(candidate, h(), next);
      }
      return;
    }
    if (candidate < t) {
      t = candidate;
      if (kMulti) label[next] = owner;
      if (kParents) parent[next] = cell;
      push(candidate, h(), next);
    } else if (candidate == t && t != kUnreached) {
      // `next` lies in a later bucket, so it is not settled yet: the order-free tie rules.
      if (kMulti && owner < label[next]) {
        label[next] = owner;
        if (kParents) parent[next] = cell;
      } else if (kParents && (!kMulti || owner == label[next]) && cell < parent[next]) {
        parent[next] = cell;
      }
    }
  };
  const auto feed = [&](const Start& s) {
    uint32_t& t = cost[s.cell];
    if (s.cost < t) {
      t = s.cost;
      if (kMulti) label[s.cell] = s.position;
      if (kParents) parent[s.cell] = -1;
      push(s.cost, kGoal ? heuristic(s.cell % width, s.cell / width) : 0, s.cell);
    } else if (kMulti && s.cost == t && s.position < label[s.cell]) {
      label[s.cell] = s.position;
      if (kParents) parent[s.cell] = -1;
    }
  };

  size_t next_start = 0;
  const Start& first = starts_.front();
  uint32_t bucket = (first.cost + (kGoal ? heuristic(first.cell % width, first.cell / width) : 0)) / kBucketWidth;
  bool stop = false, bounded = false;
  while (true) {
    while (next_start < starts_.size() &&
           (kGoal || starts_[next_start].cost / kStraightStep <= bucket + kFeedAhead))
      feed(starts_[next_start++]);
    if (pending == 0) {
      if (next_start == starts_.size()) break;
      bucket = starts_[next_start].cost / kStraightStep;  // an empty ring jumps ahead
      continue;
    }
    if (!kGoal) {  // bounds on the cost (towards a goal the buckets hold cost + heuristic)
      if (static_cast<uint64_t>(bucket) * kStraightStep > max_cost) {
        bounded = true;
        break;
      }
      if (next_bound_ < bounds_.size()) {
        passBounds(static_cast<uint64_t>(bucket) * kStraightStep);
        if (settle_remaining_ == 0) break;
      }
      if (stop_before && stop_before(static_cast<uint64_t>(bucket) * kStraightStep)) break;
    }
    const size_t slot = bucket & kMask;
    const size_t count = ring_size[slot];
    if constexpr (!kGoal) {
      if (order != nullptr && count > 1) sortBucket(bucket * kStraightStep, ring[slot].data(), count);
    }
    // Relaxations from this bucket land in later ones, so its count does not change meanwhile.
    for (size_t i = 0; i < count; ++i) {
      if (i + kPrefetchAhead < count) {
        const int ahead = ring[slot][i + kPrefetchAhead].cell;
        if (ahead >= width && static_cast<size_t>(ahead + width) < grid_cells) {
          __builtin_prefetch(cost + ahead - width, 1);
          __builtin_prefetch(cost + ahead, 1);
          __builtin_prefetch(cost + ahead + width, 1);
          __builtin_prefetch(graph + ahead - width);
          __builtin_prefetch(graph + ahead + width);
        }
      }
      const Entry e = ring[slot][i];
      const int c = e.cell;
      if (cost[c] != e.cost) continue;  // stale: improved since
      if (e.cost > max_cost) {          // not settled
        cost[c] = kUnreached;
        if (kMulti) label[c] = -1;
        if (kParents) parent[c] = -1;
        bounded = true;
        continue;
      }
      if constexpr (!kGoal) {
        if (order != nullptr) order->push_back(c);
      }
      if (settled_ != nullptr) {
        // A wave that settles a good part of the grid is cheaper to reset in one pass.
        if (settled_->size() < settled_cap_) {
          settled_->push_back(c);
        } else {
          settled_->clear();
          settled_ = nullptr;
        }
      }
      if (c == stop_cell) stop = true;
      if (graph[c] & kSettleFlag) {  // a settle cell (never a blocked one)
        graph_[c] &= static_cast<uint16_t>(~kSettleFlag);
        if (--settle_remaining_ == 0) stop = true;
      }
      const uint32_t here = e.cost;
      const int32_t owner = kMulti ? label[c] : 0;
      // Towards a goal: the cell's coordinates, for the heuristic at its neighbours.
      if (kGoal) {
        cy = static_cast<int>(static_cast<uint32_t>(c) / static_cast<uint32_t>(width));
        cx = c - cy * width;
      }
      uint16_t pe, pw, pn, ps;
      if (!(graph[c] & kBorderFlag)) {
        pe = graph[c + 1];
        pw = graph[c - 1];
        pn = graph[c + width];
        ps = graph[c - width];
      } else {
        const int x = c % width, y = c / width;
        pe = x + 1 < width ? graph[c + 1] : kBlocked;
        pw = x > 0 ? graph[c - 1] : kBlocked;
        pn = y + 1 < geometry_.height ? graph[c + width] : kBlocked;
        ps = y > 0 ? graph[c - width] : kBlocked;
        if (pe == kBlocked && pw == kBlocked && pn == kBlocked && ps == kBlocked) continue;
        // Outside the grid there is no cell to relax: only passable axis neighbours are inside.
        if (pe != kBlocked) relax(c + 1, here + straight[pe & kPenaltyMask], c, owner, 1, 0);
        if (pw != kBlocked) relax(c - 1, here + straight[pw & kPenaltyMask], c, owner, -1, 0);
        if (pn != kBlocked) relax(c + width, here + straight[pn & kPenaltyMask], c, owner, 0, 1);
        if (ps != kBlocked) relax(c - width, here + straight[ps & kPenaltyMask], c, owner, 0, -1);
        const auto diagonal_step = [&](int next, int dx, int dy) {
          const uint16_t p = graph[next];
          if (p != kBlocked) relax(next, here + diagonal[p & kPenaltyMask], c, owner, dx, dy);
        };
        if (pe != kBlocked && pn != kBlocked) diagonal_step(c + width + 1, 1, 1);
        if (pe != kBlocked && ps != kBlocked) diagonal_step(c - width + 1, 1, -1);
        if (pw != kBlocked && pn != kBlocked) diagonal_step(c + width - 1, -1, 1);
        if (pw != kBlocked && ps != kBlocked) diagonal_step(c - width - 1, -1, -1);
        continue;
      }
      // Interior: no branch on blockedness. A step into a blocked cell, or a diagonal past a
      // blocked corner, gets candidate kUnreached, which improves nothing.
      const uint32_t be = Unless(pe), bw = Unless(pw), bn = Unless(pn), bs = Unless(ps);
      const uint16_t pne = graph[c + width + 1], pse = graph[c - width + 1];
      const uint16_t pnw = graph[c + width - 1], psw = graph[c - width - 1];
      relax(c + 1, (here + straight[pe & kPenaltyMask]) | be, c, owner, 1, 0);
      relax(c - 1, (here + straight[pw & kPenaltyMask]) | bw, c, owner, -1, 0);
      relax(c + width, (here + straight[pn & kPenaltyMask]) | bn, c, owner, 0, 1);
      relax(c - width, (here + straight[ps & kPenaltyMask]) | bs, c, owner, 0, -1);
      relax(c + width + 1, (here + diagonal[pne & kPenaltyMask]) | be | bn | Unless(pne), c, owner, 1, 1);
      relax(c - width + 1, (here + diagonal[pse & kPenaltyMask]) | be | bs | Unless(pse), c, owner, 1, -1);
      relax(c + width - 1, (here + diagonal[pnw & kPenaltyMask]) | bw | bn | Unless(pnw), c, owner, -1, 1);
      relax(c - width - 1, (here + diagonal[psw & kPenaltyMask]) | bw | bs | Unless(psw), c, owner, -1, -1);
    }
    pending -= count;
    ring_size[slot] = 0;
    if (stop || stop_at_once_) break;
    ++bucket;
  }
  if (pending > 0 || bounded) {
    // Stopped early: the cells still queued hold tentative values; only settled cells count.
    for (size_t b = 0; b <= kMask; ++b) {
      for (size_t i = 0; i < ring_size[b]; ++i) {
        const Entry& e = ring[b][i];
        if (cost[e.cell] == e.cost) {
          cost[e.cell] = kUnreached;
          if (kMulti) label[e.cell] = -1;
          if (kParents) parent[e.cell] = -1;
        }
      }
      ring_size[b] = 0;
    }
  }
}

WavefrontResult ComputeWavefront(const GridGeometry& geometry, const std::vector<uint16_t>& penalty,
                                 const std::vector<WavefrontSource>& sources,
                                 const WavefrontOptions& options) {
  Wavefront wavefront;
  wavefront.setGrid(geometry, penalty);
  WavefrontResult result;
  wavefront.compute(sources, options, &result);
  return result;
}

std::vector<int> Wavefront::pathTo(const WavefrontResult& result, int goal) const {
  std::vector<int> path;
  const int width = geometry_.width, height = geometry_.height;
  if (goal < 0 || static_cast<size_t>(goal) >= graph_.size() || result.cost.size() != graph_.size() ||
      !result.reached(goal))
    return path;
  const uint32_t* const cost = result.cost.data();
  const auto passable = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < width && y < height && graph_[static_cast<size_t>(y) * width + x] != kBlocked;
  };
  for (int cell = goal;;) {
    path.push_back(cell);
    const int x = cell % width, y = cell / width;
    const uint16_t p = graph_[static_cast<size_t>(cell)] & kPenaltyMask;
    int best = -1;
    // By increasing index: rows from below, columns from the left.
    for (int dy = -1; dy <= 1 && best < 0; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !passable(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (!passable(x + dx, y) || !passable(x, y + dy))) continue;
        const int from = cell + dy * width + dx;
        const uint32_t step = (dx != 0 && dy != 0 ? diagonal_cost_ : straight_cost_)[p];
        if (cost[from] != kUnreached && cost[from] + step == cost[cell]) {
          best = from;
          break;
        }
      }
    if (best < 0) break;  // a source (no cheaper neighbour leads here)
    cell = best;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<int> ExtractPath(const WavefrontResult& result, int goal) {
  std::vector<int> path;
  if (goal < 0 || static_cast<size_t>(goal) >= result.cost.size() || result.parent.empty() ||
      !result.reached(goal))
    return path;
  for (int cell = goal; cell >= 0; cell = result.parent[cell]) path.push_back(cell);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace coop_explore
