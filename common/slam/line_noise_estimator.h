#ifndef MRSLAM_COMMON_SLAM_LINE_NOISE_ESTIMATOR_H_
#define MRSLAM_COMMON_SLAM_LINE_NOISE_ESTIMATOR_H_

#include <Eigen/Core>

#include "common/slam/fastslam_options.pb.h"

namespace mrslam::slam {

// The line model noise (how far walls, and the extractor's choice of segments, are from
// the straight lines its point-noise covariance describes), estimated from the data by
// covariance matching: for matched lines, E[nu nu^T] = S = S_other + R_model, where
// S_other is everything else in the innovation covariance (the extractor's own noise,
// the landmark's uncertainty, the pose prior's). A fixed R_model has to be as large as
// the worst building needs (cluttered, bent walls: centimetres and degrees), and on
// straight walls that same noise lets each pose wander by centimetres (issue #18, item 4).
//
// Only gated innovations reach the filter, so their mean square is a truncated one: for a
// 2-dof chi-square gate c, E[nu_k^2 / S_kk | gated] = 1 - (c/2) e^(-c/2) / (1 - e^(-c/2))
// per component when S is right. Dividing by that factor makes the estimate unbiased at
// the true noise; below it the gated innovations still exceed S, so the estimate grows
// back towards the truth rather than collapsing with the gate.
//
// Which innovations: a wall seen in every scan is matched against a landmark that the
// scans of a moment ago (from almost the same place) just updated, so their innovations
// show only the noise that changes from scan to scan, not the part that changes with the
// viewpoint (which piece of a bent wall is seen, where the extractor cuts it). That part
// is what real buildings have: on intel.clf, every matched line gives about 0.5 deg and
// breaks the run, while lines matched to a wall first seen again after 1 m of travel keep
// it near 2 deg, the value tuned by hand (min_separation_m chooses;
// docs/results/line-noise.md).
//
// Pure: the caller hands it innovations and asks for the noise; it decides nothing else.
class LineNoiseEstimator {
 public:
  // Starts from `sigma_rho` (m) and `sigma_theta` (rad); `gate_chi2` is the association's.
  LineNoiseEstimator(const LineNoiseAdaptation& options, double sigma_rho, double sigma_theta,
                     double gate_chi2);

  // One matched line's innovation (rho m, theta rad) and its covariance without the model
  // noise. Has no effect until EndScan, so that every particle of a scan sees one noise.
  void Add(const Eigen::Vector2d& innovation, const Eigen::Matrix2d& other_covariance);
  // Folds this scan's innovations into the estimate, when adaptation is enabled.
  void EndScan();

  double sigma_rho() const { return sigma_rho_; }      // m
  double sigma_theta() const { return sigma_theta_; }  // rad

 private:
  LineNoiseAdaptation options_;
  double gated_mean_ = 1.0;  // E[nu_k^2 / S_kk | gated], per component
  double sigma_rho_, sigma_theta_;
  // Exponentially weighted means of nu_k^2 / gated_mean - S_other,kk over past lines.
  double excess_rho_, excess_theta_;
  // This scan's sums, not yet folded in.
  double scan_rho_ = 0.0, scan_theta_ = 0.0;
  int scan_lines_ = 0;
};

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_LINE_NOISE_ESTIMATOR_H_
