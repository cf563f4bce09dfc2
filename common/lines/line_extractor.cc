#include "common/lines/line_extractor.h"

#include <algorithm>
#include <cmath>

#include "common/check/check.h"
#include "common/config/options_loader.h"
#include "common/geometry/angle.h"

namespace mrslam {

LineExtractor::LineExtractor(const lines::LineExtractionOptions& options) {
  const Status valid = CheckOptions(options);
  MRSLAM_CHECK_MSG(valid.ok(), valid.message().c_str());
  min_range_ = options.range().min_range();
  max_range_ = options.range().max_range();
  breakpoints_.lambda = DegToRad(options.breakpoints().lambda_deg());
  breakpoints_.sigma_r = options.breakpoints().sigma_r();
  split_merge_.split_distance = options.split_merge().split_distance();
  split_merge_.merge_distance = options.split_merge().merge_distance();
  min_points_ = options.split_merge().min_points();
  min_length_ = options.split_merge().min_length();
  residual_noise_ = options.fit().residual_noise();
  multiple_enabled_ = options.multiple().enabled();
  multiple_.tolerance = DegToRad(options.multiple().tolerance_deg());
  multiple_.consistency_chi2 = options.multiple().consistency_chi2();
  multiple_.reference = options.multiple().reference() == lines::MultipleFitOptions::MOST_POINTS
                            ? MultipleFitParams::Reference::kMostPoints
                            : MultipleFitParams::Reference::kLongest;
  corner_max_gap_ = options.corners().max_gap();
  corner_min_angle_ = DegToRad(options.corners().min_angle_deg());
}

void LineExtractor::UpdateBeamTable(const LaserScan& scan) {
  const size_t n = scan.ranges.size();
  if (beam_cos_.size() == n && table_angle_min_ == scan.angle_min &&
      table_increment_ == scan.angle_increment) {
    return;
  }
  beam_cos_.resize(n);
  beam_sin_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    beam_cos_[i] = std::cos(a);
    beam_sin_[i] = std::sin(a);
  }
  table_angle_min_ = scan.angle_min;
  table_increment_ = scan.angle_increment;
}

void LineExtractor::Extract(const LaserScan& scan, LineScan* out) {
  out->stamp = scan.stamp;
  out->seq = seq_++;
  out->scan_seq = scan.seq;
  out->robot_from_laser = scan.robot_from_laser;
  out->lines.clear();
  corners_.clear();
  multiple_fit_ = MultipleFitResult();
  UpdateBeamTable(scan);

  // PAPER.md 1, steps 1 and 3: valid readings as Cartesian points.
  const double lo = std::max(min_range_, scan.range_min);
  const double hi =
      scan.range_max > scan.range_min ? std::min(max_range_, scan.range_max) : max_range_;
  points_.clear();
  ranges_.clear();
  beams_.clear();
  const size_t n = scan.ranges.size();
  for (size_t i = 0; i < n; ++i) {
    const float r = scan.ranges[i];
    if (!(r >= lo && r < hi)) continue;  // also drops NaN
    points_.emplace_back(r * beam_cos_[i], r * beam_sin_[i]);
    ranges_.push_back(r);
    beams_.push_back(static_cast<int>(i));
  }

  // Steps 2 and 4.
  FindBreakpointGroups(points_.data(), ranges_.data(), beams_.data(), points_.size(),
                       scan.angle_increment, breakpoints_, &groups_);
  split_and_merge_.Run(points_.data(), groups_, split_merge_, &segments_);

  // Step 5, with the minimum points and length.
  fits_.clear();
  for (const IndexRange& s : segments_) {
    if (s.size() < min_points_) continue;
    fits_.emplace_back();
    SegmentFit& fit = fits_.back();
    FitSegment(points_.data() + s.begin, static_cast<size_t>(s.size()), breakpoints_.sigma_r,
               residual_noise_, &fit);
    if ((fit.line.last_point - fit.line.first_point).norm() < min_length_) fits_.pop_back();
  }

  // Step 6.
  if (multiple_enabled_) multiple_fit_ = FitMultipleLines(multiple_, fits_.data(), fits_.size());
  for (const SegmentFit& fit : fits_) out->lines.push_back(fit.line);
  FindCorners(out->lines, corner_max_gap_, corner_min_angle_, &corners_);
}

}  // namespace mrslam
