#ifndef MRSLAM_COMMON_HEALTH_DATA_CLOCK_GUARD_H_
#define MRSLAM_COMMON_HEALTH_DATA_CLOCK_GUARD_H_

// Keeps one sample from moving a service's data clock. The data time follows the sensor
// samples a service takes, and `mrslam/clock` between them; a forged or glitching clock
// one hour ahead, taken as it came, made every real sample "from the far past" until
// the estimator was restarted. So:
//  - a clock tick further than `max_lead` ahead of the newest sensor sample taken is a
//    jump: it is not applied, and counted (before any sensor sample, ticks are taken);
//  - sensor samples that keep coming from the far past, `rebase_after` in a row with none
//    taken between them and each newer than the one before, are a jump of the sensors'
//    own time (a replay started over, a sensor clock reset): the service starts again at
//    their time, as robot_localization resets its filter on a jump back in time.
// Pure bookkeeping, thread-compatible.

#include <cstdint>
#include <optional>

#include "common/time/time.h"

namespace mrslam {

class DataClockGuard {
 public:
  DataClockGuard(Duration max_lead, int rebase_after)
      : max_lead_(max_lead), rebase_after_(rebase_after) {}

  // Whether the clock may move data time to `tick`. Every refused tick is a jump (counted,
  // its lead in last_jump_lead).
  bool AcceptTick(Time tick);
  // Whether `tick` is within the lead of the newest sensor sample, `newer` (a sample not
  // yet taken) included. Counts nothing.
  bool WithinLead(Time tick, std::optional<Time> newer) const;
  // A sensor sample was taken (its stamp passed the checks).
  void OnSensorSample(Time stamp);
  // A sensor sample was refused as from the far past. True when the run of them says the
  // sensors' time has jumped back: the caller starts again at `stamp` (and calls Rebase).
  bool OnFarPastSample(Time stamp);
  void Rebase(Time stamp);

  uint64_t clock_jumps() const { return clock_jumps_; }
  uint64_t rebases() const { return rebases_; }
  // The newest refused jump, how far ahead of the sensors it was.
  std::optional<Duration> last_jump_lead() const { return last_jump_lead_; }

 private:
  Duration max_lead_;
  int rebase_after_;
  std::optional<Time> newest_sensor_;
  std::optional<Time> far_past_newest_;
  int far_past_run_ = 0;
  uint64_t clock_jumps_ = 0;
  uint64_t rebases_ = 0;
  std::optional<Duration> last_jump_lead_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HEALTH_DATA_CLOCK_GUARD_H_
