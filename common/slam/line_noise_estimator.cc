#include "common/slam/line_noise_estimator.h"

#include <algorithm>
#include <cmath>

#include "common/geometry/angle.h"

namespace mrslam::slam {

LineNoiseEstimator::LineNoiseEstimator(const LineNoiseAdaptation& options, double sigma_rho,
                                       double sigma_theta, double gate_chi2)
    : options_(options),
      sigma_rho_(sigma_rho),
      sigma_theta_(sigma_theta),
      excess_rho_(sigma_rho * sigma_rho),
      excess_theta_(sigma_theta * sigma_theta) {
  // The truncated mean of an exponential (chi-square, 2 dof, mean 2) below the gate, per
  // component.
  const double tail = std::exp(-0.5 * gate_chi2);
  if (tail < 1.0) gated_mean_ = 1.0 - 0.5 * gate_chi2 * tail / (1.0 - tail);
}

void LineNoiseEstimator::Add(const Eigen::Vector2d& innovation,
                             const Eigen::Matrix2d& other_covariance) {
  if (!innovation.allFinite() || !other_covariance.allFinite()) return;
  scan_rho_ += innovation.x() * innovation.x() / gated_mean_ - other_covariance(0, 0);
  scan_theta_ += innovation.y() * innovation.y() / gated_mean_ - other_covariance(1, 1);
  ++scan_lines_;
}

void LineNoiseEstimator::EndScan() {
  if (options_.enabled() && scan_lines_ > 0) {
    // Each line is one step of an exponential moving mean with a memory of memory_lines.
    const double keep = std::pow(1.0 - 1.0 / options_.memory_lines(), scan_lines_);
    excess_rho_ = keep * excess_rho_ + (1.0 - keep) * scan_rho_ / scan_lines_;
    excess_theta_ = keep * excess_theta_ + (1.0 - keep) * scan_theta_ / scan_lines_;
    const double min_theta = DegToRad(options_.min_sigma_theta_deg());
    const double max_theta = DegToRad(options_.max_sigma_theta_deg());
    sigma_rho_ = std::sqrt(std::clamp(excess_rho_, options_.min_sigma_rho_m() * options_.min_sigma_rho_m(),
                                      options_.max_sigma_rho_m() * options_.max_sigma_rho_m()));
    sigma_theta_ = std::sqrt(std::clamp(excess_theta_, min_theta * min_theta, max_theta * max_theta));
  }
  scan_rho_ = scan_theta_ = 0.0;
  scan_lines_ = 0;
}

}  // namespace mrslam::slam
