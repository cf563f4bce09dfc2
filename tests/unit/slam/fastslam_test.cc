#include "common/slam/fastslam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "common/config/options_loader.h"
#include "common/slam/mcl.h"
#include "tests/support/wall_scan.h"

namespace mrslam::slam {
namespace {

using testing::MapOf;
using testing::ScanWalls;
using testing::SeeWalls;
using testing::Wall;

const std::vector<Wall> kRoom = {
    {{-4, -3}, {6, -3}}, {{6, -3}, {6, 4}}, {{6, 4}, {-4, 4}}, {{-4, 4}, {-4, -3}}};
// A room with a corner inside, for the scan matcher (a bare box is symmetric in x).
const std::vector<Wall> kRoomWithCorner = {{{-4, -3}, {6, -3}}, {{6, -3}, {6, 4}},
                                           {{6, 4}, {-4, 4}},   {{-4, 4}, {-4, -3}},
                                           {{1, 1}, {2, 1}},    {{2, 1}, {2, 2}}};
const std::vector<Wall> kCorridor = {{{-30, -1}, {30, -1}}, {{-30, 1}, {30, 1}}};

class FastSlamTest : public ::testing::Test {
 protected:
  std::unique_ptr<FastSlam> Make(FastSlamOptions::Filter filter, int particles,
                                 const LineMap* map = nullptr) {
    options_.set_filter(filter);
    options_.set_particles(particles);
    Status status;
    auto slam = FastSlam::Create(options_, map, &status);
    EXPECT_TRUE(status.ok()) << status.message();
    return slam;
  }
  // FastSLAM 1.0 with one particle and almost no floors on the prior, so that the pose
  // follows the (matched) motion; an odometry known to be poor: 5 cm of sigma per 0.25 m.
  void SetUpScanMatching(bool enabled) {
    options_.mutable_scan_match()->set_enabled(enabled);
    options_.mutable_scan_match()->set_point_sigma_m(0.03);
    options_.set_min_prior_sigma_xy_m(1e-4);
    options_.set_min_prior_sigma_theta_deg(1e-3);
    options_.mutable_motion()->mutable_noise()->set_d_var_per_m(0.01);
  }
  // Ten steps of 0.5 s, each 0.2 m along a gentle arc, while the odometry says 0.25 m (a
  // 25 % speed bias), starting at `truth`; update(k, truth, t) fuses step k, k = 0 being
  // the start. Returns the final true pose.
  template <typename Update>
  static Pose2D DriveWithBiasedOdometry(FastSlam* slam, Pose2D truth, Update update) {
    for (int k = 0; k <= 10; ++k) {
      const Time t = Time::FromSeconds(0.5 * k);
      if (k > 0) {
        slam->Predict(t, Eigen::Vector2d(0.5, 0.05));
        truth = truth * Pose2D(0.2 * std::cos(0.0125), 0.2 * std::sin(0.0125), 0.025);
      }
      update(k, truth, t);
    }
    return truth;
  }
  // A filter that fuses every scan and never resamples, started at the origin, with the
  // room mapped from there (each particle's own copy, from the same lines).
  std::unique_ptr<FastSlam> MapTheRoom(FastSlamOptions::Filter filter, int particles) {
    options_.set_resample_neff_ratio(0.0);
    options_.set_min_update_translation_m(0.0);
    auto slam = Make(filter, particles);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    slam->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0)));
    return slam;
  }
  FastSlamOptions options_;
};

TEST_F(FastSlamTest, SubstepsMakeTheMotionCovarianceIndependentOfTheSplit) {
  // The same arc (0.5 m/s, 0.8 rad/s for 0.4 s) predicted in one call and in four.
  auto covariance = [&](int calls) {
    auto slam = Make(FastSlamOptions::FASTSLAM2, 1);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    for (int i = 1; i <= calls; ++i) {
      slam->Predict(Time::FromSeconds(0.4 * i / calls), Eigen::Vector2d(0.5, 0.8));
    }
    return slam->motion_covariance();
  };
  options_.set_prediction_substep_s(0.0);
  const double lateral_one = covariance(1)(1, 1), lateral_four = covariance(4)(1, 1);
  EXPECT_GT(std::abs(lateral_four - lateral_one), 0.05 * lateral_one);  // depends on the split
  options_.set_prediction_substep_s(0.005);
  EXPECT_NEAR(covariance(4)(1, 1), covariance(1)(1, 1), 1e-9 * lateral_one + 1e-15);
  EXPECT_NEAR(covariance(3)(0, 0), covariance(1)(0, 0), 0.01 * covariance(1)(0, 0));
}

TEST_F(FastSlamTest, UnknownMotionWidensThePriorByASpeedTimesTheTime) {
  options_.set_unknown_motion_speed_mps(1.0);
  options_.set_unknown_motion_yaw_rate_deg_s(90.0);
  options_.set_min_update_translation_m(0.2);
  auto slam = Make(FastSlamOptions::FASTSLAM2, 1);
  slam->Initialize(Time::FromSeconds(0), Pose2D());
  ASSERT_TRUE(slam->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0))).fused);
  // Standing still for 2 s, the motion unknown since 0.5 s: a sigma of 1.5 m and 135 deg.
  slam->Predict(Time::FromSeconds(2), Eigen::Vector2d::Zero());
  slam->MarkMotionUnknown(Time::FromSeconds(0.5));
  // (Plus the motion model's noise over time, which is far smaller.)
  EXPECT_NEAR(std::sqrt(slam->motion_covariance()(0, 0)), 1.5, 1e-4);
  EXPECT_NEAR(std::sqrt(slam->motion_covariance()(1, 1)), 1.5, 1e-4);
  EXPECT_NEAR(RadToDeg(std::sqrt(slam->motion_covariance()(2, 2))), 135.0, 1e-3);
  // Marked again later: widened to the new time, not by the whole time twice.
  slam->Predict(Time::FromSeconds(3), Eigen::Vector2d::Zero());
  slam->MarkMotionUnknown(Time::FromSeconds(0.5));
  EXPECT_NEAR(std::sqrt(slam->motion_covariance()(0, 0)), 2.5, 1e-4);
  // No motion, yet the scan is fused (the trigger counts motion), under that prior.
  const UpdateResult fused = slam->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(3)));
  EXPECT_TRUE(fused.fused);
  EXPECT_EQ(slam->stats().unknown_motion_updates, 1u);
  EXPECT_NEAR(slam->Estimate().map_from_robot.translation().norm(), 0.0, 0.3);
  // Counted from the fused scan on, not from `since`.
  slam->Predict(Time::FromSeconds(3.5), Eigen::Vector2d::Zero());
  slam->MarkMotionUnknown(Time::FromSeconds(0.5));
  EXPECT_NEAR(std::sqrt(slam->motion_covariance()(0, 0)), 0.5, 1e-4);

  // Off (the default): the mark does nothing, and standing still fuses nothing.
  options_.set_unknown_motion_speed_mps(0.0);
  options_.set_unknown_motion_yaw_rate_deg_s(0.0);
  auto off = Make(FastSlamOptions::FASTSLAM2, 1);
  off->Initialize(Time::FromSeconds(0), Pose2D());
  ASSERT_TRUE(off->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0))).fused);
  off->Predict(Time::FromSeconds(2), Eigen::Vector2d::Zero());
  off->MarkMotionUnknown(Time::FromSeconds(0.5));
  EXPECT_LT(off->motion_covariance()(0, 0), 1e-4);
  EXPECT_FALSE(off->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(2))).fused);
}

