#include "coop_explore/common/bucket_queue.h"

#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace coop_explore {
namespace {

// Random pushes within the allowed key range and pops, against a reference that keeps a stack
// per key: every pop returns the reference's (smallest key, last pushed) entry, across clears
// and restarts, and with keys that wrap the ring many times.
TEST(BucketQueue, PopsTheSmallestKeyLastInFirstOut) {
  std::mt19937 rng(3);
  constexpr uint32_t kMaxIncrement = 1500;
  BucketQueue queue(kMaxIncrement);
  for (int round = 0; round < 20; ++round) {
    queue.clear();
    std::map<uint32_t, std::vector<int>> reference;
    uint32_t current = static_cast<uint32_t>(rng() % 100000);
    queue.startAt(current);
    int next_value = 0, pops = 0;
    for (int op = 0; op < 20000; ++op) {
      const bool push = reference.empty() || rng() % 5 < 3;
      if (push) {
        // Many entries share a key (ties are the point), some at the far end of the range.
        const uint32_t key = current + (rng() % 4 == 0 ? kMaxIncrement : rng() % 40);
        queue.push(key, next_value);
        reference[key].push_back(next_value++);
      } else {
        auto first = reference.begin();
        uint32_t key = 0;
        const int value = queue.pop(&key);
        ASSERT_EQ(key, first->first) << "round " << round << " pop " << pops;
        ASSERT_EQ(value, first->second.back()) << "round " << round << " pop " << pops;
        first->second.pop_back();
        if (first->second.empty()) reference.erase(first);
        current = key;
        ++pops;
      }
      size_t size = 0;
      for (const auto& [k, values] : reference) size += values.size();
      ASSERT_EQ(queue.size(), size);
    }
    EXPECT_GT(pops, 5000);
  }
}

}  // namespace
}  // namespace coop_explore
