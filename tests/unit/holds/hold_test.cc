#include "common/holds/hold.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mrslam {
namespace {

constexpr double kExactTolerance = 1e-9;  // relative to values of order 1..100

Time At(double seconds) { return Time::FromNanoseconds(std::llround(seconds * 1e9)); }

HoldConfig Config(HoldPrimitive primitive, int order) {
  HoldConfig c;
  c.primitive = primitive;
  c.order = order;
  c.max_horizon = Duration::Max();
  return c;
}

// A vector polynomial of degree `degree`: each component its own random coefficients.
struct Polynomial {
  std::vector<Eigen::Vector3d> coefficients;
  Eigen::Vector3d operator()(double t) const {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    double p = 1.0;
    for (const Eigen::Vector3d& c : coefficients) {
      u += c * p;
      p *= t;
    }
    return u;
  }
};

class HoldTest : public ::testing::Test {
 protected:
  Polynomial RandomPolynomial(int degree) {
    std::uniform_real_distribution<double> coefficient(-2.0, 2.0);
    Polynomial p;
    for (int k = 0; k <= degree; ++k) {
      p.coefficients.emplace_back(coefficient(rng_), coefficient(rng_), coefficient(rng_));
    }
    return p;
  }
  // Non-uniform stamps starting at t0 with gaps in [0.05, 0.2] s, whole nanoseconds (so
  // that a stamp and the time the polynomial is evaluated at are the same number).
  std::vector<double> RandomStamps(int n, double t0) {
    std::uniform_int_distribution<int64_t> gap_ns(50000000, 200000000);
    std::vector<double> t = {t0};
    for (int i = 1; i < n; ++i) t.push_back(t.back() + gap_ns(rng_) * 1e-9);
    return t;
  }
  std::mt19937_64 rng_{20080601};
};

TEST_F(HoldTest, LagrangeOfOrderNReproducesDegreeNPolynomialsWithNonUniformStamps) {
  for (int order = 0; order <= HoldConfig::kMaxOrder; ++order) {
    for (int trial = 0; trial < 20; ++trial) {
      const Polynomial p = RandomPolynomial(order);
      Hold hold(Config(HoldPrimitive::kLagrange, order), 3);
      // Stamps far from zero (a log epoch): the hold works relative to the newest one.
      const Time epoch = Time::FromNanoseconds(1082399386623221000);
      for (double t : RandomStamps(order + 3, 0.0)) {
        const Time stamp = epoch + Duration::Seconds(t);
        ASSERT_TRUE(hold.AddSample(stamp, p((stamp - epoch).seconds())).ok());
      }
      for (double ahead : {0.0, 0.01, 0.1, 0.37, 1.0}) {
        const Time query = hold.newest_stamp() + Duration::Seconds(ahead);
        const Hold::Output out = hold.Evaluate(query);
        const Eigen::Vector3d expected = p((query - epoch).seconds());
        EXPECT_LT((out.value - expected).norm(), kExactTolerance * (1.0 + expected.norm()))
            << "order " << order << " ahead " << ahead;
      }
    }
  }
}

TEST_F(HoldTest, TaylorWithInterpolantDerivativesReproducesDegreeNPolynomials) {
  for (int order = 0; order <= 3; ++order) {
    const Polynomial p = RandomPolynomial(order);
    HoldConfig config = Config(HoldPrimitive::kTaylor, order);
    config.taylor_derivatives = TaylorDerivatives::kInterpolant;
    Hold hold(config, 3);
    for (double t : RandomStamps(order + 1, 0.0)) ASSERT_TRUE(hold.AddSample(At(t), p(t)).ok());
    for (double ahead : {0.05, 0.3, 0.8}) {
      const Time query = hold.newest_stamp() + Duration::Seconds(ahead);
      EXPECT_LT((hold.Evaluate(query).value - p(query.seconds())).norm(), kExactTolerance)
          << "order " << order;
    }
  }
}

TEST_F(HoldTest, TaylorWithBackwardDifferencesIsExactForLinesOnly) {
  for (int order = 1; order <= 3; ++order) {
    const Polynomial line = RandomPolynomial(1);
    Hold hold(Config(HoldPrimitive::kTaylor, order), 3);
    for (double t : RandomStamps(order + 1, 0.0)) {
      ASSERT_TRUE(hold.AddSample(At(t), line(t)).ok());
    }
    const Time query = hold.newest_stamp() + Duration::Milliseconds(450);
    EXPECT_LT((hold.Evaluate(query).value - line(query.seconds())).norm(), kExactTolerance);
  }
  // A parabola is not reproduced (hand value 8 instead of 9, hold_primitives.h).
  Hold hold(Config(HoldPrimitive::kTaylor, 2), 1);
  for (double t : {0.0, 1.0, 2.0})
    ASSERT_TRUE(hold.AddSample(At(t), Eigen::VectorXd::Constant(1, t * t)).ok());
  EXPECT_NEAR(hold.Evaluate(At(3.0)).value(0), 8.0, kExactTolerance);
}

TEST_F(HoldTest, ZohReturnsTheLastSampleAtAnyTime) {
  HoldConfig config = Config(HoldPrimitive::kZoh, 3);  // the order is ignored
  Hold hold(config, 2);
  EXPECT_EQ(hold.capacity(), 1);
  ASSERT_TRUE(hold.AddSample(At(1.0), Eigen::Vector2d(0.5, -0.1)).ok());
  ASSERT_TRUE(hold.AddSample(At(1.1), Eigen::Vector2d(0.7, 0.2)).ok());
  for (double t : {1.1, 1.2, 3.0, 100.0}) {
    const Hold::Output out = hold.Evaluate(At(t));
    EXPECT_EQ(out.value, Eigen::Vector2d(0.7, 0.2)) << t;
  }
}

TEST_F(HoldTest, SampleStampGivesFreshStatusAndTheSampleItself) {
  Hold hold(Config(HoldPrimitive::kBezier, 2), 2);
  ASSERT_TRUE(hold.AddSample(At(1.0), Eigen::Vector2d(1.0, 2.0)).ok());
  ASSERT_TRUE(hold.AddSample(At(1.1), Eigen::Vector2d(3.0, 4.0)).ok());
  const Hold::Output out = hold.Evaluate(At(1.1));
  EXPECT_EQ(out.status, HoldStatus::kFresh);
  EXPECT_EQ(out.value, Eigen::Vector2d(3.0, 4.0));
  EXPECT_EQ(hold.Evaluate(At(1.15)).status, HoldStatus::kExtrapolated);
}

TEST_F(HoldTest, RunsAtReducedOrderUntilTheRegisterIsFull) {
  Hold hold(Config(HoldPrimitive::kLagrange, 2), 1);
  ASSERT_TRUE(hold.AddSample(At(0.0), Eigen::VectorXd::Constant(1, 1.0)).ok());
  EXPECT_EQ(hold.degree(), 0);
  EXPECT_NEAR(hold.Evaluate(At(0.5)).value(0), 1.0, kExactTolerance);  // ZOH with one sample
  ASSERT_TRUE(hold.AddSample(At(1.0), Eigen::VectorXd::Constant(1, 2.0)).ok());
  EXPECT_EQ(hold.degree(), 1);
  EXPECT_NEAR(hold.Evaluate(At(1.5)).value(0), 2.5, kExactTolerance);  // FOH with two
  ASSERT_TRUE(hold.AddSample(At(2.0), Eigen::VectorXd::Constant(1, 4.0)).ok());
  ASSERT_TRUE(hold.AddSample(At(3.0), Eigen::VectorXd::Constant(1, 9.0)).ok());
  EXPECT_EQ(hold.size(), 3);  // shift register keeps n + 1 = 3
  // Through (1, 2), (2, 4), (3, 9): p(4) = 9 + 5 + 3 * ... Newton: f[3,2] = 5, f[3,2,1] = 1.5,
  // p(4) = 9 + 5 * 1 + 1.5 * 1 * 2 = 17.
  EXPECT_NEAR(hold.Evaluate(At(4.0)).value(0), 17.0, kExactTolerance);
}

TEST_F(HoldTest, StaleAndDuplicateSamplesAreRejectedWithAReason) {
  Hold hold(Config(HoldPrimitive::kLagrange, 1), 2);
  ASSERT_TRUE(hold.AddSample(At(2.0), Eigen::Vector2d(1.0, 0.0)).ok());
  const Status stale = hold.AddSample(At(1.5), Eigen::Vector2d(9.0, 9.0));
  EXPECT_FALSE(stale.ok());
  EXPECT_NE(stale.message().find("stale"), std::string::npos) << stale.message();
  EXPECT_FALSE(hold.AddSample(At(2.0), Eigen::Vector2d(9.0, 9.0)).ok());
  // The register is unchanged.
  EXPECT_EQ(hold.size(), 1);
  EXPECT_EQ(hold.Evaluate(At(2.0)).value, Eigen::Vector2d(1.0, 0.0));
}

TEST_F(HoldTest, WrongDimensionAndNonFiniteSamplesAreRejected) {
  Hold hold(Config(HoldPrimitive::kLagrange, 1), 2);
  EXPECT_FALSE(hold.AddSample(At(1.0), Eigen::Vector3d(1.0, 2.0, 3.0)).ok());
  EXPECT_FALSE(hold.AddSample(At(1.0), Eigen::Vector2d(NAN, 0.0)).ok());
  EXPECT_TRUE(hold.empty());
}

TEST_F(HoldTest, EmptyHoldAndQueriesBeforeTheNewestSampleSaySo) {
  Hold hold(Config(HoldPrimitive::kLagrange, 2), 2);
  Hold::Output out = hold.Evaluate(At(1.0));
  EXPECT_EQ(out.status, HoldStatus::kEmpty);
  EXPECT_EQ(out.value, Eigen::Vector2d::Zero());
  ASSERT_TRUE(hold.AddSample(At(1.0), Eigen::Vector2d(1.0, 2.0)).ok());
  out = hold.Evaluate(At(0.9));
  EXPECT_EQ(out.status, HoldStatus::kBeforeNewestSample);
  EXPECT_FALSE(HoldAnswered(out.status));
}

class HoldHorizonTest : public ::testing::TestWithParam<BeyondHorizon> {};

TEST_P(HoldHorizonTest, StopsExtrapolatingPastTheHorizonAndSaysSo) {
  HoldConfig config;
  config.primitive = HoldPrimitive::kLagrange;
  config.order = 1;
  config.max_horizon = Duration::Milliseconds(300);
  config.beyond_horizon = GetParam();
  Hold hold(config, 1);
  // u = 2 t: slope 2 per second.
  ASSERT_TRUE(hold.AddSample(At(0.0), Eigen::VectorXd::Constant(1, 0.0)).ok());
  ASSERT_TRUE(hold.AddSample(At(0.1), Eigen::VectorXd::Constant(1, 0.2)).ok());
  const Hold::Output inside = hold.Evaluate(At(0.4));
  EXPECT_EQ(inside.status, HoldStatus::kExtrapolated);
  EXPECT_NEAR(inside.value(0), 0.8, kExactTolerance);
  for (double t : {0.41, 1.0, 1000.0}) {
    const Hold::Output out = hold.Evaluate(At(t));
    EXPECT_EQ(out.status, HoldStatus::kHorizonExceeded);
    EXPECT_TRUE(HoldAnswered(out.status));
    switch (GetParam()) {
      case BeyondHorizon::kValueAtHorizon:
        EXPECT_NEAR(out.value(0), 0.8, kExactTolerance);
        break;
      case BeyondHorizon::kLastSample:
        EXPECT_NEAR(out.value(0), 0.2, kExactTolerance);
        break;
      case BeyondHorizon::kZero:
        EXPECT_EQ(out.value(0), 0.0);
        break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllPolicies, HoldHorizonTest,
                         ::testing::Values(BeyondHorizon::kValueAtHorizon,
                                           BeyondHorizon::kLastSample, BeyondHorizon::kZero));

TEST_F(HoldTest, VectorComponentsAreHeldIndependently) {
  // (v, w, left, right) in one hold: each component follows its own line.
  Hold hold(Config(HoldPrimitive::kLagrange, 1), 4);
  Eigen::Vector4d slope(1.0, -0.5, 0.0, 3.0), offset(0.2, 0.1, 0.7, -1.0);
  for (double t : {0.0, 0.13}) ASSERT_TRUE(hold.AddSample(At(t), offset + slope * t).ok());
  const Eigen::VectorXd out = hold.Evaluate(At(0.5)).value;
  EXPECT_LT((out - (offset + slope * 0.5)).norm(), kExactTolerance);
}

TEST_F(HoldTest, ResetForgetsTheRegister) {
  Hold hold(Config(HoldPrimitive::kLagrange, 2), 1);
  ASSERT_TRUE(hold.AddSample(At(0.0), Eigen::VectorXd::Constant(1, 5.0)).ok());
  hold.Reset();
  EXPECT_TRUE(hold.empty());
  EXPECT_TRUE(hold.AddSample(At(-1.0), Eigen::VectorXd::Constant(1, 1.0)).ok());
}

TEST_F(HoldTest, EvaluateReusesTheCallersVector) {
  Hold hold(Config(HoldPrimitive::kSpline, 2), 2);
  for (double t : {0.0, 0.1, 0.25}) {
    ASSERT_TRUE(hold.AddSample(At(t), Eigen::Vector2d(t, -t)).ok());
  }
  Eigen::VectorXd value(2);
  const double* data = value.data();
  EXPECT_EQ(hold.Evaluate(At(0.3), &value), HoldStatus::kExtrapolated);
  EXPECT_EQ(value.data(), data);
  EXPECT_NEAR(value(0), 0.3, kExactTolerance);  // a spline through collinear points is the line
}

}  // namespace
}  // namespace mrslam