TEST_F(FastSlamTest, ScanMatchingCorrectsABiasedOdometry) {
  // The odometry says 0.5 m/s where the robot drives 0.4 m/s. FastSLAM 1.0 draws from the
  // motion alone, so only scan matching of the raw beams can take the bias out.
  auto final_error = [&](bool scan_match, bool give_scans, uint64_t* matches,
                         double keyframe_distance = 0.0) {
    SetUpScanMatching(scan_match);
    options_.mutable_scan_match()->set_keyframe_distance_m(keyframe_distance);
    auto slam = Make(FastSlamOptions::FASTSLAM1, 1);
    const Pose2D start(-2.0, -1.0, 0.1);
    slam->Initialize(Time::FromSeconds(0), start);
    const Pose2D truth =
        DriveWithBiasedOdometry(slam.get(), start, [&](int k, const Pose2D& pose, Time t) {
          const LaserScan scan = ScanWalls(kRoomWithCorner, pose, t);
          const UpdateResult result =
              slam->Update(SeeWalls(kRoomWithCorner, pose, t), give_scans ? &scan : nullptr);
          EXPECT_TRUE(result.fused);
          EXPECT_EQ(result.scan_matched, scan_match && give_scans && k > 0) << k;
        });
    *matches = slam->stats().scan_match.matches;
    return (slam->particle_pose(0).translation() - truth.translation()).norm();
  };
  uint64_t matches = 0;
  const double without = final_error(false, true, &matches);
  EXPECT_GT(without, 0.3);
  EXPECT_EQ(matches, 0u);
  const double with = final_error(true, true, &matches);
  EXPECT_LT(with, 0.05);
  EXPECT_EQ(matches, 10u);
  // Against keyframes 0.5 m apart (one threshold set, the other left at 0), as well.
  EXPECT_LT(final_error(true, true, &matches, 0.5), 0.05);
  EXPECT_EQ(matches, 10u);
  // Without the raw scans there is nothing to match: the odometry stands alone.
  EXPECT_GT(final_error(true, false, &matches), 0.3);
  EXPECT_EQ(matches, 0u);
}

TEST_F(FastSlamTest, ScanMatchingTakesAnOdometryThatLostTheSignOfReversingForWrong) {
  // The robot backs 5 cm per step; the odometry says 5 cm ahead, and is sure of it (5 mm
  // per step), as fr079.clf's is when that robot reverses.
  auto run = [&](double gate, uint64_t* rejections) {
    SetUpScanMatching(true);
    options_.mutable_motion()->mutable_noise()->set_d_var_per_m(0.0005);
    options_.mutable_scan_match()->set_prior_outlier_chi2(gate);
    options_.set_min_update_translation_m(0.0);  // every scan fused
    auto slam = Make(FastSlamOptions::FASTSLAM1, 1);
    Pose2D truth(-1.0, -1.0, 0.1);
    slam->Initialize(Time::FromSeconds(0), truth);
    for (int k = 0; k <= 10; ++k) {
      const Time t = Time::FromSeconds(0.5 * k);
      if (k > 0) {
        slam->Predict(t, Eigen::Vector2d(0.1, 0.02));
        truth = truth * Pose2D(-0.05, 0.0, 0.01);
      }
      const LaserScan scan = ScanWalls(kRoomWithCorner, truth, t);
      EXPECT_EQ(slam->Update(SeeWalls(kRoomWithCorner, truth, t), &scan).scan_matched, k > 0);
    }
    *rejections = slam->stats().scan_match.odometry_rejections;
    return (slam->particle_pose(0).translation() - truth.translation()).norm();
  };
  uint64_t rejections = 0;
  // Trusted, the prior holds each match near it: of the 1 m between the odometry and the
  // truth, over 0.3 m stays.
  EXPECT_GT(run(0.0, &rejections), 0.3);
  EXPECT_EQ(rejections, 0u);
  EXPECT_LT(run(50.0, &rejections), 0.05);
  EXPECT_EQ(rejections, 10u);
}

TEST_F(FastSlamTest, CountsTheTurnsMatchedOnlyWithinTheReferenceScansView) {
  // Turns of 30 degrees per step that the odometry reports as 15, with an inlier fraction
  // that the points a 180-degree scanner turns into view are enough to refuse.
  auto run = [&](bool retry) {
    SetUpScanMatching(true);
    // A turn of 15 deg then has a sigma of 5 deg, so the 15 deg short turn stays plausible.
    options_.mutable_motion()->mutable_noise()->set_phi_var_per_rad(0.03);
    options_.mutable_scan_match()->set_min_inlier_fraction(0.9);
    options_.mutable_scan_match()->set_retry_refused_in_view(retry);
    options_.set_min_update_translation_m(0.0);
    auto slam = Make(FastSlamOptions::FASTSLAM1, 1);
    Pose2D truth(-2.0, -0.5, 0.3);
    slam->Initialize(Time::FromSeconds(0), truth);
    for (int k = 0; k <= 3; ++k) {
      const Time t = Time::FromSeconds(0.5 * k);
      if (k > 0) {
        slam->Predict(t, Eigen::Vector2d(0.1, DegToRad(30.0)));
        truth = truth * Pose2D(0.05, 0.0, DegToRad(30.0));
      }
      const LaserScan scan = ScanWalls(kRoomWithCorner, truth, t);
      slam->Update(SeeWalls(kRoomWithCorner, truth, t), &scan);
    }
    return std::make_tuple(slam->stats().scan_match.matches,
                           slam->stats().scan_match.in_view_retries,
                           slam->stats().scan_match.refusals);
  };
  EXPECT_EQ(run(false), std::make_tuple(0u, 0u, 3u));
  EXPECT_EQ(run(true), std::make_tuple(3u, 3u, 0u));
}

