#include "coop_explore/sim/progress_sync.h"

#include <algorithm>
#include <cmath>

namespace coop_explore {
namespace sim {

std::vector<std::string> ProgressSyncOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(std::isfinite(lag_s) && lag_s >= 0.0)) problems.push_back("lockstep lag_s must be >= 0");
  if (!(std::isfinite(timeout_s) && timeout_s > 0.0))
    problems.push_back("lockstep timeout_s must be > 0");
  if (!(std::isfinite(live_timeout_s) && live_timeout_s >= timeout_s))
    problems.push_back("lockstep live_timeout_s must be >= timeout_s");
  return problems;
}

ProgressSync::ProgressSync(const ProgressSyncOptions& options)
    : options_(options), lag_ns_(static_cast<int64_t>(std::llround(options.lag_s * 1e9))) {}

ProgressSync::ReportOutcome ProgressSync::Report(const std::string& participant, int64_t until_ns) {
  auto it = participants_.find(participant);
  if (it == participants_.end()) {
    Participant p;
    p.until_ns = until_ns;
    participants_.emplace(participant, p);
    return ReportOutcome::kJoined;
  }
  Participant& p = it->second;
  const bool rejoined = !p.active;
  if (rejoined || until_ns > p.until_ns) p.holding_since_s.reset();  // progress: a fresh start
  p.until_ns = until_ns;
  p.active = true;
  return rejoined ? ReportOutcome::kRejoined : ReportOutcome::kUpdated;
}

int64_t ProgressSync::Limit() const {
  int64_t limit = kNoLimit;
  for (const auto& entry : participants_) {
    const Participant& p = entry.second;
    if (!p.active) continue;
    // until + lag, saturating (a participant may report a far future).
    const int64_t reach = p.until_ns > kNoLimit - lag_ns_ ? kNoLimit : p.until_ns + lag_ns_;
    limit = std::min(limit, reach);
  }
  return limit;
}

std::vector<std::string> ProgressSync::Holding(int64_t t_ns) const {
  std::vector<std::string> holding;
  for (const auto& entry : participants_) {
    const Participant& p = entry.second;
    if (p.active && p.until_ns < t_ns - lag_ns_) holding.push_back(entry.first);
  }
  return holding;
}

std::vector<std::string> ProgressSync::DropSilent(int64_t t_ns, double wall_s, const AliveCheck& alive,
                                                 std::vector<std::string>* slow) {
  std::vector<std::string> dropped;
  for (const std::string& name : Holding(t_ns)) {
    Participant& p = participants_[name];
    if (!p.holding_since_s) {
      p.holding_since_s = wall_s;
      p.next_check_s = wall_s + options_.timeout_s;
    }
    if (wall_s >= p.next_check_s) {
      if (alive && wall_s - *p.holding_since_s < options_.live_timeout_s && alive(name)) {
        p.next_check_s = wall_s + options_.timeout_s;
        if (slow) slow->push_back(name);
        continue;
      }
      p.active = false;
      p.holding_since_s.reset();
      dropped.push_back(name);
    }
  }
  return dropped;
}

std::optional<int64_t> ProgressSync::Until(const std::string& participant) const {
  const auto it = participants_.find(participant);
  if (it == participants_.end()) return std::nullopt;
  return it->second.until_ns;
}

bool ProgressSync::Active(const std::string& participant) const {
  const auto it = participants_.find(participant);
  return it != participants_.end() && it->second.active;
}

size_t ProgressSync::ActiveCount() const {
  return static_cast<size_t>(std::count_if(participants_.begin(), participants_.end(),
                                           [](const auto& e) { return e.second.active; }));
}

}  // namespace sim
}  // namespace coop_explore
