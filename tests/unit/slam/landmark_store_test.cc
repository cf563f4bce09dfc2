#include "common/slam/landmark_store.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/geometry/angle.h"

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

TEST_F(LandmarkStoreTest, ACopyKeepsSharingTheGridIndexUntilItRegistersALandmarkAnew) {
  LandmarkStore copy = store_;
  EXPECT_TRUE(copy.SharesCellIndexWith(store_));
  // A wall refined within the cells it was registered in: nothing to register.
  copy.Mutable(3)->line.rho = 30.01;
  copy.Mutable(3)->last_point = {30.0, 1.5};
  copy.Reindex(3);
  EXPECT_TRUE(copy.SharesCellIndexWith(store_));
  // Extended into the next cell (2 m cells): the copy gets an index of its own.
  copy.Mutable(3)->last_point = {30.0, 2.5};
  copy.Reindex(3);
  EXPECT_FALSE(copy.SharesCellIndexWith(store_));
  std::vector<uint32_t> found;
  // Only cells of iy 1 (y from 2 to 4) touch the disk: the extension's, not the one the
  // wall started in.
  copy.Query({30.0, 3.0}, {30.0, 3.0}, 0.5, &found);
  EXPECT_EQ(found, std::vector<uint32_t>{3});
  store_.Query({30.0, 3.0}, {30.0, 3.0}, 0.5, &found);
  EXPECT_TRUE(found.empty());
  store_.Query({30.0, 0.5}, {30.0, 0.5}, 0.5, &found);
  EXPECT_EQ(found, std::vector<uint32_t>{3});
}