TEST_F(FastSlamTest, ScanMatchingAlsoCorrectsTheRowsOfTheScansBetweenUpdates) {
  // Scans every 0.1 s, 4 cm apart, where the odometry says 5 cm: one in four is fused (at
  // 0.2 m of odometry), the others only get a trajectory row, from the odometry.
  SetUpScanMatching(true);
  auto slam = Make(FastSlamOptions::FASTSLAM1, 1);
  Pose2D truth(-2.0, -1.0, 0.1);
  slam->Initialize(Time::FromSeconds(0), truth);
  std::vector<Pose2D> truths;
  for (int k = 0; k <= 20; ++k) {
    const Time t = Time::FromSeconds(0.1 * k);
    if (k > 0) {
      slam->Predict(t, Eigen::Vector2d(0.5, 0.0));
      truth = truth * Pose2D(0.04, 0.0, 0.0);
    }
    truths.push_back(truth);
    const LaserScan scan = ScanWalls(kRoomWithCorner, truth, t);
    EXPECT_EQ(slam->Update(SeeWalls(kRoomWithCorner, truth, t), &scan).fused, k % 4 == 0) << k;
  }
  const std::vector<PathPose> path = slam->BestPath();
  ASSERT_EQ(path.size(), truths.size());
  double worst = 0.0;
  for (size_t k = 0; k < path.size(); ++k) {
    const Eigen::Vector2d error = path[k].map_from_robot.translation() - truths[k].translation();
    worst = std::max(worst, error.norm());
  }
  // Uncorrected, the row before each fused scan would be 3 x 1 cm ahead.
  EXPECT_LT(worst, 0.02);
}

TEST_F(FastSlamTest, LoopClosureKeepsAFusedScanAsAKeyframeEveryFewDecimetres) {
  // Scans every 0.1 s, 4 cm apart: one in five is fused (at 0.2 m of odometry), and a
  // keyframe is kept once the fused scans have moved 0.3 m, with that motion's covariance.
  SetUpScanMatching(true);
  options_.mutable_loop_closure()->set_enabled(true);
  options_.mutable_loop_closure()->set_keyframe_spacing_m(0.3);
  auto slam = Make(FastSlamOptions::FASTSLAM1, 1);
  Pose2D truth(-2.0, -1.0, 0.1);
  slam->Initialize(Time::FromSeconds(0), truth);
  for (int k = 0; k <= 40; ++k) {
    const Time t = Time::FromSeconds(0.1 * k);
    if (k > 0) {
      slam->Predict(t, Eigen::Vector2d(0.4, 0.0));
      truth = truth * Pose2D(0.04, 0.0, 0.0);
    }
    const LaserScan scan = ScanWalls(kRoomWithCorner, truth, t);
    slam->Update(SeeWalls(kRoomWithCorner, truth, t), &scan);
  }
  // 1.6 m in fused steps of 0.2 m: the first scan, then every second fused one.
  const std::vector<LoopKeyframe>& keyframes = slam->loop_keyframes();
  ASSERT_EQ(keyframes.size(), 5u);
  EXPECT_EQ(keyframes[1].stamp, Time::FromSeconds(1.0));
  EXPECT_FALSE(keyframes[1].points.points.empty());
  EXPECT_EQ(keyframes[0].motion_covariance.trace(), 0.0);
  EXPECT_GT(keyframes[1].motion_covariance.trace(), 0.0);
  // No loop in a straight line: the path is the filter's, row for row.
  LoopClosureStats stats;
  const std::vector<PathPose> path = slam->EstimatedPath(&stats);
  EXPECT_EQ(stats.keyframes, 5);
  EXPECT_EQ(stats.matched, 0);
  ASSERT_EQ(path.size(), slam->BestPath().size());
  EXPECT_EQ(path.back().map_from_robot.x, slam->BestPath().back().map_from_robot.x);
  // Initialised again: no keyframe of the old run is left.
  slam->Initialize(Time::FromSeconds(10), Pose2D());
  EXPECT_TRUE(slam->loop_keyframes().empty());
}

TEST_F(FastSlamTest, MatchingTheBeamsToTheMapHoldsAParticleOnIt) {
  // MCL on the known room with a 25 % speed bias in an odometry known to be poor (5 cm of
  // sigma per 0.25 m), and no lines at all: only the raw beams matched to the map's walls
  // can keep the particle on the map.
  const LineMap map = MapOf(kRoomWithCorner);
  auto final_error = [&](bool map_match, bool give_scans, uint64_t* matches) {
    options_.set_min_prior_sigma_xy_m(1e-4);
    options_.set_min_prior_sigma_theta_deg(1e-3);
    options_.mutable_motion()->mutable_noise()->set_d_var_per_m(0.01);
    options_.mutable_map_match()->set_enabled(map_match);
    options_.set_mcl_line_proposal(true);  // the FastSLAM 2.0 path, where the match runs
    // The known map's walls have no hits (MapOf): MCL matches against them all the same.
    auto slam = Make(FastSlamOptions::MCL, 1, &map);
    const Pose2D start(-2.0, -1.0, 0.1);
    slam->Initialize(Time::FromSeconds(0), start);
    const Pose2D truth =
        DriveWithBiasedOdometry(slam.get(), start, [&](int, const Pose2D& pose, Time t) {
          const LaserScan scan = ScanWalls(kRoomWithCorner, pose, t);
          LineScan no_lines;
          no_lines.stamp = t;
          EXPECT_TRUE(slam->Update(no_lines, give_scans ? &scan : nullptr).fused);
        });
    *matches = slam->stats().map_matches;
    return (slam->particle_pose(0).translation() - truth.translation()).norm();
  };
  uint64_t matches = 0;
  EXPECT_GT(final_error(false, true, &matches), 0.3);
  EXPECT_EQ(matches, 0u);
  EXPECT_LT(final_error(true, true, &matches), 0.03);
  EXPECT_EQ(matches, 11u);
  EXPECT_GT(final_error(true, false, &matches), 0.3);  // no beams, nothing to match
  EXPECT_EQ(matches, 0u);
}

TEST_F(FastSlamTest, MatchingTheBeamsWaitsForLandmarksSeenOften) {
  // SLAM from an empty map: the walls need min_landmark_hits associations before the
  // beams are matched against them, so the first updates are refused, the later ones not.
  options_.mutable_map_match()->set_enabled(true);
  options_.mutable_map_match()->set_min_landmark_hits(2);
  auto slam = Make(FastSlamOptions::FASTSLAM2, 3);
  Pose2D truth(-2.0, -1.0, 0.1);
  slam->Initialize(Time::FromSeconds(0), truth);
  std::vector<uint64_t> matches;
  for (int k = 0; k <= 5; ++k) {
    const Time t = Time::FromSeconds(0.5 * k);
    if (k > 0) {
      slam->Predict(t, Eigen::Vector2d(0.4, 0.0));
      truth = truth * Pose2D(0.2, 0.0, 0.0);
    }
    const LaserScan scan = ScanWalls(kRoomWithCorner, truth, t);
    slam->Update(SeeWalls(kRoomWithCorner, truth, t), &scan);
    matches.push_back(slam->stats().map_matches);
  }
  // Update 0 (an empty map) and 1 (walls seen once) refuse, for each of three particles.
  EXPECT_EQ(matches[1], 0u);
  EXPECT_EQ(slam->stats().map_match_refusals, 6u);
  EXPECT_EQ(matches[2], 3u);
  EXPECT_EQ(matches[5], 12u);
  EXPECT_LT((slam->particle_pose(slam->best_index()).translation() - truth.translation()).norm(),
            0.05);
}

