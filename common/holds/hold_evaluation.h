#ifndef MRSLAM_COMMON_HOLDS_HOLD_EVALUATION_H_
#define MRSLAM_COMMON_HOLDS_HOLD_EVALUATION_H_

// How well holds extrapolate a recorded input (the article's Figure 3): for every sample
// k of a stamp-ordered sequence and every horizon i = 1..N, the hold that has seen the
// samples up to k is asked for the value at the stamp of sample k + i, and compared with
// sample k + i. Pure computation; `mrslam holds` reads the log and prints the result.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

struct TimedValue {
  Time stamp;
  Eigen::VectorXd value;
};

// A run of samples without a break (a logging pause starts a new segment: holds are reset
// and no pair spans the break).
using ValueSegment = std::vector<TimedValue>;

struct ExtrapolationError {
  std::string hold;     // its name, as given
  int horizon = 0;      // i: samples ahead
  Eigen::VectorXd mse;  // mean squared error per component
  uint64_t pairs = 0;   // (k, k + i) pairs scored
};

// One row per hold and horizon, holds in the given order, horizons 1..max_horizon. Every
// hold is scored on the same pairs: within a segment, sample k is used as the newest
// sample only once every hold's register is full (k >= the highest order among the
// holds). The holds extrapolate without a horizon bound here: measuring the unbounded
// extrapolation is the point. nullopt with the reason for an unknown hold name,
// max_horizon < 1, or samples of different dimensions.
std::optional<std::vector<ExtrapolationError>> EvaluateExtrapolation(
    const std::vector<ValueSegment>& segments, const std::vector<std::string>& hold_names,
    int max_horizon, Status* status);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HOLDS_HOLD_EVALUATION_H_
