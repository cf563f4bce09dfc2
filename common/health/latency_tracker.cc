#include "common/health/latency_tracker.h"

#include <algorithm>
#include <cmath>

#include "common/check/check.h"

namespace mrslam {

LatencyTracker::LatencyTracker(size_t window) : ring_(window) { MRSLAM_CHECK(window > 0); }

void LatencyTracker::Add(double latency_ms) {
  ring_[next_] = latency_ms;
  next_ = (next_ + 1) % ring_.size();
  filled_ = std::min(filled_ + 1, ring_.size());
}

double LatencyTracker::Percentile(double p) const {
  if (filled_ == 0) return 0.0;
  std::vector<double> sorted(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(filled_));
  const size_t rank = static_cast<size_t>(std::ceil(std::clamp(p, 0.0, 1.0) * filled_));
  const size_t index = rank == 0 ? 0 : rank - 1;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(index),
                   sorted.end());
  return sorted[index];
}

double LatencyTracker::Max() const {
  if (filled_ == 0) return 0.0;
  return *std::max_element(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(filled_));
}

}  // namespace mrslam