TEST_F(FastSlamTest, AZeroMinimumVisibleLengthCountsAMissForEveryUnmatchedLandmark) {
  // The west wall lies behind the robot (facing +x) and is out of view; its line is given
  // once, then left out. With min_visible_length_m 0 every unmatched candidate counts a
  // miss (the visible length, 0, is not below 0); with 1 m the one behind does not.
  auto west_misses = [&](double min_visible) {
    options_.set_min_visible_length_m(min_visible);
    auto slam = Make(FastSlamOptions::FASTSLAM2, 1);
    Pose2D pose(0.0, 0.5, 0.0);
    slam->Initialize(Time::FromSeconds(0), pose);
    slam->Update(SeeWalls(kRoom, pose, Time::FromSeconds(0)));
    const std::vector<Wall> without_west(kRoom.begin(), kRoom.begin() + 3);
    slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.3, 0.0));
    pose = pose * Pose2D(0.3, 0.0, 0.0);
    EXPECT_TRUE(slam->Update(SeeWalls(without_west, pose, Time::FromSeconds(1))).fused);
    for (const MapLandmark& m : slam->BestMap().landmarks) {
      if (std::abs(m.first_point.x() + 4.0) < 0.1 && std::abs(m.last_point.x() + 4.0) < 0.1) {
        return static_cast<int>(m.misses);
      }
    }
    return -1;  // not found
  };
  EXPECT_EQ(west_misses(1.0), 0);
  EXPECT_EQ(west_misses(0.0), 1);
}

TEST_F(FastSlamTest, AWallCountsAsMissedOnlyWhereTheScanLooked) {
  // The room mapped from the origin facing east; then one wall's line is left out while the
  // scan of the room is given with fields of view of several widths and centres. Centred
  // ahead, the west wall (behind, at bearings 135 to 217 degrees) is missed by a full turn
  // only. The north wall is at bearings 34 to 135 degrees: a 90-degree field (to 45 and a
  // half beam) sees two of its twelve samples, at 36 and 40 degrees (1.7 m, enough: 1 m); a
  // 60-degree field none. Fields centred elsewhere: 105 to 195 degrees, across pi, sees the
  // west wall up to 180 (the beams' bearings beyond pi are never looked up); 15 to 105 does
  // not; 45 to 135 sees the north wall.
  options_.set_view_range_m(8.0);
  options_.set_min_visible_length_m(1.0);
  options_.set_min_update_translation_m(0.0);
  auto misses = [&](size_t left_out, double fov, double centre = 0.0) {
    auto slam = Make(FastSlamOptions::FASTSLAM1, 1);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    slam->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0)));
    std::vector<Wall> seen = kRoom;
    seen.erase(seen.begin() + static_cast<long>(left_out));
    slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.0, 0.0));
    const int beams = static_cast<int>(std::lround(RadToDeg(fov))) + 1;
    // Taken facing `centre`, then given to the laser facing east: the same beams.
    LaserScan scan = ScanWalls(kRoom, Pose2D(0.0, 0.0, centre), Time::FromSeconds(1), beams, fov);
    scan.angle_min += centre;
    EXPECT_TRUE(slam->Update(SeeWalls(seen, Pose2D(), Time::FromSeconds(1)), &scan).fused);
    const Wall& wall = kRoom[left_out];
    for (const MapLandmark& m : slam->BestMap().landmarks) {
      if ((m.first_point - wall.a).norm() + (m.last_point - wall.b).norm() < 0.2 ||
          (m.first_point - wall.b).norm() + (m.last_point - wall.a).norm() < 0.2) {
        return static_cast<int>(m.misses);
      }
    }
    return -1;  // not found
  };
  constexpr size_t kNorth = 2, kWest = 3;
  EXPECT_EQ(misses(kWest, 2.0 * kPi - DegToRad(1.0)), 1);
  EXPECT_EQ(misses(kWest, kPi), 0);
  EXPECT_EQ(misses(kWest, DegToRad(270.0)), 0);
  EXPECT_EQ(misses(kNorth, DegToRad(90.0)), 1);
  EXPECT_EQ(misses(kNorth, DegToRad(60.0)), 0);
  EXPECT_EQ(misses(kNorth, kPi), 1);
  EXPECT_EQ(misses(kWest, DegToRad(90.0), DegToRad(150.0)), 1);
  EXPECT_EQ(misses(kWest, DegToRad(90.0), DegToRad(60.0)), 0);
  EXPECT_EQ(misses(kNorth, DegToRad(90.0), DegToRad(90.0)), 1);
}

TEST_F(FastSlamTest, ParticleAtTheTruePoseOutweighsADisplacedOne) {
  for (FastSlamOptions::Filter filter : {FastSlamOptions::MCL}) {
    for (bool line_proposal : {false, true}) {
      options_.set_mcl_line_proposal(line_proposal);
      options_.set_resample_neff_ratio(0.0);
      const LineMap map = MapOf(kRoom);
      auto slam = Make(filter, 2, &map);
      const Pose2D truth(1.0, 0.5, 0.2);
      slam->Initialize(Time::FromSeconds(0), truth);
      slam->SetParticlePose(1, Pose2D(1.3, 0.3, 0.25));
      slam->Update(SeeWalls(kRoom, truth, Time::FromSeconds(0)));
      EXPECT_GT(slam->particle_log_weight(0), slam->particle_log_weight(1) + 5.0)
          << "line proposal " << line_proposal;
      EXPECT_EQ(slam->best_index(), 0);
    }
  }
}

TEST_F(FastSlamTest, SlamParticleMatchingItsMapOutweighsADisplacedOne) {
  for (FastSlamOptions::Filter filter : {FastSlamOptions::FASTSLAM1, FastSlamOptions::FASTSLAM2}) {
    options_.set_resample_neff_ratio(0.0);
    options_.set_min_update_translation_m(0.0);
    options_.set_min_update_rotation_deg(0.0);
    auto slam = Make(filter, 2);
    const Pose2D truth(0.0, 0.0, 0.0);
    slam->Initialize(Time::FromSeconds(0), truth);
    slam->Update(SeeWalls(kRoom, truth, Time::FromSeconds(0)));  // both build the same map
    EXPECT_EQ(slam->particle_map(0).num_alive(), 4u);
    const Pose2D moved(0.5, 0.0, 0.0);
    slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.5, 0.0));
    // Particle 1 believes it is 0.4 m and 3 deg off the motion.
    slam->SetParticlePose(1, Pose2D(0.4, 0.4, DegToRad(3)));
    slam->Update(SeeWalls(kRoom, moved, Time::FromSeconds(1)));
    EXPECT_GT(slam->particle_log_weight(0), slam->particle_log_weight(1) + 3.0)
        << FastSlamOptions::Filter_Name(filter);
  }
}

