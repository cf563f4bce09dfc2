#include "common/holds/hold_evaluation.h"

#include <gtest/gtest.h>

namespace mrslam {
namespace {

constexpr double kTolerance = 1e-9;

class HoldEvaluationTest : public ::testing::Test {
 protected:
  // u = (t, t^2) at t = 0, 1, ..., n - 1 seconds.
  static ValueSegment Segment(int n, double t0 = 0.0) {
    ValueSegment segment;
    for (int k = 0; k < n; ++k) {
      const double t = t0 + k;
      segment.push_back(
          {Time::FromNanoseconds(static_cast<int64_t>(t * 1e9)), Eigen::Vector2d(t, t * t)});
    }
    return segment;
  }
};

TEST_F(HoldEvaluationTest, ZohErrorOnARampIsTheSquaredHorizon) {
  Status status;
  const auto rows = EvaluateExtrapolation({Segment(10)}, {"zoh", "lagrange1"}, 3, &status);
  ASSERT_TRUE(rows.has_value()) << status.message();
  ASSERT_EQ(rows->size(), 6u);
  for (int i = 1; i <= 3; ++i) {
    const ExtrapolationError& zoh = (*rows)[i - 1];
    EXPECT_EQ(zoh.hold, "zoh");
    EXPECT_EQ(zoh.horizon, i);
    EXPECT_NEAR(zoh.mse(0), static_cast<double>(i * i), kTolerance);  // (t + i - t)^2
    const ExtrapolationError& foh = (*rows)[3 + i - 1];
    EXPECT_NEAR(foh.mse(0), 0.0, kTolerance);  // a ramp is a line
    EXPECT_GT(foh.mse(1), 0.0);                // a parabola is not
    EXPECT_EQ(zoh.pairs, foh.pairs);           // same pairs for every hold
  }
  // Warm-up of one sample (the FOH's order), then k = 1..9 - i.
  EXPECT_EQ((*rows)[0].pairs, 8u);
  EXPECT_EQ((*rows)[2].pairs, 6u);
}

TEST_F(HoldEvaluationTest, SecondOrderLagrangeIsExactOnAParabola) {
  Status status;
  const auto rows =
      EvaluateExtrapolation({Segment(8), Segment(5, 100.0)}, {"lagrange2"}, 4, &status);
  ASSERT_TRUE(rows.has_value()) << status.message();
  for (const ExtrapolationError& row : *rows) {
    EXPECT_NEAR(row.mse(1), 0.0, 1e-12 * 1e4) << row.horizon;
  }
  // Segments do not mix: 8 - 2 - 1 + 5 - 2 - 1 pairs at horizon 1.
  EXPECT_EQ((*rows)[0].pairs, 7u);
}

TEST_F(HoldEvaluationTest, BadArgumentsAreReported) {
  Status status;
  EXPECT_FALSE(EvaluateExtrapolation({Segment(5)}, {"cubic"}, 2, &status).has_value());
  EXPECT_NE(status.message().find("unknown hold"), std::string::npos);
  EXPECT_FALSE(EvaluateExtrapolation({Segment(5)}, {"zoh"}, 0, &status).has_value());
  ValueSegment mixed = Segment(3);
  mixed[1].value = Eigen::Vector3d::Zero();
  EXPECT_FALSE(EvaluateExtrapolation({mixed}, {"zoh"}, 1, &status).has_value());
}

}  // namespace
}  // namespace mrslam
