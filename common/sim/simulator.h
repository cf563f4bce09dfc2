#ifndef MRSLAM_COMMON_SIM_SIMULATOR_H_
#define MRSLAM_COMMON_SIM_SIMULATOR_H_

// The simulated wheelchair run: the path follower drives the true pose, the sensors sample
// it at their own jittered rates (PAPER.md 5). Deterministic for a given generator state.

#include <random>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/sensor/sensor_data.h"
#include "common/sim/scenario.h"
#include "common/status/status.h"

namespace mrslam::sim {

// The true state at one instant.
struct TruthSample {
  Time stamp;
  Pose2D world_from_robot;
  double v = 0.0;  // m/s
  double w = 0.0;  // rad/s
};

// Per sensor: how many samples it took, and how many never reached the consumer.
struct SensorCounts {
  uint64_t sampled = 0;
  uint64_t dropped = 0;   // lost one by one (drop_probability)
  uint64_t silenced = 0;  // inside an outage
};

struct SimulationResult {
  // Delivered samples, each in time order; stamps are sampling times.
  std::vector<OdometrySample> odometry;
  std::vector<YawRateSample> gyro;
  std::vector<LaserScan> scans;
  // The truth every truth_period_s and at every sensor sample (delivered or not), in time
  // order; and the truth at each delivered scan (same stamps as `scans`).
  std::vector<TruthSample> truth;
  std::vector<TruthSample> truth_at_scans;
  SensorCounts encoder_counts, gyro_counts, laser_counts;
  bool path_completed = false;  // false: stopped by max_duration_s
  Time start, end;
};

// Runs the scenario to the end of its path (plus a second standing still) or to
// max_duration_s. All randomness comes from `rng` (each sensor gets its own stream seeded
// from it, in a fixed order).
Status Simulate(const Scenario& scenario, std::mt19937_64& rng, SimulationResult* result);

// Pose reached from `pose` after `dt` seconds at constant (v, w): the exact arc.
Pose2D IntegrateArc(const Pose2D& pose, double v, double w, double dt);

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_SIMULATOR_H_