TEST_F(FastSlamTest, WeightExponentScalesEachScansEvidence) {
  // The same run (same seed, same draws) with the evidence in full and tempered by 0.25:
  // the log weight gap between the particle on the motion and a displaced one scales, over
  // two scans after the displacement (so that a tempered running total, rather than each
  // scan's increment, would show).
  auto weight_gap = [&](double exponent) {
    options_.set_weight_exponent(exponent);
    auto slam = MapTheRoom(FastSlamOptions::FASTSLAM1, 2);
    slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.5, 0.0));
    slam->SetParticlePose(1, Pose2D(0.4, 0.4, DegToRad(3)));
    slam->Update(SeeWalls(kRoom, Pose2D(0.5, 0.0, 0.0), Time::FromSeconds(1)));
    const double first_gap = slam->particle_log_weight(0) - slam->particle_log_weight(1);
    slam->Predict(Time::FromSeconds(2), Eigen::Vector2d(0.5, 0.0));
    slam->Update(SeeWalls(kRoom, Pose2D(1.0, 0.0, 0.0), Time::FromSeconds(2)));
    const double gap = slam->particle_log_weight(0) - slam->particle_log_weight(1);
    EXPECT_NE(gap, first_gap);  // the second scan weighs too
    return gap;
  };
  const double full = weight_gap(1.0);
  EXPECT_GT(full, 3.0);
  EXPECT_NEAR(weight_gap(0.25), 0.25 * full, 1e-9 * full);
}

TEST_F(FastSlamTest, AWallInViewThatNoLineMatchesCountsAgainstTheParticle) {
  // Both particles map the room facing east, from two scans (so that the walls' existence
  // log odds are one hit above a new landmark's 0). Then the scan shows only the south and
  // north walls. Particle 0 (on the motion) has the east wall 6 m ahead, in view; particle
  // 1, 3 m further west along the same walls, has it 9 m away, beyond the view range. Only
  // particle 0 pays the miss, times the east wall's existence probability before the miss,
  // and times the weight exponent.
  auto weight_gap = [&](double missed_log_weight, double exponent, double* east_log_odds) {
    options_.set_missed_landmark_log_weight(missed_log_weight);
    options_.set_weight_exponent(exponent);
    options_.set_view_range_m(8.0);
    auto slam = MapTheRoom(FastSlamOptions::FASTSLAM1, 2);
    slam->Predict(Time::FromSeconds(0.5), Eigen::Vector2d(0.0, 0.0));
    slam->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0.5)));
    for (uint32_t slot = 0; slot < slam->particle_map(0).num_slots(); ++slot) {
      const LineLandmark& l = slam->particle_map(0).at(slot);
      if (l.alive && std::abs(l.line.rho - 6.0) < 0.1) *east_log_odds = l.existence_log_odds;
    }
    slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.2, 0.0));
    slam->SetParticlePose(1, Pose2D(-3.0, 0.0, 0.0));
    const std::vector<Wall> south_and_north = {kRoom[0], kRoom[2]};
    slam->Update(SeeWalls(south_and_north, Pose2D(0.1, 0.0, 0.0), Time::FromSeconds(1)));
    return slam->particle_log_weight(0) - slam->particle_log_weight(1);
  };
  double east_log_odds = std::nan("");
  const double without = weight_gap(0.0, 1.0, &east_log_odds);
  ASSERT_TRUE(std::isfinite(east_log_odds));
  EXPECT_NEAR(east_log_odds, options_.hit_log_odds(), 1e-12);  // one hit after the first
  const double miss = -3.0 / (1.0 + std::exp(-east_log_odds));
  EXPECT_NEAR(weight_gap(-3.0, 1.0, &east_log_odds) - without, miss, 1e-9);
  const double tempered_without = weight_gap(0.0, 0.5, &east_log_odds);
  EXPECT_NEAR(weight_gap(-3.0, 0.5, &east_log_odds) - tempered_without, 0.5 * miss, 1e-9);

  // The east wall was last updated 0.1 m of travel before the miss. Counted as a revisit
  // from 0.05 m on, the miss takes revisit_miss_exponent (0.2) instead of the weight
  // exponent (0.5); from 1 m on it is not a revisit yet. The matched walls are tempered
  // either way.
  options_.set_revisit_miss_exponent(0.2);
  options_.set_revisit_miss_after_m(0.05);
  EXPECT_NEAR(weight_gap(-3.0, 0.5, &east_log_odds) - tempered_without, 0.2 * miss, 1e-9);
  EXPECT_NEAR(weight_gap(0.0, 0.5, &east_log_odds), tempered_without, 1e-12);
  options_.set_revisit_miss_after_m(1.0);
  EXPECT_NEAR(weight_gap(-3.0, 0.5, &east_log_odds) - tempered_without, 0.5 * miss, 1e-9);
}

TEST_F(FastSlamTest, PathsMeetAtTheStartUntilAResampleJoinsThem) {
  // Without resampling every particle keeps its own branch from the start; a resample
  // after a scan that only one particle explains well gives all of them its path, so they
  // meet at that scan.
  auto slam = MapTheRoom(FastSlamOptions::FASTSLAM1, 3);
  slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.5, 0.0));
  slam->Update(SeeWalls(kRoom, Pose2D(0.5, 0.0, 0.0), Time::FromSeconds(1)));
  EXPECT_DOUBLE_EQ(slam->SecondsSincePathsMet(), 1.0);

  options_.set_resample_neff_ratio(1.0);  // resample at every update
  auto joined = Make(FastSlamOptions::FASTSLAM1, 3);
  joined->Initialize(Time::FromSeconds(0), Pose2D());
  joined->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0)));
  joined->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.5, 0.0));
  joined->SetParticlePose(1, Pose2D(1.5, 1.0, 0.3));
  joined->SetParticlePose(2, Pose2D(-1.5, -1.0, -0.3));
  joined->Update(SeeWalls(kRoom, Pose2D(0.5, 0.0, 0.0), Time::FromSeconds(1)));
  joined->Predict(Time::FromSeconds(2), Eigen::Vector2d(0.0, 0.0));
  // All three now descend from particle 0's node at t = 1 s.
  EXPECT_DOUBLE_EQ(joined->SecondsSincePathsMet(), 1.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(joined->particle_pose(i).x, 0.5, 0.1) << i;
  }
}

