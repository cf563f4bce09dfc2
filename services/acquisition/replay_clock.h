#ifndef MRSLAM_SERVICES_ACQUISITION_REPLAY_CLOCK_H_
#define MRSLAM_SERVICES_ACQUISITION_REPLAY_CLOCK_H_

#include <chrono>

#include "common/time/time.h"

namespace mrslam {

// Maps data time to the wall time at which a sample stamped with it is published:
// wall = start + (stamp - first_stamp) / rate. Rate 0 means as fast as possible (every
// sample is due at once). Pure: the caller sleeps.
class ReplayClock {
 public:
  using WallTime = std::chrono::steady_clock::time_point;

  ReplayClock(Time first_stamp, WallTime start, double rate)
      : first_stamp_(first_stamp), start_(start), rate_(rate) {}

  WallTime DueAt(Time stamp) const {
    if (rate_ <= 0.0) return start_;
    const double data_s = (stamp - first_stamp_).seconds();
    return start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(data_s / rate_));
  }

 private:
  Time first_stamp_;
  WallTime start_;
  double rate_;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_ACQUISITION_REPLAY_CLOCK_H_
