#include "coop_explore/common/wavefront.h"

#include <algorithm>
#include <cassert>

namespace coop_explore {
namespace {

// The prepared grid: a passable cell holds its clamped penalty, with kBorderFlag set on the grid
// border (the only cells whose neighbours need a bounds check).
constexpr uint16_t kBorderFlag = 0x4000;
constexpr uint16_t kPenaltyMask = 0x03ff;  // kMaxPenalty < 1024
static_assert(kMaxPenalty <= kPenaltyMask, "clamped penalties must fit the mask");
// Buckets of kStraightStep: no step is cheaper, so a bucket's cells cannot improve each other.
// The ring must span the dearest step: 15554 / 1000 -> 16 buckets ahead; 32 leaves room.
constexpr size_t kRingSize = 32;
constexpr size_t kRingMask = kRingSize - 1;
constexpr uint32_t kFeedAhead = 16;
// Queued costs lie within kFeedAhead buckets of the current one (sources are fed that far ahead).
static_assert((kDiagonalStep * (kPenaltyScale + kMaxPenalty) + kPenaltyScale / 2) / kPenaltyScale /
                      kStraightStep + 1 <= kFeedAhead && kFeedAhead < kRingSize,
              "the bucket ring must span the dearest step");

}  // namespace

Wavefront::Wavefront() : ring_(kRingSize) {
  for (uint16_t p = 0; p < straight_cost_.size(); ++p) {
    straight_cost_[p] = WavefrontStepCost(kStraightStep, p);
    diagonal_cost_[p] = WavefrontStepCost(kDiagonalStep, p);
  }
}

void Wavefront::setGrid(const GridGeometry& geometry, const std::vector<uint16_t>& penalty) {
  assert(penalty.size() == static_cast<size_t>(geometry.size()));
  geometry_ = geometry;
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
  if (settle_mark_.size() != n) settle_mark_.assign(n, 0);
}

void Wavefront::compute(const std::vector<WavefrontSource>& sources, const WavefrontOptions& options,
                        WavefrontResult* result) {
  const size_t n = graph_.size();
  result->geometry = geometry_;
  result->cost.assign(n, kUnreached);
  result->label.assign(n, -1);
  if (options.record_parents)
    result->parent.assign(n, -1);
  else
    result->parent.clear();
  result->order.clear();

  starts_.clear();
  for (size_t i = 0; i < sources.size(); ++i) {
    const WavefrontSource& s = sources[i];
    if (s.cell < 0 || static_cast<size_t>(s.cell) >= n || graph_[s.cell] == kBlocked ||
        s.initial_cost > options.max_cost)
      continue;
    starts_.push_back({s.initial_cost, static_cast<int32_t>(i), s.cell, s.label});
  }
  if (starts_.empty()) return;
  std::sort(starts_.begin(), starts_.end(), [](const Start& a, const Start& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.position < b.position;
  });

  settle_remaining_ = 0;
  for (const int cell : options.settle_cells)
    if (cell >= 0 && static_cast<size_t>(cell) < n && graph_[cell] != kBlocked &&
        !settle_mark_[cell]) {
      settle_mark_[cell] = 1;
      ++settle_remaining_;
    }
  stop_at_once_ = !options.settle_cells.empty() && settle_remaining_ == 0;

  const bool multi = starts_.size() > 1;
  if (multi)
    options.record_parents ? run<true, true>(options, result) : run<true, false>(options, result);
  else
    options.record_parents ? run<false, true>(options, result) : run<false, false>(options, result);

  for (const int cell : options.settle_cells)
    if (cell >= 0 && static_cast<size_t>(cell) < n) settle_mark_[cell] = 0;
  if (multi)  // the wave ran on source positions: back to the sources' labels
    for (int32_t& l : result->label)
      if (l >= 0) l = sources[static_cast<size_t>(l)].label;
}

void Wavefront::sortBucket(uint32_t base, std::vector<Entry>* entries) {
  const auto by_cost_then_cell = [](const Entry& a, const Entry& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.cell < b.cell;
  };
  const auto insertion_sort = [&](Entry* begin, Entry* end) {
    for (Entry* i = begin + 1; i < end; ++i)
      for (Entry* j = i; j > begin && by_cost_then_cell(*j, *(j - 1)); --j) std::swap(*j, *(j - 1));
  };
  Entry* const begin = entries->data();
  const size_t m = entries->size();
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
  entries->swap(sorted_);
}

template <bool kMulti, bool kParents>
void Wavefront::run(const WavefrontOptions& options, WavefrontResult* result) {
  const int width = geometry_.width;
  uint32_t* const cost = result->cost.data();
  // Multi-source: the source's position in the list while running (it decides ties).
  int32_t* const label = result->label.data();
  int32_t* const parent = kParents ? result->parent.data() : nullptr;
  std::vector<int>* const order = options.record_order ? &result->order : nullptr;
  const uint16_t* const graph = graph_.data();
  const uint32_t* const straight = straight_cost_.data();
  const uint32_t* const diagonal = diagonal_cost_.data();
  const uint32_t max_cost = options.max_cost;
  const int stop_cell = options.stop_cell;
  size_t pending = 0;

  const auto push = [&](uint32_t c, int cell) {
    ring_[(c / kStraightStep) & kRingMask].push_back({c, cell});
    ++pending;
  };
  // `owner`: the label (one source) or the source position (several) of the wave arriving.
  const auto relax = [&](int next, uint32_t candidate, int cell, int32_t owner) {
    uint32_t& t = cost[next];
    if (candidate < t) {
      t = candidate;
      label[next] = owner;
      if (kParents) parent[next] = cell;
      push(candidate, next);
    } else if ((kMulti || kParents) && candidate == t) {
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
    const int32_t owner = kMulti ? s.position : s.label;
    if (s.cost < t) {
      t = s.cost;
      label[s.cell] = owner;
      if (kParents) parent[s.cell] = -1;
      push(s.cost, s.cell);
    } else if (kMulti && s.cost == t && owner < label[s.cell]) {
      label[s.cell] = owner;
      if (kParents) parent[s.cell] = -1;
    }
  };

  size_t next_start = 0;
  uint32_t bucket = starts_.front().cost / kStraightStep;
  bool stop = false, bounded = false;
  while (true) {
    while (next_start < starts_.size() && starts_[next_start].cost / kStraightStep <= bucket + kFeedAhead)
      feed(starts_[next_start++]);
    if (pending == 0) {
      if (next_start == starts_.size()) break;
      bucket = starts_[next_start].cost / kStraightStep;  // an empty ring jumps ahead
      continue;
    }
    if (static_cast<uint64_t>(bucket) * kStraightStep > max_cost) {
      bounded = true;
      break;
    }
    std::vector<Entry>& entries = ring_[bucket & kRingMask];
    if (order != nullptr && entries.size() > 1) sortBucket(bucket * kStraightStep, &entries);
    // Relaxations from this bucket land in later ones: `entries` does not grow meanwhile.
    for (size_t i = 0; i < entries.size(); ++i) {
      const Entry e = entries[i];
      const int c = e.cell;
      if (cost[c] != e.cost) continue;  // stale: improved since
      if (e.cost > max_cost) {          // not settled
        cost[c] = kUnreached;
        label[c] = -1;
        if (kParents) parent[c] = -1;
        bounded = true;
        continue;
      }
      if (order != nullptr) order->push_back(c);
      if (c == stop_cell) stop = true;
      if (settle_remaining_ > 0 && settle_mark_[c]) {
        settle_mark_[c] = 0;
        if (--settle_remaining_ == 0) stop = true;
      }
      const uint32_t here = e.cost;
      const int32_t owner = label[c];
      const uint16_t self = graph[c];
      uint16_t pe, pw, pn, ps;
      bool oe, ow, on, os;
      if (!(self & kBorderFlag)) {
        pe = graph[c + 1];
        pw = graph[c - 1];
        pn = graph[c + width];
        ps = graph[c - width];
        oe = pe != kBlocked;
        ow = pw != kBlocked;
        on = pn != kBlocked;
        os = ps != kBlocked;
      } else {
        const int x = c % width, y = c / width;
        const int height = geometry_.height;
        pe = x + 1 < width ? graph[c + 1] : kBlocked;
        pw = x > 0 ? graph[c - 1] : kBlocked;
        pn = y + 1 < height ? graph[c + width] : kBlocked;
        ps = y > 0 ? graph[c - width] : kBlocked;
        oe = pe != kBlocked;
        ow = pw != kBlocked;
        on = pn != kBlocked;
        os = ps != kBlocked;
      }
      if (oe) relax(c + 1, here + straight[pe & kPenaltyMask], c, owner);
      if (ow) relax(c - 1, here + straight[pw & kPenaltyMask], c, owner);
      if (on) relax(c + width, here + straight[pn & kPenaltyMask], c, owner);
      if (os) relax(c - width, here + straight[ps & kPenaltyMask], c, owner);
      // A diagonal needs both axis neighbours passable (no corner cutting), which also puts it
      // inside the grid.
      if (oe && on) {
        const uint16_t p = graph[c + width + 1];
        if (p != kBlocked) relax(c + width + 1, here + diagonal[p & kPenaltyMask], c, owner);
      }
      if (oe && os) {
        const uint16_t p = graph[c - width + 1];
        if (p != kBlocked) relax(c - width + 1, here + diagonal[p & kPenaltyMask], c, owner);
      }
      if (ow && on) {
        const uint16_t p = graph[c + width - 1];
        if (p != kBlocked) relax(c + width - 1, here + diagonal[p & kPenaltyMask], c, owner);
      }
      if (ow && os) {
        const uint16_t p = graph[c - width - 1];
        if (p != kBlocked) relax(c - width - 1, here + diagonal[p & kPenaltyMask], c, owner);
      }
    }
    pending -= entries.size();
    entries.clear();
    if (stop || stop_at_once_) break;
    ++bucket;
  }
  if (pending > 0 || bounded) {
    // Stopped early: the cells still queued hold tentative values; only settled cells count.
    for (std::vector<Entry>& entries : ring_) {
      for (const Entry& e : entries)
        if (cost[e.cell] == e.cost) {
          cost[e.cell] = kUnreached;
          label[e.cell] = -1;
          if (kParents) parent[e.cell] = -1;
        }
      entries.clear();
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