TEST_F(FastSlamTest, CorridorProposalKeepsThePriorAlongTheCorridor) {
  // Only two parallel walls: the lines fix y and the heading, not x. FastSLAM 2.0's
  // proposal (MCL with the line proposal, on the known corridor) must keep the motion
  // prior's spread along x instead of collapsing it.
  options_.set_mcl_line_proposal(true);
  options_.set_resample_neff_ratio(0.0);
  options_.set_min_update_translation_m(0.0);
  options_.mutable_motion()->mutable_noise()->set_d_var_per_m(0.02);
  const LineMap map = MapOf(kCorridor);
  auto slam = Make(FastSlamOptions::MCL, 400, &map);
  slam->Initialize(Time::FromSeconds(0), Pose2D());
  for (int i = 1; i <= 10; ++i) {
    slam->Predict(Time::FromSeconds(0.1 * i), Eigen::Vector2d(1.0, 0.0));
  }
  const double prior_sigma_x = std::sqrt(slam->motion_covariance()(0, 0));
  ASSERT_GT(prior_sigma_x, 0.05);
  slam->Update(SeeWalls(kCorridor, Pose2D(1.0, 0.0, 0.0), Time::FromSeconds(1)));
  double mean_x = 0, mean_y = 0;
  for (int i = 0; i < slam->num_particles(); ++i) {
    mean_x += slam->particle_pose(i).x / slam->num_particles();
    mean_y += slam->particle_pose(i).y / slam->num_particles();
  }
  double var_x = 0, var_y = 0;
  for (int i = 0; i < slam->num_particles(); ++i) {
    var_x += std::pow(slam->particle_pose(i).x - mean_x, 2) / slam->num_particles();
    var_y += std::pow(slam->particle_pose(i).y - mean_y, 2) / slam->num_particles();
  }
  // Spread along x stays that of the prior (sampling error ~ 1/sqrt(2 * 400) = 3.5%).
  EXPECT_NEAR(std::sqrt(var_x) / prior_sigma_x, 1.0, 0.15);
  // Across, the walls pin it down far below the prior.
  EXPECT_LT(std::sqrt(var_y), 0.3 * prior_sigma_x);
  EXPECT_NEAR(mean_x, 1.0, 0.05);
}

TEST_F(FastSlamTest, ARobustLineChiSquareCapsHowHardAFarMatchPulls) {
  // The corridor's walls seen from `dy` across the motion prior, with every line matched
  // (a huge gate): a near match pulls exactly as without the cap, a far one less, but
  // still towards the walls.
  auto mean_y_after = [&](double dy, double robust_chi2) {
    options_.set_mcl_line_proposal(true);
    options_.set_resample_neff_ratio(0.0);
    options_.set_min_update_translation_m(0.0);
    options_.set_association_gate_chi2(1e6);
    options_.set_robust_line_chi2(robust_chi2);
    const LineMap map = MapOf(kCorridor);
    auto slam = Make(FastSlamOptions::MCL, 50, &map);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(1.0, 0.0));
    slam->Update(SeeWalls(kCorridor, Pose2D(1.0, dy, 0.0), Time::FromSeconds(1)));
    double mean_y = 0.0;
    for (int i = 0; i < slam->num_particles(); ++i) {
      mean_y += slam->particle_pose(i).y / slam->num_particles();
    }
    return mean_y;
  };
  EXPECT_DOUBLE_EQ(mean_y_after(0.01, 9.21), mean_y_after(0.01, 0.0));
  const double full = mean_y_after(0.5, 0.0), capped = mean_y_after(0.5, 9.21);
  // The motion prior is tighter across than the walls' 5 cm of noise: in full they pull the
  // particles part of the way; capped, about as if they lay at chi-square 9.21.
  EXPECT_GT(full, 0.05);
  EXPECT_GT(capped, 0.005);
  EXPECT_LT(capped, 0.5 * full);
}

TEST_F(FastSlamTest, UpdateSaysHowWellTheLinesPinThePose) {
  // A room's four walls pin the position to centimetres; a corridor's two leave its axis
  // free, whatever they do across it and for the heading.
  auto room = MapTheRoom(FastSlamOptions::FASTSLAM2, 5);
  room->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.0, 0.0));
  const UpdateResult in_room = room->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(1)));
  ASSERT_GE(in_room.matched, 4);
  // Two walls per axis, each with the line noise (0.05 m) twice (line and young landmark).
  EXPECT_LT(in_room.line_constraint_xy, 0.06);
  EXPECT_LT(in_room.line_constraint_theta, DegToRad(2.5));

  options_.set_min_update_translation_m(0.0);
  auto corridor = Make(FastSlamOptions::FASTSLAM2, 5);
  corridor->Initialize(Time::FromSeconds(0), Pose2D());
  corridor->Update(SeeWalls(kCorridor, Pose2D(), Time::FromSeconds(0)));
  corridor->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.0, 0.0));
  const UpdateResult in_corridor =
      corridor->Update(SeeWalls(kCorridor, Pose2D(), Time::FromSeconds(1)));
  ASSERT_EQ(in_corridor.matched, 2);
  EXPECT_EQ(in_corridor.line_constraint_xy, UpdateResult::kUnconstrained);
  EXPECT_LT(in_corridor.line_constraint_theta, DegToRad(2.5));
  // The first scan matched nothing: nothing constrained.
  EXPECT_EQ(UpdateResult().line_constraint_xy, UpdateResult::kUnconstrained);
}

TEST_F(FastSlamTest, LineNoiseAboutTheMidpointCarriesTheLeverArm) {
  // One wall off to the side: y = 2 from x = 3 to x = 7. Its foot point is (0, 2), its
  // midpoint (5, 2), 5 m along the line's direction (-1, 0) the other way: t = -5.
  const std::vector<Wall> wall = {{{3, 2}, {7, 2}}};
  const double sigma_rho = options_.line_sigma_rho_m();
  const double sigma_theta = DegToRad(options_.line_sigma_theta_deg());
  for (bool about_midpoint : {false, true}) {
    options_.set_line_noise_about_midpoint(about_midpoint);
    auto slam = Make(FastSlamOptions::FASTSLAM2, 1);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    slam->Update(SeeWalls(wall, Pose2D(), Time::FromSeconds(0)));
    ASSERT_EQ(slam->particle_map(0).num_alive(), 1u);
    // The new landmark's covariance is the measurement's (the robot is at the origin,
    // up to the proposal's draw).
    const Eigen::Matrix2d& p = slam->particle_map(0).at(0).covariance;
    EXPECT_NEAR(p(1, 1), sigma_theta * sigma_theta + 1e-5, 1e-6);
    if (!about_midpoint) {
      EXPECT_NEAR(p(0, 0), sigma_rho * sigma_rho + 1e-4, 1e-4);
      EXPECT_NEAR(p(0, 1), 0.0, 1e-3);
    } else {
      // Var(rho) = s_rho^2 + t^2 s_theta^2, Cov = t s_theta^2: about the midpoint the
      // offset noise is s_rho alone.
      EXPECT_NEAR(p(0, 1) / p(1, 1), -5.0, 0.05);
      EXPECT_NEAR(p(0, 0) - p(0, 1) * p(0, 1) / p(1, 1), sigma_rho * sigma_rho + 1e-4, 5e-4);
      EXPECT_GT(p(0, 0), 25.0 * sigma_theta * sigma_theta);
    }
  }
}

