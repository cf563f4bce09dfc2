#include "common/lines/multiple_line_fit.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/geometry/angle.h"
#include "common/lines/line_extractor.h"
#include "tests/unit/lines/room_scan.h"

namespace mrslam {
namespace {

constexpr double kExactTolerance = 1e-9;

SegmentFit FitPoints(const Line2D& line, double s0, double length, int n, double sigma,
                     std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector2d normal = line.normal(), tangent(-normal.y(), normal.x());
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < n; ++i) {
    points.push_back(
        line.rho * normal + (s0 + length * i / (n - 1)) * tangent +
        (sigma > 0 ? Eigen::Vector2d(noise(*rng), noise(*rng)) : Eigen::Vector2d::Zero()));
  }
  SegmentFit fit;
  FitSegment(points.data(), points.size(), 0.01, false, &fit);
  return fit;
}

class MultipleLineFitTest : public ::testing::Test {
 protected:
  std::mt19937 rng_{7};
  MultipleFitParams params_;
};

TEST_F(MultipleLineFitTest, OneLineAloneGivesTheSingleFit) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 100; ++trial) {
    SegmentFit fit =
        FitPoints(CanonicalLine(0.5 + trial * 0.05, angle(rng_)), -1.0, 2.0, 30, 0.02, &rng_);
    const LineFeature single = fit.line;
    const MultipleFitResult result = FitMultipleLines(params_, &fit, 1);
    EXPECT_EQ(result.reference, 0);
    EXPECT_EQ(result.constrained, 1);
    EXPECT_NEAR(fit.line.rho, single.rho, kExactTolerance);
    EXPECT_NEAR(AngleDifference(fit.line.theta, single.theta), 0.0, kExactTolerance);
    EXPECT_NEAR((fit.line.first_point - single.first_point).norm(), 0.0, kExactTolerance);
  }
}

TEST_F(MultipleLineFitTest, ConstrainsOrthogonalLinesAndLeavesOthersAlone) {
  std::vector<SegmentFit> fits = {
      FitPoints(CanonicalLine(2.0, 0.0), -2.0, 4.0, 80, 0.0, &rng_),               // reference
      FitPoints(CanonicalLine(1.5, kPi / 2.0 + 0.03), -1.0, 2.0, 30, 0.0, &rng_),  // ~90 deg
      FitPoints(CanonicalLine(1.0, DegToRad(45.0)), -0.5, 1.0, 20, 0.0, &rng_),    // free
  };
  const LineFeature free_before = fits[2].line;
  const MultipleFitResult result = FitMultipleLines(params_, fits.data(), fits.size());
  EXPECT_EQ(result.reference, 0);
  EXPECT_EQ(result.constrained, 2);
  // The two constrained lines are now exactly orthogonal.
  EXPECT_NEAR(std::abs(AngleDifference(fits[1].line.theta, fits[0].line.theta)), kPi / 2.0,
              kExactTolerance);
  EXPECT_NEAR(fits[2].line.theta, free_before.theta, 0.0);
  EXPECT_NEAR(fits[2].line.rho, free_before.rho, 0.0);
  // The long wall weighs more: the shared angle moved little from it.
  EXPECT_LT(std::abs(fits[0].line.theta), 0.01);
}

TEST_F(MultipleLineFitTest, NoiselessRectangleIsRecoveredExactly) {
  const double rotation = 0.3;
  std::vector<SegmentFit> fits;
  const double rhos[] = {2.0, 1.0, 3.0, 1.5};
  for (int k = 0; k < 4; ++k) {
    fits.push_back(
        FitPoints(CanonicalLine(rhos[k], rotation + k * kPi / 2.0), -0.5, 1.0, 20, 0.0, &rng_));
  }
  FitMultipleLines(params_, fits.data(), fits.size());
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(fits[k].line.rho, rhos[k], kExactTolerance);
    EXPECT_NEAR(AngleDifference(fits[k].line.theta, rotation + k * kPi / 2.0), 0.0,
                kExactTolerance);
  }
}

