#include "common/slam/landmark_store.h"

#include <gtest/gtest.h>

namespace mrslam::slam {
namespace {

LineLandmark WallAtX(double x, uint64_t id) {
  LineLandmark landmark;
  landmark.id = id;
  landmark.line = {x, 0.0};
  landmark.first_point = {x, 0.0};
  landmark.last_point = {x, 1.0};
  return landmark;
}

class LandmarkStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < 40; ++i) store_.Add(WallAtX(10.0 * i, i));
  }
  LandmarkStore store_;
};

TEST_F(LandmarkStoreTest, ModifyingOneCopyNeverChangesAnother) {
  LandmarkStore copy = store_;
  EXPECT_TRUE(copy.SharesChunkWith(store_, 0));
  copy.Mutable(3)->line.rho = -99.0;
  copy.Remove(20);
  copy.Add(WallAtX(1000.0, 99));
  EXPECT_EQ(store_.at(3).line.rho, 30.0);
  EXPECT_TRUE(store_.at(20).alive);
  EXPECT_EQ(store_.num_slots(), 40u);
  EXPECT_EQ(store_.num_alive(), 40u);
  EXPECT_EQ(copy.num_alive(), 40u);
  EXPECT_EQ(copy.at(3).line.rho, -99.0);
  // Only the touched chunks were copied.
  EXPECT_FALSE(copy.SharesChunkWith(store_, 0));
  EXPECT_FALSE(copy.SharesChunkWith(store_, 1));  // slot 20
  EXPECT_FALSE(copy.SharesChunkWith(store_, 2));  // slots 32..39 plus the new one
  LandmarkStore third = store_;
  third.Mutable(35)->hits = 5;
  EXPECT_TRUE(third.SharesChunkWith(store_, 0));
  EXPECT_EQ(store_.at(35).hits, 0u);
}

TEST_F(LandmarkStoreTest, GridIndexChangesStayInTheirCopy) {
  LandmarkStore copy = store_;
  // Stretch landmark 0 in the copy up to y = 30: only the copy finds it there.
  LineLandmark* landmark = copy.Mutable(0);
  landmark->last_point = {0.0, 30.0};
  copy.Reindex(0);
  std::vector<uint32_t> found;
  copy.Query({0.0, 29.0}, {0.0, 29.0}, 0.5, &found);
  EXPECT_EQ(found, std::vector<uint32_t>{0});
  store_.Query({0.0, 29.0}, {0.0, 29.0}, 0.5, &found);
  EXPECT_TRUE(found.empty());
}

TEST_F(LandmarkStoreTest, QueryFindsOnlyNearbyLiveLandmarks) {
  std::vector<uint32_t> found;
  store_.Query({100.0, 0.5}, {100.0, 0.5}, 3.0, &found);
  EXPECT_EQ(found, std::vector<uint32_t>{10});
  store_.Query({95.0, 0.5}, {115.0, 0.5}, 1.0, &found);
  EXPECT_EQ(found, (std::vector<uint32_t>{10, 11}));
  store_.Remove(10);
  store_.Query({100.0, 0.5}, {100.0, 0.5}, 3.0, &found);
  EXPECT_TRUE(found.empty());
  EXPECT_EQ(store_.num_alive(), 39u);
}

}  // namespace
}  // namespace mrslam::slam