TEST_F(FastSlamTest, AChordOfACurveThatTheViewCutsGetsHeadingNoise) {
  // Two chords of a curve on the right, meeting end to end at a turn of 5.7 deg, the first
  // from beside the robot (the first beam, -90 deg); a wall ahead, on its own; and a
  // straight wall on the left from beside the robot (the last beam, +90 deg), on its own.
  const std::vector<Wall> walls = {{{0.0, -1.5}, {3.0, -1.2}},
                                   {{3.0, -1.2}, {6.0, -0.6}},
                                   {{8.0, -3.0}, {8.0, 3.0}},
                                   {{3.0, 1.5}, {0.0, 1.5}}};
  const double var_theta = std::pow(DegToRad(options_.line_sigma_theta_deg()), 2) + 1e-5;
  for (double cut_sigma_deg : {0.0, 20.0}) {
    options_.mutable_curve_chords()->set_view_cut_sigma_theta_deg(cut_sigma_deg);
    auto slam = Make(FastSlamOptions::FASTSLAM2, 1);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    const LaserScan scan = ScanWalls(walls, Pose2D(), Time::FromSeconds(0));
    slam->Update(SeeWalls(walls, Pose2D(), Time::FromSeconds(0)), &scan);
    ASSERT_EQ(slam->particle_map(0).num_alive(), 4u);
    // New landmarks carry the measurements' covariances (the robot at the origin).
    const LandmarkStore& map = slam->particle_map(0);
    const double cut = std::pow(DegToRad(cut_sigma_deg), 2);
    EXPECT_NEAR(map.at(0).covariance(1, 1), var_theta + cut, 1e-6);
    EXPECT_NEAR(map.at(0).covariance(0, 0), map.at(3).covariance(0, 0), 1e-4)
        << "the offset keeps its noise (up to the drawn pose's lever arm)";
    EXPECT_NEAR(map.at(1).covariance(1, 1), var_theta, 1e-6);  // a chord the view does not cut
    EXPECT_NEAR(map.at(2).covariance(1, 1), var_theta, 1e-6);  // no chord, not cut
    EXPECT_NEAR(map.at(3).covariance(1, 1), var_theta, 1e-6);  // cut, but no chord
  }
  // Without the raw scan nothing tells where the view ends.
  auto lines_only = Make(FastSlamOptions::FASTSLAM2, 1);
  lines_only->Initialize(Time::FromSeconds(0), Pose2D());
  lines_only->Update(SeeWalls(walls, Pose2D(), Time::FromSeconds(0)));
  EXPECT_NEAR(lines_only->particle_map(0).at(0).covariance(1, 1), var_theta, 1e-6);
}

TEST_F(FastSlamTest, AShortSegmentGetsMoreHeadingNoiseThanALongOne) {
  // Walls 1 m and 4 m long, apart and on their own (no chords).
  const std::vector<Wall> walls = {{{3.0, -2.0}, {3.0, -1.0}}, {{-2.0, 2.0}, {2.0, 2.0}}};
  const double var_theta = std::pow(DegToRad(options_.line_sigma_theta_deg()), 2) + 1e-5;
  for (double sigma_end : {0.0, 0.03}) {
    options_.set_line_sigma_end_m(sigma_end);
    auto slam = Make(FastSlamOptions::FASTSLAM2, 1);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    slam->Update(SeeWalls(walls, Pose2D(), Time::FromSeconds(0)));
    const LandmarkStore& map = slam->particle_map(0);
    ASSERT_EQ(map.num_alive(), 2u);
    // New landmarks carry the measurements' covariances (the robot at the origin).
    EXPECT_NEAR(map.at(0).covariance(1, 1), var_theta + 2.0 * std::pow(sigma_end / 1.0, 2), 1e-6);
    EXPECT_NEAR(map.at(1).covariance(1, 1), var_theta + 2.0 * std::pow(sigma_end / 4.0, 2), 1e-6);
  }
}

// Twenty steps of 1 s, each 0.1 m along an arc turning 0.02 rad, through kRoom from the
// origin (where the filter must have been initialized), the walls seen at the start and
// after every step; check(result) for each update. Returns the final true pose.
template <typename Check>
Pose2D DriveAnArcThroughTheRoom(FastSlam* slam, Check check) {
  Pose2D truth;
  for (int i = 0; i <= 20; ++i) {
    if (i > 0) {
      slam->Predict(Time::FromSeconds(i), Eigen::Vector2d(0.1, 0.02));
      truth =
          truth * Pose2D(0.1 * (std::sin(0.02) / 0.02), 0.1 * (1 - std::cos(0.02)) / 0.02, 0.02);
    }
    check(slam->Update(SeeWalls(kRoom, truth, Time::FromSeconds(i))));
  }
  return truth;
}

TEST_F(FastSlamTest, RevisitingKnownWallsAddsNoLandmarks) {
  options_.set_min_update_translation_m(0.0);
  auto slam = Make(FastSlamOptions::FASTSLAM2, 20);
  slam->Initialize(Time::FromSeconds(0), Pose2D());
  const Pose2D truth =
      DriveAnArcThroughTheRoom(slam.get(), [](const UpdateResult& r) { EXPECT_TRUE(r.fused); });
  EXPECT_EQ(slam->BestLandmarkCount(), 4u);
  const PoseEstimate estimate = slam->Estimate();
  EXPECT_NEAR(estimate.map_from_robot.x, truth.x, 0.05);
  EXPECT_NEAR(estimate.map_from_robot.y, truth.y, 0.05);
  EXPECT_EQ(slam->BestPath().size(), 21u);
}

TEST_F(FastSlamTest, TheEstimatedPathIsTheBestParticlesOrTheMeanOfAll) {
  options_.set_min_update_translation_m(0.0);
  auto run = [&](FastSlamOptions::PathEstimate estimate) {
    options_.set_path_estimate(estimate);
    auto slam = Make(FastSlamOptions::FASTSLAM2, 20);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    DriveAnArcThroughTheRoom(slam.get(), [](const UpdateResult&) {});
    return slam;
  };
  auto best = run(FastSlamOptions::BEST_PARTICLE);
  auto mean = run(FastSlamOptions::WEIGHTED_MEAN);
  // The same seed and data, so the same filter: only the report differs.
  const std::vector<PathPose> best_path = best->EstimatedPath();
  const std::vector<PathPose> mean_path = mean->EstimatedPath();
  ASSERT_EQ(best_path.size(), best->BestPath().size());
  ASSERT_EQ(mean_path.size(), best_path.size());
  double largest_difference = 0.0;
  for (size_t i = 0; i < best_path.size(); ++i) {
    EXPECT_EQ(best_path[i].map_from_robot.x, best->BestPath()[i].map_from_robot.x) << i;
    EXPECT_EQ(mean_path[i].map_from_robot.x, mean->MeanPath()[i].map_from_robot.x) << i;
    EXPECT_EQ(mean_path[i].stamp, best_path[i].stamp) << i;
    largest_difference = std::max(largest_difference, (mean_path[i].map_from_robot.translation() -
                                                       best_path[i].map_from_robot.translation())
                                                          .norm());
  }
  // 20 particles drawn apart: their mean is not the best one's path, and not far from it.
  EXPECT_GT(largest_difference, 1e-4);
  EXPECT_LT(largest_difference, 0.1);
}