TEST_F(MultipleLineFitTest, TheConsistencyTestLeavesACurvesChordAlone) {
  // A chord of a curved wall, 3 deg off the wall it joins: within the article's 5 deg
  // tolerance, but both are measured to a fraction of a degree.
  auto chord_and_wall = [&] {
    return std::vector<SegmentFit>{
        FitPoints(CanonicalLine(2.0, 0.0), -2.0, 4.0, 80, 0.002, &rng_),             // reference
        FitPoints(CanonicalLine(2.0, DegToRad(3.0)), 2.0, 2.0, 40, 0.002, &rng_),  // chord
    };
  };
  std::vector<SegmentFit> article = chord_and_wall();
  EXPECT_EQ(FitMultipleLines(params_, article.data(), article.size()).constrained, 2);
  EXPECT_NEAR(AngleDifference(article[1].line.theta, article[0].line.theta), 0.0, kExactTolerance);

  params_.consistency_chi2 = 9.0;
  std::vector<SegmentFit> tested = chord_and_wall();
  const LineFeature chord_before = tested[1].line;
  EXPECT_EQ(FitMultipleLines(params_, tested.data(), tested.size()).constrained, 1);
  EXPECT_EQ(tested[1].line.theta, chord_before.theta);
  EXPECT_NEAR(RadToDeg(AngleDifference(tested[1].line.theta, tested[0].line.theta)), 3.0, 0.2);
}

TEST_F(MultipleLineFitTest, TheConsistencyTestStillConstrainsTrulyOrthogonalWalls) {
  // Walls that are orthogonal, measured with the noise their fits assume (1 cm): the
  // chi-square 9 test (3 sigma) keeps about 99.7 % of them constrained.
  params_.consistency_chi2 = 9.0;
  constexpr int kTrials = 200;
  int both = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double rotation = trial * 0.03;
    std::vector<SegmentFit> fits = {
        FitPoints(CanonicalLine(2.0, rotation), -2.0, 4.0, 80, 0.01 / std::sqrt(2.0), &rng_),
        FitPoints(CanonicalLine(1.5, rotation + kPi / 2.0), -1.0, 2.0, 40, 0.01 / std::sqrt(2.0),
                  &rng_),
    };
    if (FitMultipleLines(params_, fits.data(), fits.size()).constrained == 2) ++both;
  }
  EXPECT_GE(both, kTrials * 95 / 100);
}

// PAPER.md 1: the article's Figure 1 claim, over many noisy rooms.
TEST_F(MultipleLineFitTest, InARectangularRoomTheMultipleFitHasLowerAngleError) {
  constexpr int kRooms = 300;
  constexpr double kSigmaR = 0.02;
  lines::LineExtractionOptions single_options, multiple_options;
  single_options.mutable_multiple()->set_enabled(false);
  LineExtractor single(single_options), multiple(multiple_options);
  const testing::Room room;
  std::uniform_real_distribution<double> position(-1.0, 1.0), heading(-kPi, kPi);
  double single_sq = 0.0, multiple_sq = 0.0;
  int matched = 0;
  LineScan single_lines, multiple_lines;
  for (int trial = 0; trial < kRooms; ++trial) {
    const Pose2D room_from_laser(position(rng_), position(rng_), heading(rng_));
    const LaserScan scan = testing::ScanRoom(room, room_from_laser, 361, kPi, kSigmaR, &rng_);
    single.Extract(scan, &single_lines);
    multiple.Extract(scan, &multiple_lines);
    ASSERT_EQ(single_lines.lines.size(), multiple_lines.lines.size());
    for (size_t i = 0; i < single_lines.lines.size(); ++i) {
      // Nearest true wall, in the laser frame.
      double best = 1e9, single_err = 0.0, multiple_err = 0.0;
      for (const Line2D& wall : room.Walls()) {
        const Line2D truth = TransformLine(room_from_laser.inverse(), wall);
        const LineFeature& s = single_lines.lines[i];
        const Eigen::Vector2d r = LineResidual({s.rho, s.theta}, truth);
        if (r.norm() < best) {
          best = r.norm();
          single_err = r.y();
          const LineFeature& m = multiple_lines.lines[i];
          multiple_err = LineResidual({m.rho, m.theta}, truth).y();
        }
      }
      single_sq += single_err * single_err;
      multiple_sq += multiple_err * multiple_err;
      ++matched;
    }
  }
  ASSERT_GT(matched, 2 * kRooms);
  EXPECT_LT(multiple_sq, single_sq);
  RecordProperty("single_angle_mse", std::to_string(single_sq / matched));
  RecordProperty("multiple_angle_mse", std::to_string(multiple_sq / matched));
}

}  // namespace
}  // namespace mrslam
