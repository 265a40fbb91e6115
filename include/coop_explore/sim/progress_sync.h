#ifndef COOP_EXPLORE_SIM_PROGRESS_SYNC_H_
#define COOP_EXPLORE_SIM_PROGRESS_SYNC_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace coop_explore {
namespace sim {

struct ProgressSyncOptions {
  // The clock may run this far past the slowest participant's `until` [s, sim time]. Must cover
  // what a node waits for after its input arrives: the first tf after a scan's stamp (one
  // odometry period); two leave room for a tf that arrives late.
  double lag_s = 0.1;
  // A participant that holds the clock this long without progress is dropped [s, wall clock]...
  double timeout_s = 3.0;
  // ... unless it still runs (DropSilent's check): then only after this long [s, wall clock]: a
  // node that runs but makes no progress at all (a deadlock with the clock, as the operators had
  // with tf2_ros::MessageFilter) does not hang the run; it rejoins with its next report.
  double live_timeout_s = 10.0;
  std::vector<std::string> Validate() const;
};

// The lockstep between the simulator and the nodes that process its output ("as fast as the
// nodes keep up"). Each participant (a node, by name) reports `until`: it has done all its work
// due before that sim time and expects none earlier. The clock may advance up to
//   Limit() = min over the active participants of until + lag_s
// (no limit while nobody is active). A participant joins with its first report. One that holds
// the clock (until + lag_s < the next step's time) without reporting a larger `until` for
// timeout_s of wall time is dropped (unless it is known to still run: DropSilent), so a crashed
// node never stops the simulation; its
// next report brings it back, and from then on it holds the clock again (a rejoining node that
// is behind makes the clock wait until it caught up). Reports may go backwards (a node that
// restarted): the latest report counts. Sim times in integer nanoseconds, wall times in seconds.
// Not thread-safe.
class ProgressSync {
 public:
  static constexpr int64_t kNoLimit = std::numeric_limits<int64_t>::max();

  enum class ReportOutcome { kJoined, kRejoined, kUpdated };

  explicit ProgressSync(const ProgressSyncOptions& options);

  // `participant` has done all its work due before `until_ns`.
  ReportOutcome Report(const std::string& participant, int64_t until_ns);

  // The latest sim time the clock may show; kNoLimit while no participant is active.
  int64_t Limit() const;
  bool MayAdvanceTo(int64_t t_ns) const { return t_ns <= Limit(); }

  // The active participants that hold the clock at `t_ns`, by name.
  std::vector<std::string> Holding(int64_t t_ns) const;

  // Called while the clock waits to reach `t_ns`: drops (and returns) the holders that have
  // made no progress for timeout_s of wall time since they began to hold it, unless
  // `alive(name)` says the node still runs: a slow node is waited for (dropping it would let the
  // clock run ahead of it) up to live_timeout_s, asked again every timeout_s; those go to *slow
  // (if given). Without `alive` every silent holder is dropped after timeout_s.
  using AliveCheck = std::function<bool(const std::string&)>;
  std::vector<std::string> DropSilent(int64_t t_ns, double wall_s, const AliveCheck& alive = nullptr,
                                      std::vector<std::string>* slow = nullptr);

  // A participant's latest `until`, if it ever reported.
  std::optional<int64_t> Until(const std::string& participant) const;
  bool Active(const std::string& participant) const;
  size_t ActiveCount() const;

  // Everyone leaves; the next reports join again.
  void Clear() { participants_.clear(); }

  const ProgressSyncOptions& options() const { return options_; }

 private:
  struct Participant {
    int64_t until_ns = 0;
    bool active = true;
    std::optional<double> holding_since_s;  // wall time it was first seen holding the clock
    double next_check_s = 0.0;              // wall time it is dropped or asked again
  };

  const ProgressSyncOptions options_;
  const int64_t lag_ns_;
  std::map<std::string, Participant> participants_;
};

}  // namespace sim
}  // namespace coop_explore

#endif  // COOP_EXPLORE_SIM_PROGRESS_SYNC_H_
