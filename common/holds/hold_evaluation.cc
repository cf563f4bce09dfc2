#include "common/holds/hold_evaluation.h"

#include <algorithm>

#include "common/holds/hold_factory.h"

namespace mrslam {

std::optional<std::vector<ExtrapolationError>> EvaluateExtrapolation(
    const std::vector<ValueSegment>& segments, const std::vector<std::string>& hold_names,
    int max_horizon, Status* status) {
  auto fail = [&](const std::string& message) {
    if (status) *status = Status::Error(message);
    return std::nullopt;
  };
  if (max_horizon < 1) return fail("the horizon must be at least 1 sample");
  int dimension = -1;
  for (const ValueSegment& segment : segments) {
    for (const TimedValue& s : segment) {
      if (dimension < 0) dimension = static_cast<int>(s.value.size());
      if (s.value.size() != dimension || dimension < 1) {
        return fail("samples of different dimensions");
      }
    }
  }
  if (dimension < 0) dimension = 1;

  std::vector<HoldConfig> configs;
  int warmup = 0;
  for (const std::string& name : hold_names) {
    HoldConfig config;
    Status named = ApplyHoldName(name, &config);
    if (!named.ok()) return fail(named.message());
    config.max_horizon = Duration::Max();
    warmup = std::max(warmup, config.primitive == HoldPrimitive::kZoh ? 0 : config.order);
    configs.push_back(config);
  }

  std::vector<ExtrapolationError> rows;
  Eigen::VectorXd predicted(dimension);
  for (size_t h = 0; h < configs.size(); ++h) {
    std::vector<Eigen::VectorXd> sum(max_horizon, Eigen::VectorXd::Zero(dimension));
    std::vector<uint64_t> pairs(max_horizon, 0);
    Hold hold(configs[h], dimension);
    for (const ValueSegment& segment : segments) {
      hold.Reset();
      for (size_t k = 0; k < segment.size(); ++k) {
        // Samples are stamp ordered within a segment; a duplicate stamp is skipped (the
        // hold refuses it, and the pair would be no extrapolation).
        if (!hold.AddSample(segment[k].stamp, segment[k].value).ok()) continue;
        if (static_cast<int>(k) < warmup) continue;
        for (int i = 1; i <= max_horizon && k + i < segment.size(); ++i) {
          const TimedValue& truth = segment[k + i];
          if (truth.stamp <= segment[k].stamp) continue;
          hold.Evaluate(truth.stamp, &predicted);
          sum[i - 1] += (predicted - truth.value).cwiseAbs2();
          ++pairs[i - 1];
        }
      }
    }
    for (int i = 1; i <= max_horizon; ++i) {
      ExtrapolationError row;
      row.hold = hold_names[h];
      row.horizon = i;
      row.pairs = pairs[i - 1];
      row.mse = pairs[i - 1] > 0 ? Eigen::VectorXd(sum[i - 1] / static_cast<double>(pairs[i - 1]))
                                 : Eigen::VectorXd::Constant(dimension, 0.0);
      rows.push_back(row);
    }
  }
  if (status) *status = Status::Ok();
  return rows;
}

}  // namespace mrslam
