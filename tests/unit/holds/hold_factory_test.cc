#include "common/holds/hold_factory.h"

#include <gtest/gtest.h>

namespace mrslam {
namespace {

TEST(HoldFactoryTest, DesignNamesGiveTheirPrimitiveAndOrder) {
  struct Case {
    const char* name;
    HoldPrimitive primitive;
    int order;
  };
  for (const Case& c :
       {Case{"zoh", HoldPrimitive::kZoh, 0}, Case{"foh", HoldPrimitive::kLagrange, 1},
        Case{"lagrange1", HoldPrimitive::kLagrange, 1},
        Case{"lagrange2", HoldPrimitive::kLagrange, 2},
        Case{"lagrange3", HoldPrimitive::kLagrange, 3}, Case{"spline2", HoldPrimitive::kSpline, 2},
        Case{"bezier2", HoldPrimitive::kBezier, 2}, Case{"taylor2", HoldPrimitive::kTaylor, 2},
        Case{"taylor0", HoldPrimitive::kZoh, 0}}) {
    HoldConfig config;
    ASSERT_TRUE(ApplyHoldName(c.name, &config).ok()) << c.name;
    EXPECT_EQ(config.primitive, c.primitive) << c.name;
    EXPECT_EQ(config.order, c.order) << c.name;
  }
}

TEST(HoldFactoryTest, NamesRoundTrip) {
  for (const std::string& name : StandardHoldNames()) {
    HoldConfig config;
    ASSERT_TRUE(ApplyHoldName(name, &config).ok());
    EXPECT_EQ(HoldName(config), name);
  }
}

TEST(HoldFactoryTest, UnknownNamesAreRejectedWithTheValidOnes) {
  HoldConfig config;
  for (const char* bad : {"", "lagrange", "lagrange7", "lagrange12", "spline-1", "cubic2"}) {
    const Status s = ApplyHoldName(bad, &config);
    EXPECT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("lagrangeN"), std::string::npos);
  }
}

TEST(HoldFactoryTest, OptionsGiveAHoldWithTheirSettings) {
  HoldOptions options;
  ASSERT_TRUE(ApplyHoldName("bezier3", &options).ok());
  options.set_max_horizon_s(0.25);
  options.set_beyond_horizon(HoldOptions::ZERO);
  Status status;
  std::optional<Hold> hold = MakeHold(options, 2, &status);
  ASSERT_TRUE(hold.has_value()) << status.message();
  EXPECT_EQ(hold->config().primitive, HoldPrimitive::kBezier);
  EXPECT_EQ(hold->capacity(), 4);
  EXPECT_EQ(hold->config().max_horizon, Duration::Milliseconds(250));
  EXPECT_EQ(hold->config().beyond_horizon, BeyondHorizon::kZero);
}

TEST(HoldFactoryTest, DefaultsAreTheFohWithAHalfSecondHorizon) {
  Status status;
  std::optional<HoldConfig> config = HoldConfigFromOptions(HoldOptions(), &status);
  ASSERT_TRUE(config.has_value()) << status.message();
  EXPECT_EQ(HoldName(*config), "lagrange1");
  EXPECT_EQ(config->max_horizon, Duration::Milliseconds(500));
}

TEST(HoldFactoryTest, OutOfRangeOptionsNameTheField) {
  HoldOptions options;
  options.set_order(9);
  Status status;
  EXPECT_FALSE(MakeHold(options, 2, &status).has_value());
  EXPECT_NE(status.message().find("order"), std::string::npos) << status.message();
  options.set_order(2);
  options.set_max_horizon_s(0.0);
  EXPECT_FALSE(MakeHold(options, 2, &status).has_value());
  EXPECT_NE(status.message().find("max_horizon_s"), std::string::npos) << status.message();
  options.set_max_horizon_s(1e7);  // would overflow the nanosecond Duration
  EXPECT_FALSE(MakeHold(options, 2, &status).has_value());
  EXPECT_NE(status.message().find("above the maximum"), std::string::npos) << status.message();
  options.set_max_horizon_s(0.5);
  EXPECT_FALSE(MakeHold(HoldOptions(), 0, &status).has_value());
}

}  // namespace
}  // namespace mrslam
