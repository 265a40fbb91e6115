#ifndef COOP_EXPLORE_COMMON_BUCKET_QUEUE_H_
#define COOP_EXPLORE_COMMON_BUCKET_QUEUE_H_

#include <cstdint>
#include <vector>

namespace coop_explore {

// Dial's monotone bucket queue of (integer key, int value): for searches whose keys never drop
// below the last popped key and never exceed it by more than `max_increment` (Dijkstra with
// bounded edge costs; A* with a consistent heuristic: max edge cost + max heuristic drop).
// push and pop are O(1) amortised; values of one key pop last-in first-out.
//
// Two levels, so that pushes touch a handful of cache lines instead of one of max_increment
// buckets: keys of the current block of kBlockKeys keys go to exact per-key buckets (with an
// occupancy bitmap to skip empty keys); keys of later blocks are appended, in push order, to a
// ring of block buckets and moved to the exact buckets when their block becomes current (still in
// push order, so last-in first-out per key holds across both levels).
// Preconditions (unchecked, programmer errors): every pushed key is in [last popped key,
// last popped key + max_increment]; pop() only when !empty().
class BucketQueue {
 public:
  explicit BucketQueue(uint32_t max_increment) {
    size_t blocks = 2;
    while (blocks < (static_cast<size_t>(max_increment) >> kBlockBits) + 2) blocks <<= 1;
    blocks_.resize(blocks);
  }

  void push(uint32_t key, int value) {
    const uint32_t block = key >> kBlockBits;
    if (block == block_) {
      const uint32_t slot = key & (kBlockKeys - 1);
      exact_[slot].push_back(value);
      occupied_[slot >> 6] |= uint64_t{1} << (slot & 63);
    } else {
      blocks_[block & (blocks_.size() - 1)].push_back({key, value});
    }
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  // Pops a value of the smallest key; *key is set to that key.
  int pop(uint32_t* key) {
    uint32_t slot;
    while (!nextOccupied(current_ & (kBlockKeys - 1), &slot)) {
      // This block is used up: the next non-empty block becomes current.
      do ++block_;
      while (blocks_[block_ & (blocks_.size() - 1)].empty());
      std::vector<Later>& later = blocks_[block_ & (blocks_.size() - 1)];
      for (const Later& e : later) {
        const uint32_t s = e.key & (kBlockKeys - 1);
        exact_[s].push_back(e.value);
        occupied_[s >> 6] |= uint64_t{1} << (s & 63);
      }
      later.clear();
      current_ = block_ << kBlockBits;
    }
    current_ = (block_ << kBlockBits) | slot;
    std::vector<int>& bucket = exact_[slot];
    const int value = bucket.back();
    bucket.pop_back();
    if (bucket.empty()) occupied_[slot >> 6] &= ~(uint64_t{1} << (slot & 63));
    --size_;
    *key = current_;
    return value;
  }
  // Restarts at `key`. Precondition: the queue is empty.
  void startAt(uint32_t key) {
    current_ = key;
    block_ = key >> kBlockBits;
  }
  void clear() {
    for (size_t w = 0; w < kWords; ++w) {
      for (uint64_t bits = occupied_[w]; bits != 0; bits &= bits - 1)
        exact_[(w << 6) | static_cast<size_t>(__builtin_ctzll(bits))].clear();
      occupied_[w] = 0;
    }
    for (std::vector<Later>& b : blocks_) b.clear();
    size_ = 0;
    current_ = 0;
    block_ = 0;
  }

 private:
  static constexpr uint32_t kBlockBits = 10;
  static constexpr uint32_t kBlockKeys = 1u << kBlockBits;
  static constexpr size_t kWords = kBlockKeys / 64;
  struct Later {
    uint32_t key;
    int value;
  };
  // The first occupied exact bucket at or after `slot` in the current block.
  bool nextOccupied(uint32_t slot, uint32_t* found) const {
    size_t word = slot >> 6;
    uint64_t bits = occupied_[word] & (~uint64_t{0} << (slot & 63));
    while (bits == 0) {
      if (++word == kWords) return false;
      bits = occupied_[word];
    }
    *found = static_cast<uint32_t>((word << 6) | static_cast<size_t>(__builtin_ctzll(bits)));
    return true;
  }

  std::vector<int> exact_[kBlockKeys];  // values by key, for keys of the current block
  uint64_t occupied_[kWords] = {};      // bit per exact bucket: non-empty
  std::vector<std::vector<Later>> blocks_;  // later blocks, ring by block index
  size_t size_ = 0;
  uint32_t current_ = 0;  // the last popped key (or the start)
  uint32_t block_ = 0;    // current_ >> kBlockBits
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_BUCKET_QUEUE_H_
