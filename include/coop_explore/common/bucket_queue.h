#ifndef COOP_EXPLORE_COMMON_BUCKET_QUEUE_H_
#define COOP_EXPLORE_COMMON_BUCKET_QUEUE_H_

#include <cstddef>
#include <cstdint>
#include <vector>

namespace coop_explore {

// Dial's monotone bucket queue of (integer key, int value): for searches whose keys never drop
// below the last popped key and never exceed it by more than `max_increment` (Dijkstra with
// bounded edge costs; A* with a consistent heuristic: max edge cost + max heuristic drop).
// push and pop are O(1) amortised; values of one key pop last-in first-out.
//
// One ring of buckets, a key each, spanning max_increment (so that the queued keys never share a
// bucket), with an occupancy bitmap to skip empty keys. Each bucket is a singly linked stack of
// entries in one shared pool, and popped entries are reused first: pushes and pops touch the
// pool's few recently used lines, not the ends of thousands of separate arrays.
// Preconditions (unchecked, programmer errors): every pushed key is in [last popped key,
// last popped key + max_increment]; pop() only when !empty().
class BucketQueue {
 public:
  explicit BucketQueue(uint32_t max_increment) {
    size_t keys = 64;
    while (keys < static_cast<size_t>(max_increment) + 1) keys <<= 1;
    head_.assign(keys, kNone);
    occupied_.assign(keys / 64, 0);
  }

  void push(uint32_t key, int value) {
    const size_t slot = key & (head_.size() - 1);
    int32_t e;
    if (free_ != kNone) {
      e = free_;
      free_ = pool_[static_cast<size_t>(e)].next;
      pool_[static_cast<size_t>(e)] = {value, head_[slot]};
    } else {
      e = static_cast<int32_t>(pool_.size());
      pool_.push_back({value, head_[slot]});
    }
    head_[slot] = e;
    occupied_[slot >> 6] |= uint64_t{1} << (slot & 63);
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  // Pops a value of the smallest key; *key is set to that key.
  int pop(uint32_t* key) {
    const size_t mask = head_.size() - 1;
    const size_t slot = nextOccupied(current_ & mask);
    current_ += static_cast<uint32_t>((slot - (current_ & mask)) & mask);
    const int32_t e = head_[slot];
    Entry& entry = pool_[static_cast<size_t>(e)];
    head_[slot] = entry.next;
    if (head_[slot] == kNone) occupied_[slot >> 6] &= ~(uint64_t{1} << (slot & 63));
    const int value = entry.value;
    entry.next = free_;
    free_ = e;
    --size_;
    *key = current_;
    return value;
  }
  // Restarts at `key`. Precondition: the queue is empty.
  void startAt(uint32_t key) { current_ = key; }
  void clear() {
    for (size_t w = 0; w < occupied_.size(); ++w) {
      for (uint64_t bits = occupied_[w]; bits != 0; bits &= bits - 1)
        head_[(w << 6) | static_cast<size_t>(__builtin_ctzll(bits))] = kNone;
      occupied_[w] = 0;
    }
    pool_.clear();
    free_ = kNone;
    size_ = 0;
    current_ = 0;
  }

 private:
  static constexpr int32_t kNone = -1;
  struct Entry {
    int value;
    int32_t next;  // the entry pushed before it on the same key, or the next free entry
  };
  // The first occupied slot at or after `slot`, cyclically (one exists: the queue is not empty).
  size_t nextOccupied(size_t slot) const {
    const size_t words = occupied_.size();
    size_t word = slot >> 6;
    uint64_t bits = occupied_[word] & (~uint64_t{0} << (slot & 63));
    while (bits == 0) {
      word = word + 1 == words ? 0 : word + 1;
      bits = occupied_[word];
    }
    return (word << 6) | static_cast<size_t>(__builtin_ctzll(bits));
  }

  std::vector<int32_t> head_;       // per key slot: the last pushed entry, or kNone
  std::vector<uint64_t> occupied_;  // bit per slot: non-empty
  std::vector<Entry> pool_;
  int32_t free_ = kNone;            // popped entries, for reuse
  size_t size_ = 0;
  uint32_t current_ = 0;  // the last popped key (or the start)
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_BUCKET_QUEUE_H_
