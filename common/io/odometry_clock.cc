#include "common/io/odometry_clock.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrslam {
namespace {

struct StampedPose {
  Time stamp;
  Pose2D pose;
};

// Reads the piecewise-linear odometry path at increasing times: each Read costs the
// samples it walks past, so reading every scan of a log costs one pass.
class PathReader {
 public:
  explicit PathReader(const std::vector<StampedPose>& path) : path_(path) {}

  // The pose at `t`, or nothing outside the path's stamps.
  std::optional<Pose2D> Read(Time t) {
    if (t < path_.front().stamp || t > path_.back().stamp) return std::nullopt;
    while (next_ + 1 < path_.size() && path_[next_].stamp < t) ++next_;
    if (next_ == 0) return path_[0].pose;
    const StampedPose& a = path_[next_ - 1];
    const StampedPose& b = path_[next_];
    const double span = (b.stamp - a.stamp).seconds();
    const double f = span > 0.0 ? (t - a.stamp).seconds() / span : 1.0;
    return Pose2D(a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
                  a.pose.theta + f * AngleDifference(b.pose.theta, a.pose.theta));
  }

 private:
  const std::vector<StampedPose>& path_;
  size_t next_ = 0;
};

double Mismatch(const Pose2D& expected, const Pose2D& got) {
  constexpr double kHeadingLeverM = 1.0;
  return std::hypot(expected.x - got.x, expected.y - got.y) +
         kHeadingLeverM * std::abs(AngleDifference(expected.theta, got.theta));
}

struct MeanMismatch {
  double mean_m = 0.0;
  size_t windows = 0;
};

MeanMismatch MismatchAt(Duration shift, const std::vector<StampedPose>& path,
                        const std::vector<Time>& scan_stamps,
                        const std::vector<Pose2D>& scan_odometry, int window) {
  PathReader start_reader(path), end_reader(path);
  double sum = 0.0;
  size_t count = 0;
  for (size_t end = window; end < scan_stamps.size(); ++end) {
    const size_t start = end - window;
    const std::optional<Pose2D> a = start_reader.Read(scan_stamps[start] + shift);
    const std::optional<Pose2D> b = end_reader.Read(scan_stamps[end] + shift);
    if (!a || !b) continue;
    sum += Mismatch(RelativePose(scan_odometry[start], scan_odometry[end]), RelativePose(*a, *b));
    ++count;
  }
  return {count > 0 ? sum / count : 0.0, count};
}

}  // namespace

std::optional<OdometryClockOffset> EstimateOdometryClockOffset(
    const std::vector<OdometrySample>& odometry, const std::vector<Time>& scan_stamps,
    const std::vector<Pose2D>& scan_odometry, const OdometryClockOptions& options) {
  constexpr size_t kMinSamples = 20;
  std::vector<StampedPose> path;
  for (const OdometrySample& sample : odometry) {
    if (sample.odom_from_robot && (path.empty() || sample.stamp > path.back().stamp)) {
      path.push_back({sample.stamp, *sample.odom_from_robot});
    }
  }
  if (path.size() < kMinSamples || scan_stamps.size() != scan_odometry.size() ||
      scan_stamps.size() < 2 * kMinSamples) {
    return std::nullopt;
  }
  std::vector<int64_t> periods;
  for (size_t i = 1; i < scan_stamps.size(); ++i) {
    if (scan_stamps[i] > scan_stamps[i - 1])
      periods.push_back((scan_stamps[i] - scan_stamps[i - 1]).ns());
  }
  if (periods.empty()) return std::nullopt;
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  const int64_t period_ns = periods[periods.size() / 2];
  const int window = static_cast<int>(std::clamp<int64_t>(
      options.window.ns() / period_ns, 1, static_cast<int64_t>(scan_stamps.size() - kMinSamples)));
  // The mismatch grows with the distance from the true shift (by the change of speed
  // over a window times it) until the shift passes a window's length, so a coarse search
  // finds its valley and finer ones, around the best so far, its bottom. A shift counts
  // only if it keeps at least half the windows that the best-covered shift keeps: one
  // that slides most scans off the path's ends would otherwise win on the few left.
  std::vector<std::pair<Duration, MeanMismatch>> tried;
  auto try_shifts = [&](Duration from, Duration to, Duration step) {
    for (Duration shift = from; shift <= to; shift += step) {
      tried.emplace_back(shift, MismatchAt(shift, path, scan_stamps, scan_odometry, window));
    }
  };
  auto best_of_tried = [&tried]() {
    size_t most_windows = 0;
    for (const auto& entry : tried) most_windows = std::max(most_windows, entry.second.windows);
    const std::pair<Duration, MeanMismatch>* best = nullptr;
    for (const auto& entry : tried) {
      if (entry.second.windows * 2 < most_windows || entry.second.windows == 0) continue;
      if (best == nullptr || entry.second.mean_m < best->second.mean_m ||
          (entry.second.mean_m == best->second.mean_m &&
           std::abs(entry.first.ns()) < std::abs(best->first.ns()))) {
        best = &entry;
      }
    }
    return best != nullptr ? std::optional(*best) : std::nullopt;
  };
  // Levels ten times finer each, down to `step` (OdometryClockOptions.search says from
  // where).
  const Duration fine = std::max(options.step, Duration::Milliseconds(1));
  const Duration coarsest = std::min(options.search / 10, options.window / 2);
  Duration level = fine;
  while (level <= coarsest / 10) level = level * 10;
  const int64_t coarse_steps = options.search.ns() / level.ns();
  try_shifts(level * -coarse_steps, level * coarse_steps, level);
  std::optional<std::pair<Duration, MeanMismatch>> bottom = best_of_tried();
  if (!bottom || bottom->second.windows < kMinSamples) return std::nullopt;
  while (level > fine) {
    const Duration around = bottom->first;
    const Duration finer = std::max(fine, level / 10);
    try_shifts(around - level, around + level, finer);
    level = finer;
    bottom = best_of_tried();
  }
  const MeanMismatch at_zero =
      MismatchAt(Duration::Zero(), path, scan_stamps, scan_odometry, window);
  OdometryClockOffset best;
  best.offset = bottom->first;
  best.mismatch_at_offset_m = bottom->second.mean_m;
  best.windows = bottom->second.windows;
  best.windows_at_zero = at_zero.windows;
  best.mismatch_at_zero_m =
      at_zero.windows > 0 ? at_zero.mean_m : std::numeric_limits<double>::infinity();
  // A robot that never moves matches at every shift: there is nothing to tell.
  if (at_zero.mean_m == 0.0 && best.mismatch_at_offset_m == 0.0) return std::nullopt;
  return best;
}

bool IsClockShift(const OdometryClockOffset& estimate) {
  return std::abs(estimate.offset.ns()) >= Duration::Milliseconds(20).ns() &&
         estimate.mismatch_at_offset_m * 2.0 <= estimate.mismatch_at_zero_m;
}

}  // namespace mrslam