TEST(LandmarkStoreRemovalTest, RemovalsAcrossWordsOfTheAliveBitsStayInTheirCopy) {
  // 130 walls two or more 2 m cells apart along x (a query's reach of one cell finds one):
  // the alive bits take three 64-bit words.
  LandmarkStore store(2.0);
  for (int i = 0; i < 130; ++i) store.Add(WallAtX(5.0 * i + 0.5, i));
  LandmarkStore copy = store;
  for (uint32_t slot : {0u, 63u, 64u, 129u}) copy.Remove(slot);
  copy.Remove(64);  // twice: counted once
  EXPECT_EQ(copy.num_alive(), 126u);
  EXPECT_EQ(store.num_alive(), 130u);
  std::vector<uint32_t> found;
  for (uint32_t slot = 0; slot < 130; ++slot) {
    const Eigen::Vector2d middle(5.0 * slot + 0.5, 0.5);
    const bool removed = slot == 0 || slot == 63 || slot == 64 || slot == 129;
    EXPECT_EQ(copy.IsAlive(slot), !removed) << slot;
    EXPECT_EQ(copy.at(slot).alive, !removed) << slot;
    EXPECT_TRUE(store.IsAlive(slot)) << slot;
    copy.Query(middle, middle, 0.5, &found);
    EXPECT_EQ(found, removed ? std::vector<uint32_t>{} : std::vector<uint32_t>{slot}) << slot;
    store.Query(middle, middle, 0.5, &found);
    EXPECT_EQ(found, std::vector<uint32_t>{slot}) << slot;
  }
  std::vector<LineLandmark> alive = copy.AliveLandmarks();
  ASSERT_EQ(alive.size(), 126u);
  EXPECT_EQ(alive.front().id, 1u);
  EXPECT_EQ(alive.back().id, 128u);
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

TEST(LandmarkStorePointQueryTest, AWallAcrossManyCellsComesOnceFromEachStoreInTurn) {
  // 12 m walls cross six or seven 2 m cells each; two stores of different sizes queried
  // in turn (their slot numbers overlap) each give every one of their walls once.
  const auto walls = [](int count) {
    LandmarkStore store(2.0);
    for (int k = 0; k < count; ++k) {
      LineLandmark landmark;
      landmark.id = k;
      landmark.first_point = Eigen::Vector2d(-6.0, 0.5 * k);
      landmark.last_point = Eigen::Vector2d(6.0, 0.5 * k);
      landmark.line = {0.5 * k, kPi / 2};
      store.Add(landmark);
    }
    return store;
  };
  LandmarkStore small = walls(3), large = walls(20);
  std::vector<uint32_t> expected_small = {0, 1, 2}, expected_large(20), found;
  for (uint32_t k = 0; k < 20; ++k) expected_large[k] = k;
  for (int round = 0; round < 3; ++round) {
    large.Query({0.0, 5.0}, {0.0, 5.0}, 12.0, &found);
    EXPECT_EQ(found, expected_large);
    small.Query({0.0, 0.0}, {0.0, 0.0}, 12.0, &found);
    EXPECT_EQ(found, expected_small);
    large.Query({-8.0, 5.0}, {8.0, 5.0}, 6.0, &found);  // the segment path
    EXPECT_EQ(found, expected_large);
  }
}

TEST(LandmarkStorePointQueryTest, TakesTheCellsItsDiskTouchesNotTheCornersOfItsSquare) {
  // Around (1, 1) with a radius of 8 m (a reach of 4 cells of 2 m): cell (4, 4) is in the
  // square of cells but 9.9 m away at its nearest; cells (0, 4) and (4, 0), 7 m away, and
  // (-3, 3), whose nearest corner (-4, 6) is 7.07 m away, touch the disk.
  LandmarkStore store(2.0);
  const auto wall_in_cell = [&store](int ix, int iy) {
    LineLandmark landmark;
    landmark.first_point = Eigen::Vector2d(2.0 * ix + 0.9, 2.0 * iy + 0.9);
    landmark.last_point = Eigen::Vector2d(2.0 * ix + 1.1, 2.0 * iy + 0.9);
    landmark.line = {std::abs(landmark.first_point.y()), kPi / 2};
    return store.Add(landmark);
  };
  const uint32_t corner = wall_in_cell(4, 4), top = wall_in_cell(0, 4);
  const uint32_t right = wall_in_cell(4, 0), left = wall_in_cell(-3, 3);
  const uint32_t beyond_left = wall_in_cell(-4, 3);  // nearest corner (-6, 6): 8.6 m
  std::vector<uint32_t> found;
  store.Query({1.0, 1.0}, {1.0, 1.0}, 8.0, &found);
  EXPECT_EQ(found, (std::vector<uint32_t>{top, right, left}));
  store.Query({1.0, 1.0}, {1.0, 1.0}, 10.0, &found);  // a disk that reaches all five
  EXPECT_EQ(found, (std::vector<uint32_t>{corner, top, right, left, beyond_left}));
}

TEST(LandmarkStorePointQueryTest, FindsEveryNearLandmarkInAllFourQuadrants) {
  // Short walls scattered around the origin, so that cells of negative and non-negative
  // index (keyed differently) are both queried, around points on either side of the axes.
  LandmarkStore store(2.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-30.0, 30.0);
  std::vector<Eigen::Vector2d> middles;
  for (int k = 0; k < 300; ++k) {
    LineLandmark landmark;
    landmark.id = k;
    const Eigen::Vector2d a(coordinate(rng), coordinate(rng));
    landmark.first_point = a;
    landmark.last_point = a + Eigen::Vector2d(0.5, 0.0);
    landmark.line = {std::abs(a.y()), a.y() >= 0 ? kPi / 2 : -kPi / 2};
    store.Add(landmark);
    middles.push_back(a + Eigen::Vector2d(0.25, 0.0));
  }
  const double margin = 8.0;
  std::vector<uint32_t> slots, by_segment;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(-5.1, -7.9),
                                   Eigen::Vector2d(6.0, -1.0), Eigen::Vector2d(-1.0, 3.3)}) {
    store.Query(p, p, margin, &slots);
    // Within the square of cells of the general path (a segment too short to leave p's
    // cell): the point query takes the cells its disk touches.
    store.Query(p, p + Eigen::Vector2d(1e-9, 0.0), margin, &by_segment);
    EXPECT_TRUE(std::includes(by_segment.begin(), by_segment.end(), slots.begin(), slots.end()));
    EXPECT_LT(slots.size(), by_segment.size());
    EXPECT_TRUE(std::is_sorted(slots.begin(), slots.end()));
    EXPECT_EQ(std::adjacent_find(slots.begin(), slots.end()), slots.end());
    for (uint32_t slot = 0; slot < middles.size(); ++slot) {
      const double distance = (middles[slot] - p).norm();
      const bool found = std::binary_search(slots.begin(), slots.end(), slot);
      // Every landmark within the margin, and none beyond the cells that touch the disk
      // (a cell's diagonal, and half the wall's length, beyond it).
      if (distance < margin - 0.5) {
        EXPECT_TRUE(found) << slot << " at " << distance;
      }
      if (distance > margin + 2.0 * std::sqrt(2.0) + 0.25) {
        EXPECT_FALSE(found) << slot << " at " << distance;
      }
    }
  }
}

}  // namespace
}  // namespace mrslam::slam
