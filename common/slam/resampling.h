#ifndef MRSLAM_COMMON_SLAM_RESAMPLING_H_
#define MRSLAM_COMMON_SLAM_RESAMPLING_H_

// Particle weights kept as logarithms (products of hundreds of line likelihoods underflow
// a double), normalisation, the effective sample size and low-variance resampling.

#include <random>
#include <vector>

namespace mrslam::slam {

// Normalised linear weights from log weights (max subtracted first). An all -inf or empty
// input gives uniform weights.
std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights);

// n_eff = 1 / sum w_i^2 for normalised weights.
double EffectiveSampleSize(const std::vector<double>& weights);

// Low-variance (systematic) resampling (Thrun et al., Probabilistic Robotics, Table 4.4):
// one uniform draw r in [0, 1/M), then the particles at r + m/M of the cumulative weights.
// Returns, for each of the M new particles, the index of its parent; particle i is chosen
// floor(M w_i) or ceil(M w_i) times. Precondition: weights normalised, non-empty.
std::vector<int> LowVarianceResample(const std::vector<double>& weights, std::mt19937_64& rng);

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_RESAMPLING_H_
