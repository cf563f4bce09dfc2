#include "common/slam/resampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check/check.h"

namespace mrslam::slam {

std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights) {
  std::vector<double> weights(log_weights.size());
  if (log_weights.empty()) return weights;
  const double max = *std::max_element(log_weights.begin(), log_weights.end());
  if (!std::isfinite(max)) {
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(weights.size()));
    return weights;
  }
  double sum = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    weights[i] = std::exp(log_weights[i] - max);
    sum += weights[i];
  }
  for (double& w : weights) w /= sum;
  return weights;
}

double EffectiveSampleSize(const std::vector<double>& weights) {
  double squares = 0.0;
  for (double w : weights) squares += w * w;
  return squares > 0.0 ? 1.0 / squares : 0.0;
}

std::vector<int> LowVarianceResample(const std::vector<double>& weights, std::mt19937_64& rng) {
  MRSLAM_CHECK(!weights.empty());
  const int m = static_cast<int>(weights.size());
  const double step = 1.0 / m;
  const double r = std::uniform_real_distribution<double>(0.0, step)(rng);
  std::vector<int> parents(m);
  double cumulative = weights[0];
  int i = 0;
  for (int k = 0; k < m; ++k) {
    const double u = r + k * step;
    while (u > cumulative && i < m - 1) cumulative += weights[++i];
    parents[k] = i;
  }
  return parents;
}

}  // namespace mrslam::slam