// DriveAnArcThroughTheRoom with the line noise estimated (the room's walls are straight:
// the model noise is nothing but what the extractor says); the noise it ends with, rad.
double LineSigmaThetaAfterTheRoom(FastSlamOptions options) {
  options.set_min_update_translation_m(0.0);
  options.set_particles(10);
  options.mutable_line_noise_adaptation()->set_enabled(true);
  options.mutable_line_noise_adaptation()->set_memory_lines(10);
  Status status;
  auto slam = FastSlam::Create(options, nullptr, &status);
  EXPECT_TRUE(status.ok()) << status.message();
  slam->Initialize(Time::FromSeconds(0), Pose2D());
  FastSlam* filter = slam.get();
  DriveAnArcThroughTheRoom(filter, [filter](const UpdateResult& r) {
    EXPECT_DOUBLE_EQ(r.line_sigma_theta, filter->line_sigma_theta());
  });
  return slam->line_sigma_theta();
}

TEST_F(FastSlamTest, LineNoiseAdaptationLearnsStraightWallsFromTheLinesThatRevisitThem) {
  const double start = DegToRad(options_.line_sigma_theta_deg());
  // Every matched line counts: the noise falls to the floor.
  options_.mutable_line_noise_adaptation()->set_min_separation_m(0.0);
  EXPECT_NEAR(LineSigmaThetaAfterTheRoom(options_),
              DegToRad(options_.line_noise_adaptation().min_sigma_theta_deg()), 1e-12);
  // Walls seen again after 0.5 m count (each is seen continuously here, so each line
  // revisits what it saw 0.1 m ago): none counts, and the noise stays where it started.
  options_.mutable_line_noise_adaptation()->set_min_separation_m(0.5);
  EXPECT_DOUBLE_EQ(LineSigmaThetaAfterTheRoom(options_), start);
}

TEST_F(FastSlamTest, RejectsLineNoiseBoundsTheWrongWayRound) {
  options_.mutable_line_noise_adaptation()->set_min_sigma_rho_m(0.1);
  options_.mutable_line_noise_adaptation()->set_max_sigma_rho_m(0.05);
  Status status;
  EXPECT_EQ(FastSlam::Create(options_, nullptr, &status), nullptr);
  EXPECT_NE(status.message().find("line_noise_adaptation"), std::string::npos) << status.message();
}

TEST_F(FastSlamTest, SameSeedGivesTheSameRunAndAnotherSeedDoesNot) {
  auto run = [this](uint64_t seed) {
    options_.set_seed(seed);
    options_.set_min_update_translation_m(0.0);
    auto slam = Make(FastSlamOptions::FASTSLAM1, 30);
    slam->Initialize(Time::FromSeconds(0), Pose2D());
    for (int i = 1; i <= 5; ++i) {
      slam->Predict(Time::FromSeconds(i), Eigen::Vector2d(0.2, 0.0));
      slam->Update(SeeWalls(kRoom, Pose2D(0.2 * i, 0, 0), Time::FromSeconds(i)));
    }
    return slam->BestPath().back().map_from_robot;
  };
  const Pose2D a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_NE(a.x, c.x);
}

TEST_F(FastSlamTest, ScansWithoutEnoughMotionGetRowsButNoUpdate) {
  options_.set_min_update_translation_m(0.5);
  auto slam = Make(FastSlamOptions::FASTSLAM2, 5);
  slam->Initialize(Time::FromSeconds(0), Pose2D());
  EXPECT_TRUE(slam->Update(SeeWalls(kRoom, Pose2D(), Time::FromSeconds(0))).fused);
  slam->Predict(Time::FromSeconds(1), Eigen::Vector2d(0.1, 0.0));
  EXPECT_FALSE(slam->Update(SeeWalls(kRoom, Pose2D(0.1, 0, 0), Time::FromSeconds(1))).fused);
  const std::vector<PathPose> path = slam->BestPath();
  ASSERT_EQ(path.size(), 2u);
  EXPECT_NEAR((path[1].map_from_robot.translation() - path[0].map_from_robot.translation()).norm(),
              0.1, 1e-9);
  EXPECT_EQ(slam->stats().updates, 1u);
}

// CreateMcl is MCL by name: whatever the options' filter, the map is the known one and
// stays as it was through updates that see only part of it.
TEST_F(FastSlamTest, CreateMclLocalisesOnTheKnownMapWithoutChangingIt) {
  options_.set_filter(FastSlamOptions::FASTSLAM2);
  options_.set_particles(50);
  options_.set_min_update_translation_m(0.0);
  const LineMap map = MapOf(kRoom);
  Status status;
  auto mcl = CreateMcl(options_, map, &status);
  ASSERT_NE(mcl, nullptr) << status.message();
  EXPECT_EQ(mcl->options().filter(), FastSlamOptions::MCL);
  mcl->Initialize(Time::FromSeconds(0), Pose2D());
  for (int i = 1; i <= 5; ++i) {
    const Time t = Time::FromSeconds(0.1 * i);
    mcl->Predict(t, Eigen::Vector2d(1.0, 0.0));
    mcl->Update(SeeWalls({kRoom[0], kRoom[1]}, Pose2D(0.1 * i, 0.0, 0.0), t));
  }
  EXPECT_EQ(mcl->stats().updates, 5u);
  for (int k = 0; k < mcl->num_particles(); ++k) {
    ASSERT_EQ(mcl->particle_map(k).num_alive(), map.landmarks.size()) << "particle " << k;
  }
  EXPECT_NEAR(mcl->Estimate().map_from_robot.x, 0.5, 0.2);
}

TEST_F(FastSlamTest, RejectsInvalidOptionsAndMclWithoutAMap) {
  options_.set_particles(0);
  Status status;
  EXPECT_EQ(FastSlam::Create(options_, nullptr, &status), nullptr);
  EXPECT_NE(status.message().find("particles"), std::string::npos) << status.message();
  options_.set_particles(10);
  options_.set_filter(FastSlamOptions::MCL);
  EXPECT_EQ(FastSlam::Create(options_, nullptr, &status), nullptr);
  EXPECT_FALSE(status.ok());
}

}  // namespace
}  // namespace mrslam::slam
