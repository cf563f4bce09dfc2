#include "common/sim/sample_clock.h"

#include <cmath>

namespace mrslam::sim {
namespace {

constexpr int64_t kNsPerUs = 1000;

Duration RoundToMicroseconds(double seconds) {
  return Duration::Microseconds(std::llround(seconds * 1e6));
}

}  // namespace

Status TimingFromProto(const TimingOptions* proto, Duration default_period, Duration default_jitter,
                       Time start, SampleTiming* timing) {
  SampleTiming result;
  result.period = default_period;
  result.jitter = default_jitter;
  if (proto != nullptr) {
    if (proto->has_period_s()) result.period = RoundToMicroseconds(proto->period_s());
    if (proto->has_jitter_s()) result.jitter = RoundToMicroseconds(proto->jitter_s());
    result.drop_probability = proto->drop_probability();
    for (const Outage& outage : proto->outage()) {
      const Time begin = start + RoundToMicroseconds(outage.start_s());
      result.outages.emplace_back(begin, begin + RoundToMicroseconds(outage.duration_s()));
    }
  }
  if (result.period < Duration::Microseconds(1)) {
    return Status::Error("timing.period_s must be at least 1 us");
  }
  if (result.jitter >= result.period) {
    return Status::Error("timing.jitter_s must be smaller than timing.period_s");
  }
  *timing = result;
  return Status::Ok();
}

SampleClock::SampleClock(SampleTiming timing, Time start, std::mt19937_64& rng)
    : timing_(std::move(timing)), rng_(rng()) {
  std::uniform_int_distribution<int64_t> phase(0, timing_.period.ns() / kNsPerUs);
  next_ = start + Duration::Microseconds(phase(rng_));
}

Duration SampleClock::DrawInterval() {
  const int64_t jitter_us = timing_.jitter.ns() / kNsPerUs;
  std::uniform_int_distribution<int64_t> jitter(-jitter_us, jitter_us);
  return timing_.period + Duration::Microseconds(jitter(rng_));
}

SampleClock::Tick SampleClock::Pop() {
  Tick tick;
  tick.stamp = next_;
  for (const auto& [begin, end] : timing_.outages) {
    if (tick.stamp >= begin && tick.stamp < end) tick.in_outage = true;
  }
  // Always draw, so that the drop pattern does not depend on the outages.
  std::bernoulli_distribution drop(timing_.drop_probability);
  const bool dropped = drop(rng_);
  tick.delivered = !dropped && !tick.in_outage;
  next_ = next_ + DrawInterval();
  return tick;
}

}  // namespace mrslam::sim
