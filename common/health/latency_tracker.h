#ifndef MRSLAM_COMMON_HEALTH_LATENCY_TRACKER_H_
#define MRSLAM_COMMON_HEALTH_LATENCY_TRACKER_H_

#include <cstddef>
#include <vector>

namespace mrslam {

// Percentiles of the last `window` latencies (ms), for a service's health report.
// Fixed memory: a ring buffer, no allocation after construction except in Percentile.
class LatencyTracker {
 public:
  explicit LatencyTracker(size_t window = 1000);
  void Add(double latency_ms);
  size_t count() const { return filled_; }
  // p in [0, 1]; 0 when empty. Nearest-rank on the window.
  double Percentile(double p) const;
  double Max() const;

 private:
  std::vector<double> ring_;
  size_t next_ = 0;
  size_t filled_ = 0;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HEALTH_LATENCY_TRACKER_H_
