#include "common/lines/adaptive_breakpoints.h"

#include <cmath>

namespace mrslam {

void FindBreakpointGroups(const Eigen::Vector2d* points, const float* ranges, const int* beams,
                          size_t n, double angle_increment, const BreakpointParams& params,
                          std::vector<IndexRange>* groups) {
  groups->clear();
  if (n == 0) return;
  const double abs_increment = std::abs(angle_increment);
  // Most neighbours are one beam apart: compute that ratio once.
  const double one_beam_ratio =
      abs_increment < params.lambda
          ? std::sin(abs_increment) / std::sin(params.lambda - abs_increment)
          : -1.0;
  const double noise = 3.0 * params.sigma_r;
  int begin = 0;
  for (size_t i = 1; i < n; ++i) {
    const int gap = beams[i] - beams[i - 1];
    double ratio = one_beam_ratio;
    if (gap != 1) {
      const double dphi = abs_increment * gap;
      ratio = dphi < params.lambda ? std::sin(dphi) / std::sin(params.lambda - dphi) : -1.0;
    }
    const bool split = ratio < 0.0 || (points[i] - points[i - 1]).squaredNorm() >
                                          std::pow(ranges[i - 1] * ratio + noise, 2);
    if (split) {
      groups->push_back({begin, static_cast<int>(i)});
      begin = static_cast<int>(i);
    }
  }
  groups->push_back({begin, static_cast<int>(n)});
}

}  // namespace mrslam
