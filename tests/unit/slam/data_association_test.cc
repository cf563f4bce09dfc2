#include "common/slam/data_association.h"

#include <gtest/gtest.h>

namespace mrslam::slam {
namespace {

LineLandmark Wall(double rho, double theta, Eigen::Vector2d a, Eigen::Vector2d b) {
  LineLandmark landmark;
  landmark.line = CanonicalLine(rho, theta);
  landmark.covariance << 1e-4, 0.0, 0.0, 1e-5;
  landmark.first_point = a;
  landmark.last_point = b;
  return landmark;
}

LineMeasurement Seen(double rho, double theta, Eigen::Vector2d a, Eigen::Vector2d b) {
  LineMeasurement z;
  z.line = CanonicalLine(rho, theta);
  z.covariance << 4e-4, 0.0, 0.0, 3e-4;
  z.first_point = a;
  z.last_point = b;
  return z;
}

class DataAssociationTest : public ::testing::Test {
 protected:
  std::vector<uint32_t> AllSlots() const {
    std::vector<uint32_t> slots;
    for (uint32_t s = 0; s < store_.num_slots(); ++s) slots.push_back(s);
    return slots;
  }
  LandmarkStore store_;
  AssociationOptions options_;
  std::vector<LineAssociation> result_;
};

TEST_F(DataAssociationTest, PicksTheRightLandmarkUnderTheFlip) {
  // The robot stands 2 cm above the wall y = 0.02: the measured canonical line points the
  // other way from the map line (rho ~ 0 flips).
  const uint32_t wall = store_.Add(Wall(0.02, kPi / 2, {-3, 0.02}, {3, 0.02}));
  store_.Add(Wall(0.3, -kPi / 2, {-3, -0.3}, {3, -0.3}));  // a parallel wall 32 cm away
  store_.Add(Wall(3.0, 0.0, {3, -3}, {3, 3}));
  const Pose2D pose(0.0, 0.04, 0.0);
  AssociateLines({Seen(0.02, -kPi / 2, {-2, -0.02}, {2, -0.02})}, pose, Eigen::Matrix3d::Zero(),
                 store_, AllSlots(), options_, &result_);
  ASSERT_EQ(result_.size(), 1u);
  EXPECT_EQ(result_[0].slot, static_cast<int64_t>(wall));
  EXPECT_LT(result_[0].mahalanobis2, 1.0);
}

TEST_F(DataAssociationTest, RejectsAFarParallelWall) {
  store_.Add(Wall(2.0, kPi / 2, {-5, 2}, {5, 2}));
  // A wall 1 m beyond the mapped one, same direction.
  AssociateLines({Seen(3.0, kPi / 2, {-1, 3}, {1, 3})}, Pose2D(), Eigen::Matrix3d::Zero(), store_,
                 AllSlots(), options_, &result_);
  EXPECT_EQ(result_[0].slot, -1);
}

TEST_F(DataAssociationTest, RejectsACollinearWallThatDoesNotOverlap) {
  store_.Add(Wall(2.0, kPi / 2, {20, 2}, {25, 2}));  // same line, 20 m further on
  AssociateLines({Seen(2.0, kPi / 2, {-1, 2}, {3, 2})}, Pose2D(), Eigen::Matrix3d::Zero(), store_,
                 AllSlots(), options_, &result_);
  EXPECT_EQ(result_[0].slot, -1);
  EXPECT_TRUE(std::isinf(result_[0].nearest_mahalanobis2));
}

TEST_F(DataAssociationTest, GivesEachLandmarkAtMostOneMeasurement) {
  const uint32_t wall = store_.Add(Wall(2.0, 0.0, {2, -3}, {2, 3}));
  // Two measurements of the same wall: the better one wins, the other is left unmatched.
  AssociateLines({Seen(2.03, 0.0, {2.03, -1}, {2.03, 1}), Seen(2.001, 0.0, {2, 1}, {2, 2})},
                 Pose2D(), Eigen::Matrix3d::Zero(), store_, AllSlots(), options_, &result_);
  EXPECT_EQ(result_[1].slot, static_cast<int64_t>(wall));
  EXPECT_EQ(result_[0].slot, -1);
  EXPECT_LT(result_[0].nearest_mahalanobis2, options_.gate_chi2);
}

TEST_F(DataAssociationTest, PoseUncertaintyWidensTheGate) {
  store_.Add(Wall(2.0, 0.0, {2, -3}, {2, 3}));
  const std::vector<LineMeasurement> z = {Seen(2.3, 0.0, {2.3, -1}, {2.3, 1})};
  AssociateLines(z, Pose2D(), Eigen::Matrix3d::Zero(), store_, AllSlots(), options_, &result_);
  EXPECT_EQ(result_[0].slot, -1);
  const Eigen::Matrix3d pose_cov = Eigen::Vector3d(0.04, 0.04, 1e-4).asDiagonal();
  AssociateLines(z, Pose2D(), pose_cov, store_, AllSlots(), options_, &result_);
  EXPECT_EQ(result_[0].slot, 0);
}

}  // namespace
}  // namespace mrslam::slam
