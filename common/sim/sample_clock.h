#ifndef MRSLAM_COMMON_SIM_SAMPLE_CLOCK_H_
#define MRSLAM_COMMON_SIM_SAMPLE_CLOCK_H_

// When a simulated sensor samples, and whether the sample reaches the consumer.

#include <random>
#include <utility>
#include <vector>

#include "common/sim/scenario.pb.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam::sim {

struct SampleTiming {
  Duration period = Duration::Milliseconds(100);
  Duration jitter = Duration::Zero();          // each interval is period + U(-jitter, +jitter)
  double drop_probability = 0.0;               // each sample is lost independently
  std::vector<std::pair<Time, Time>> outages;  // [begin, end): the sensor is silent
};

// Reads TimingOptions, with `default_period` and `default_jitter` where the scenario is
// silent. Outages are relative to `start`. Fails when jitter >= period (samples could
// reorder) or the period is below a microsecond.
Status TimingFromProto(const TimingOptions* proto, Duration default_period, Duration default_jitter,
                       Time start, SampleTiming* timing);

// The sampling instants of one sensor: the first at start + U(0, period) (sensors are not
// in phase), then every period + U(-jitter, jitter), all on whole microseconds (the
// resolution of CARMEN stamps, so a run written as CARMEN keeps its stamps exactly).
// Thread-compatible.
class SampleClock {
 public:
  // Takes its own generator, seeded from `rng`, so one sensor's draws do not shift another's.
  SampleClock(SampleTiming timing, Time start, std::mt19937_64& rng);

  // The next sampling instant.
  Time next() const { return next_; }

  struct Tick {
    Time stamp;
    bool delivered = true;  // false: dropped or inside an outage
    bool in_outage = false;
  };
  // Consumes the sample at next() and schedules the following one.
  Tick Pop();

  const SampleTiming& timing() const { return timing_; }

 private:
  Duration DrawInterval();

  SampleTiming timing_;
  std::mt19937_64 rng_;
  Time next_;
};

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_SAMPLE_CLOCK_H_
