#include "common/health/data_clock_guard.h"

namespace mrslam {

bool DataClockGuard::AcceptTick(Time tick) {
  // Before any sensor sample there is nothing to lead: a forged first tick makes the real
  // samples "from the far past", and their run starts again at their time.
  if (!newest_sensor_) return true;
  if (tick <= *newest_sensor_ + max_lead_) return true;
  ++clock_jumps_;
  last_jump_lead_ = tick - *newest_sensor_;
  return false;
}

bool DataClockGuard::WithinLead(Time tick, std::optional<Time> newer) const {
  std::optional<Time> newest = newest_sensor_;
  if (newer && (!newest || *newer > *newest)) newest = newer;
  return newest && tick <= *newest + max_lead_;
}

void DataClockGuard::OnSensorSample(Time stamp) {
  if (!newest_sensor_ || stamp > *newest_sensor_) newest_sensor_ = stamp;
  far_past_run_ = 0;
  far_past_newest_.reset();
}

bool DataClockGuard::OnFarPastSample(Time stamp) {
  // A run of samples that move forward among themselves: a sensor's time, not a stray.
  if (far_past_newest_ && stamp < *far_past_newest_) far_past_run_ = 0;
  far_past_newest_ = stamp;
  return ++far_past_run_ >= rebase_after_;
}

void DataClockGuard::Rebase(Time stamp) {
  ++rebases_;
  newest_sensor_ = stamp;
  far_past_run_ = 0;
  far_past_newest_.reset();
}

}  // namespace mrslam
