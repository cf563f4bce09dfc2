#include "common/estimator/slam_estimator.h"

#include <gtest/gtest.h>

#include <set>

#include "common/geometry/angle.h"
#include "common/motion/arc_motion.h"
#include "tests/support/wall_world.h"

namespace mrslam {
namespace {

using testing::MapOf;
using testing::SeeWalls;
using testing::Wall;

const std::vector<Wall> kRoom = {
    {{-4, -3}, {6, -3}}, {{6, -3}, {6, 4}}, {{6, 4}, {-4, 4}}, {{-4, 4}, {-4, -3}}};

// Drives straight along x at 0.25 m/s for `seconds`: odometry (body velocity) every 0.1 s,
// the room's lines every 0.4 s.
void DriveStraight(SlamEstimator* estimator, double seconds) {
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) {
    const Time t = Time::FromSeconds(0.1 * k);
    OdometrySample odometry;
    odometry.stamp = t;
    odometry.seq = k;
    odometry.velocity = Eigen::Vector2d(0.25, 0.0);
    (void)estimator->AddOdometry(odometry);
    if (k % 4 == 0) {
      LineScan lines = SeeWalls(kRoom, Pose2D(0.025 * k, 0.0, 0.0), t);
      lines.seq = k / 4;
      (void)estimator->AddLines(std::move(lines));
    }
  }
  estimator->Flush();
}

EstimatorOptions StartedOffByTenCentimetres() {
  EstimatorOptions options;
  options.mutable_fastslam()->set_filter(slam::FastSlamOptions::FASTSLAM2);
  options.mutable_fastslam()->set_particles(20);
  options.set_initial_y_m(0.1);  // the truth starts at (0, 0, 0)
  return options;
}

TEST(SlamEstimatorTest, AResumedRunLocalisesOnTheMapItStartsFrom) {
  const LineMap room = MapOf(kRoom);
  Status status;
  auto resumed = SlamEstimator::Create(StartedOffByTenCentimetres(), &room, &status);
  ASSERT_TRUE(resumed) << status.message();
  DriveStraight(resumed.get(), 12.0);
  auto fresh = SlamEstimator::Create(StartedOffByTenCentimetres(), nullptr, &status);
  ASSERT_TRUE(fresh) << status.message();
  DriveStraight(fresh.get(), 12.0);

  // On the known walls the 10 cm start error is corrected; a fresh map is built around
  // the wrong start and keeps it.
  const PoseEstimate on_map = resumed->filter().Estimate();
  const PoseEstimate on_own = fresh->filter().Estimate();
  EXPECT_NEAR(on_map.map_from_robot.x, 3.0, 0.05);
  EXPECT_NEAR(on_map.map_from_robot.y, 0.0, 0.03);
  EXPECT_NEAR(on_own.map_from_robot.y, 0.1, 0.03);
  // The known walls are updated, not added again.
  const LineMap map = resumed->filter().BestMap();
  std::set<uint64_t> ids;
  for (const MapLandmark& m : map.landmarks) ids.insert(m.id);
  EXPECT_EQ(ids, (std::set<uint64_t>{1, 2, 3, 4}));
}

TEST(SlamEstimatorTest, NewLandmarksOfAResumedRunGetIdsAfterTheMapsOwn) {
  LineMap three_walls = MapOf({kRoom[0], kRoom[1], kRoom[2]});
  for (MapLandmark& m : three_walls.landmarks) m.id += 40;  // 41, 42, 43
  EstimatorOptions options = StartedOffByTenCentimetres();
  options.set_initial_y_m(0.0);
  Status status;
  auto estimator = SlamEstimator::Create(options, &three_walls, &status);
  ASSERT_TRUE(estimator) << status.message();
  DriveStraight(estimator.get(), 2.0);
  std::set<uint64_t> ids;
  for (const MapLandmark& m : estimator->filter().BestMap().landmarks) ids.insert(m.id);
  EXPECT_EQ(ids, (std::set<uint64_t>{41, 42, 43, 44}));
}

// One particle, no motion noise: the filter's pose is the motion it was given.
EstimatorOptions Noiseless() {
  EstimatorOptions options;
  slam::FastSlamOptions& f = *options.mutable_fastslam();
  f.set_filter(slam::FastSlamOptions::FASTSLAM1);
  f.set_particles(1);
  MotionNoiseOptions& noise = *f.mutable_motion()->mutable_noise();
  for (auto set : {&MotionNoiseOptions::set_d_var_per_m, &MotionNoiseOptions::set_d_var_per_rad,
                   &MotionNoiseOptions::set_phi_var_per_m, &MotionNoiseOptions::set_phi_var_per_rad,
                   &MotionNoiseOptions::set_lateral_var_per_m, &MotionNoiseOptions::set_d_var_per_s,
                   &MotionNoiseOptions::set_phi_var_per_s}) {
    (noise.*set)(0.0);
  }
  options.set_initial_pose_from_odometry(true);
  options.mutable_scheduler()->set_max_lag_s(3600);
  return options;
}

// Integrated odometry poses along a curve, stamped as intel.clf's logger stamps them: in
// bunches a millisecond apart, with gaps of up to 1.2 s between bunches.
std::vector<OdometrySample> BunchedPoses() {
  std::vector<OdometrySample> samples;
  const double gaps[] = {0.001, 0.4, 0.001, 0.002, 1.2, 0.001, 0.35, 0.8, 0.001, 0.5};
  double t = 10.0;
  Pose2D pose(1.0, 2.0, 0.3);
  for (int k = 0; k < 10; ++k) {
    OdometrySample o;
    o.stamp = Time::FromSeconds(t);
    o.seq = k;
    o.odom_from_robot = pose;
    samples.push_back(o);
    t += gaps[k];
    // The robot's true motion is not what the stamps say: an arc of 0.1 to 0.19 m and a
    // turn a sample, however long the interval.
    pose = pose * ArcIncrement(0.1 + 0.01 * k, 0.05 * (k % 3) - 0.04);
  }
  return samples;
}

// The pose predicted to the last sample's stamp (the update there draws the particles with
// the proposal's floor on its spread: not the motion alone).
Pose2D FinalPose(const EstimatorOptions& options, const std::vector<OdometrySample>& poses,
                 bool* increments) {
  Status status;
  auto estimator = SlamEstimator::Create(options, nullptr, &status);
  EXPECT_TRUE(estimator) << status.message();
  std::optional<Pose2D> predicted;
  estimator->SetPoseCallback([&](const PoseEstimate& p) {
    if (p.kind == PoseKind::kPredicted && p.stamp == poses.back().stamp) {
      predicted = p.map_from_robot;
    }
  });
  for (const OdometrySample& o : poses) (void)estimator->AddOdometry(o);
  // An empty line scan at the last stamp predicts the filter to it.
  LineScan end;
  end.stamp = poses.back().stamp;
  EXPECT_TRUE(estimator->AddLines(end).ok());
  estimator->Flush();
  *increments = estimator->odometry_as_increments().value_or(false);
  EXPECT_TRUE(predicted.has_value()) << "no pose predicted to the last stamp";
  return predicted.value_or(Pose2D());
}

TEST(SlamEstimatorTest, PoseOnlyOdometryIsAppliedAsItsExactIncrementsWhateverTheStamps) {
  const std::vector<OdometrySample> poses = BunchedPoses();
  const Pose2D truth = RelativePose(*poses.front().odom_from_robot, *poses.back().odom_from_robot);
  const Pose2D start = *poses.front().odom_from_robot;  // the map frame is the odometry's
  bool increments = false;
  const Pose2D automatic = start.inverse() * FinalPose(Noiseless(), poses, &increments);
  EXPECT_TRUE(increments) << "AUTO: pose-only samples are increments";
  EXPECT_NEAR(automatic.x, truth.x, 1e-9);
  EXPECT_NEAR(automatic.y, truth.y, 1e-9);
  EXPECT_NEAR(AngleDifference(automatic.theta, truth.theta), 0.0, 1e-9);

  // The same samples differenced into velocities through the hold: the bunched stamps make
  // spikes of v = d / dt, and the pose misses by far more.
  EstimatorOptions velocity = Noiseless();
  velocity.set_odometry_input(EstimatorOptions::VELOCITY);
  velocity.mutable_odometry_velocity()->set_max_interval_s(2.0);
  const Pose2D through_hold = start.inverse() * FinalPose(velocity, poses, &increments);
  EXPECT_FALSE(increments);
  EXPECT_GT((through_hold.translation() - truth.translation()).norm(), 0.05);
}

TEST(SlamEstimatorTest, AnIncrementAcrossAPauseIsAppliedInFull) {
  // A logging pause of 30 s after the fifth pose, in which the robot drove 1.7 m and
  // turned by 130 deg: no one arc goes there.
  std::vector<OdometrySample> poses = BunchedPoses();
  const Duration pause = Duration::Seconds(30.0);
  for (size_t k = 5; k < poses.size(); ++k) {
    poses[k].stamp = poses[k].stamp + pause;
    poses[k].odom_from_robot = *poses[4].odom_from_robot * Pose2D(1.2, -1.2, DegToRad(-130)) *
                               RelativePose(*poses[4].odom_from_robot, *poses[k].odom_from_robot);
  }
  const Pose2D truth = RelativePose(*poses.front().odom_from_robot, *poses.back().odom_from_robot);
  const Pose2D start = *poses.front().odom_from_robot;
  bool increments = false;
  const Pose2D bridged = start.inverse() * FinalPose(Noiseless(), poses, &increments);
  ASSERT_TRUE(increments);
  EXPECT_NEAR(bridged.x, truth.x, 1e-6);
  EXPECT_NEAR(bridged.y, truth.y, 1e-6);
  EXPECT_NEAR(AngleDifference(bridged.theta, truth.theta), 0.0, 1e-6);

  // As before: the pause's motion dropped, the pose misses by about the step.
  EstimatorOptions dropped = Noiseless();
  dropped.set_increments_after_pause(false);
  const Pose2D lost = start.inverse() * FinalPose(dropped, poses, &increments);
  EXPECT_GT((lost.translation() - truth.translation()).norm(), 1.0);
}

// Drives along x at 0.25 m/s for 20 s with pose odometry every 0.1 s, silent from 4 to
// 14 s, and the room's lines every 0.2 s throughout (`laser_silent_too`: none from 4 to
// 13.8 s); `unknown_motion` sets FastSlamOptions.unknown_motion_*. Returns the largest
// position error of the updated poses in the silence and the final one.
struct SilenceRun {
  double worst_in_silence_m = 0.0;
  double final_m = 0.0;
  Pose2D final;
  uint64_t tracked = 0;
  uint64_t bridged = 0;
  uint64_t unknown_motion_updates = 0;
};
struct SilenceCase {
  bool unknown_motion = true;
  bool laser_silent_too = false;
  bool single_rate = false;
  bool silent = true;      // false: no silence at all
  int odometry_every = 1;  // odometry poses every this many 0.1 s
  int steps = 200;         // of 0.1 s
  double odometry_offset_s = 0.0;  // the odometry's stamps after the lines'
};
SilenceRun DriveThroughAnOdometrySilence(const SilenceCase& c) {
  const bool unknown_motion = c.unknown_motion;
  EstimatorOptions options = StartedOffByTenCentimetres();
  if (c.single_rate) options.mutable_scheduler()->set_rate_mode(SchedulerOptions::SINGLE_RATE);
  options.set_initial_y_m(0.0);
  options.set_initial_pose_from_odometry(true);
  options.mutable_scheduler()->set_max_lag_s(3600);  // as offline
  if (unknown_motion) {
    options.mutable_fastslam()->set_unknown_motion_speed_mps(1.0);
    options.mutable_fastslam()->set_unknown_motion_yaw_rate_deg_s(90.0);
  }
  Status status;
  auto estimator = SlamEstimator::Create(options, nullptr, &status);
  EXPECT_TRUE(estimator) << status.message();
  SilenceRun run;
  estimator->SetPoseCallback([&](const PoseEstimate& p) {
    const double t = p.stamp.seconds();
    if (p.kind != PoseKind::kUpdated || t <= 4.0 || t >= 14.0) return;
    const double error = (p.map_from_robot.translation() - Eigen::Vector2d(0.25 * t, 0)).norm();
    run.worst_in_silence_m = std::max(run.worst_in_silence_m, error);
  });
  for (int k = 0; k <= c.steps; ++k) {
    const double t = 0.1 * k;
    const Pose2D truth(0.25 * t, 0.0, 0.0);
    if ((!c.silent || t < 4.0 - 1e-9 || t > 14.0 + 1e-9) && k % c.odometry_every == 0) {
      OdometrySample odometry;
      odometry.stamp = Time::FromSeconds(t + c.odometry_offset_s);
      odometry.seq = k;
      odometry.odom_from_robot = Pose2D(0.25 * (t + c.odometry_offset_s), 0.0, 0.0);
      (void)estimator->AddOdometry(odometry);
    }
    if (k % 2 == 0 && !(c.laser_silent_too && t > 4.0 && t < 13.7)) {
      LineScan lines = SeeWalls(kRoom, truth, Time::FromSeconds(t));
      lines.seq = k / 2;
      (void)estimator->AddLines(std::move(lines));
    }
  }
  estimator->Flush();
  run.final = estimator->filter().Estimate().map_from_robot;
  run.final_m = (run.final.translation() - Eigen::Vector2d(5.0, 0.0)).norm();
  run.tracked = estimator->odometry_pauses_tracked();
  run.bridged = estimator->odometry_pauses_bridged();
  run.unknown_motion_updates = estimator->unknown_motion_updates();
  return run;
}

TEST(SlamEstimatorTest, TheScansCarryThePoseWhileTheOdometryIsSilent) {
  for (bool single_rate : {false, true}) {
    SCOPED_TRACE(single_rate ? "single rate" : "multirate");
    SilenceCase c;
    c.single_rate = single_rate;
    const SilenceRun carried = DriveThroughAnOdometrySilence(c);
    EXPECT_LT(carried.worst_in_silence_m, 0.1);
    EXPECT_LT(carried.final_m, 0.1);
    EXPECT_EQ(carried.tracked, 1u);
    EXPECT_EQ(carried.bridged, 0u) << "the pause's increment is not applied on top";
    EXPECT_GE(carried.unknown_motion_updates, 45u);  // every scan of the 10 s
  }

  // Off: the pose stands still in the silence (2.5 m behind at its end) and the pause's
  // increment makes the motion up when the odometry is back.
  SilenceCase off;
  off.unknown_motion = false;
  // The pause's increment made the motion up, the scans carried nothing.
  auto expect_bridged = [](const SilenceRun& run) {
    EXPECT_LT(run.final_m, 0.1);
    EXPECT_EQ(run.tracked, 0u);
    EXPECT_EQ(run.bridged, 1u);
    EXPECT_EQ(run.unknown_motion_updates, 0u);
  };
  const SilenceRun held = DriveThroughAnOdometrySilence(off);
  EXPECT_GT(held.worst_in_silence_m, 2.0);
  expect_bridged(held);

  // The laser silent too but for one scan at the end: the scans did not cover the pause
  // (a prior 10 s wide would not hold the pose); its increment makes the motion up.
  SilenceCase laser_too;
  laser_too.laser_silent_too = true;
  expect_bridged(DriveThroughAnOdometrySilence(laser_too));
}

TEST(SlamEstimatorTest, WithoutASilenceTheUnknownMotionSettingsChangeNothing) {
  // Odometry every 0.1 s, 0.05 s after the lines, which come every 0.2 s: a laser period
  // spans several odometry intervals (single rate holds the first over it). The odometry
  // has the last word (20.05 s): past it the motion would be unknown.
  for (bool single_rate : {false, true}) {
    SCOPED_TRACE(single_rate ? "single rate" : "multirate");
    SilenceCase c;
    c.silent = false;
    c.odometry_offset_s = 0.05;
    c.single_rate = single_rate;
    const SilenceRun on = DriveThroughAnOdometrySilence(c);
    c.unknown_motion = false;
    const SilenceRun off = DriveThroughAnOdometrySilence(c);
    EXPECT_EQ(on.unknown_motion_updates, 0u);
    EXPECT_EQ(on.final.x, off.final.x);
    EXPECT_EQ(on.final.y, off.final.y);
    EXPECT_EQ(on.final.theta, off.final.theta);
  }
}

TEST(SlamEstimatorTest, AResetOfTheOdometryFrameIsNotTakenAsMotion) {
  // The same poses, but from the sixth on the driver has restarted: they are in a frame
  // whose origin is where the robot was then, turned by 1 rad.
  const std::vector<OdometrySample> original = BunchedPoses();
  std::vector<OdometrySample> poses = original;
  const Pose2D truth = RelativePose(*poses.front().odom_from_robot, *poses.back().odom_from_robot);
  const Pose2D start = *poses.front().odom_from_robot;
  // Without the reset the motion 5 -> 6 would be taken too: it is lost with the jump.
  const Pose2D lost = RelativePose(*poses[5].odom_from_robot, *poses[6].odom_from_robot);
  const Pose2D reset_from_old = Pose2D(0.0, 0.0, 1.0) * poses[6].odom_from_robot->inverse();
  for (size_t k = 6; k < poses.size(); ++k) {
    poses[k].odom_from_robot = reset_from_old * *poses[k].odom_from_robot;
  }
  Status status;
  auto estimator = SlamEstimator::Create(Noiseless(), nullptr, &status);
  ASSERT_TRUE(estimator) << status.message();
  std::optional<Pose2D> predicted;
  estimator->SetPoseCallback([&](const PoseEstimate& p) {
    if (p.kind == PoseKind::kPredicted && p.stamp == poses.back().stamp) {
      predicted = p.map_from_robot;
    }
  });
  int refused = 0;
  for (const OdometrySample& o : poses) refused += estimator->AddOdometry(o).ok() ? 0 : 1;
  LineScan end;
  end.stamp = poses.back().stamp;
  ASSERT_TRUE(estimator->AddLines(end).ok());
  estimator->Flush();
  EXPECT_EQ(estimator->odometry_jumps(), 1u);
  EXPECT_EQ(refused, 2) << "the first pose (nothing to difference) and the jump";
  ASSERT_TRUE(predicted.has_value());
  // Every increment but the one across the reset, in the map frame.
  const Pose2D before = RelativePose(start, *original[5].odom_from_robot);
  const Pose2D after =
      RelativePose(*original[6].odom_from_robot, *original.back().odom_from_robot);
  const Pose2D expected = before * after;
  // Over the jump's 1 ms the robot is not predicted to move (0.1 mm).
  const Pose2D got = start.inverse() * *predicted;
  EXPECT_NEAR(got.x, expected.x, 1e-3);
  EXPECT_NEAR(got.y, expected.y, 1e-3);
  EXPECT_NEAR(AngleDifference(got.theta, expected.theta), 0.0, 1e-4);
  // And it is not where the truth is by just the lost step.
  EXPECT_GT((got.translation() - truth.translation()).norm(), 0.5 * lost.translation().norm());
}

TEST(SlamEstimatorTest, OdometryWithSpeedsGoesThroughTheHoldsAndIncrementsNeedAPose) {
  Status status;
  auto automatic = SlamEstimator::Create(Noiseless(), nullptr, &status);
  ASSERT_TRUE(automatic) << status.message();
  EXPECT_FALSE(automatic->odometry_as_increments().has_value());
  // An encoder's first sample has a pose and no speeds yet (the simulator's): not settled.
  OdometrySample first;
  first.odom_from_robot = Pose2D();
  EXPECT_FALSE(automatic->AddOdometry(first).ok());  // no motion told yet
  EXPECT_FALSE(automatic->odometry_as_increments().has_value());
  OdometrySample with_speeds;
  with_speeds.stamp = Time::FromSeconds(0.1);
  with_speeds.velocity = Eigen::Vector2d(0.5, 0.0);
  with_speeds.odom_from_robot = Pose2D(0.05, 0, 0);
  ASSERT_TRUE(automatic->AddOdometry(with_speeds).ok());
  EXPECT_EQ(automatic->odometry_as_increments(), std::optional<bool>(false));

  EstimatorOptions options = Noiseless();
  options.set_odometry_input(EstimatorOptions::INCREMENTS);
  auto increments = SlamEstimator::Create(options, nullptr, &status);
  ASSERT_TRUE(increments) << status.message();
  OdometrySample speeds_only;
  speeds_only.velocity = Eigen::Vector2d(0.5, 0.0);
  const Status refused = increments->AddOdometry(speeds_only);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("has no pose"), std::string::npos) << refused.message();
  EXPECT_EQ(increments->refused_odometry(), 1u);
}

// A scan and its lines, as the line extractor would publish them.
struct ScanAndLines {
  LaserScan scan;
  LineScan lines;
};
ScanAndLines At(double seconds, uint64_t seq) {
  ScanAndLines s;
  s.scan.stamp = s.lines.stamp = Time::FromSeconds(seconds);
  s.scan.seq = s.lines.scan_seq = seq;
  s.lines.seq = seq;
  s.scan.angle_min = -1.5;
  s.scan.angle_increment = 0.01;
  s.scan.range_max = 30;
  s.scan.ranges.assign(300, 5.0f);
  return s;
}

TEST(SlamEstimatorTest, LinesAreJoinedWithTheirScanByStampAndSeqWhateverComesFirst) {
  EstimatorOptions options = Noiseless();
  options.set_initial_pose_from_odometry(false);  // no odometry in this test
  options.mutable_scheduler()->set_max_lag_s(0.5);
  Status status;
  auto estimator = SlamEstimator::Create(options, nullptr, &status);
  ASSERT_TRUE(estimator) << status.message();
  int updates = 0;
  estimator->SetUpdateCallback([&](const LineScan&, const slam::UpdateResult&) { ++updates; });

  // The scan first, as usual.
  ScanAndLines a = At(1.0, 0);
  ASSERT_TRUE(estimator->AddLaserScan(a.scan).ok());
  ASSERT_TRUE(estimator->AddLines(a.lines).ok());
  // The lines first: they wait for their scan, then are fused with it.
  ScanAndLines b = At(1.4, 1);
  ASSERT_TRUE(estimator->AddLines(b.lines).ok());
  EXPECT_EQ(estimator->join_stats().waited, 1u);
  estimator->AdvanceTo(Time::FromSeconds(1.8));  // within 0.9 of the lag: still waiting
  ASSERT_TRUE(estimator->AddLaserScan(b.scan).ok());
  // Two line scans ahead of their scans (a packet being repaired): both wait, in order.
  ScanAndLines c = At(1.8, 2), d = At(2.2, 3);
  ASSERT_TRUE(estimator->AddLines(c.lines).ok());
  ASSERT_TRUE(estimator->AddLines(d.lines).ok());
  ASSERT_TRUE(estimator->AddLaserScan(c.scan).ok());
  ASSERT_TRUE(estimator->AddLaserScan(d.scan).ok());
  // Lines whose scan was lost: a newer scan tells.
  ScanAndLines e = At(2.6, 4), f = At(3.0, 5);
  ASSERT_TRUE(estimator->AddLines(e.lines).ok());
  ASSERT_TRUE(estimator->AddLaserScan(f.scan).ok());
  ASSERT_TRUE(estimator->AddLines(f.lines).ok());
  // Lines whose scan never comes: just before data time would make them late.
  ScanAndLines g = At(3.4, 6);
  ASSERT_TRUE(estimator->AddLines(g.lines).ok());
  estimator->AdvanceTo(Time::FromSeconds(3.8));
  EXPECT_EQ(estimator->join_stats().with_scan + estimator->join_stats().without_scan +
                static_cast<uint64_t>(estimator->scheduler().queued()),
            6u);                                  // g still waits
  estimator->AdvanceTo(Time::FromSeconds(3.86));  // 0.46 s on: 0.9 of the 0.5 s lag
  estimator->Flush();
  EXPECT_EQ(updates, 7);
  EXPECT_EQ(estimator->join_stats().with_scan, 5u);     // a, b, c, d, f
  EXPECT_EQ(estimator->join_stats().without_scan, 2u);  // e, g
  EXPECT_EQ(estimator->join_stats().waited, 5u);        // b, c, d, e, g
  EXPECT_EQ(estimator->scheduler().stats().streams[2].late, 0u);
}

TEST(SlamEstimatorTest, InTheOdometryFrameLinesBeforeTheFirstOdometryPoseWaitForIt) {
  Status status;
  auto estimator = SlamEstimator::Create(Noiseless(), nullptr, &status);
  ASSERT_TRUE(estimator) << status.message();
  int updates = 0;
  estimator->SetUpdateCallback([&](const LineScan&, const slam::UpdateResult&) { ++updates; });
  ASSERT_TRUE(estimator->AddLines(At(1.0, 0).lines).ok());
  EXPECT_EQ(estimator->join_stats().waited_for_odometry, 1u);
  EXPECT_FALSE(estimator->filter().initialized());
  OdometrySample first;
  first.stamp = Time::FromSeconds(1.01);
  first.odom_from_robot = Pose2D(-3.0, 8.3, 3.1);
  (void)estimator->AddOdometry(first);
  estimator->Flush();
  EXPECT_EQ(updates, 1);
  // The map frame is the odometry's: the filter started at the first odometry pose.
  EXPECT_NEAR(estimator->filter().Estimate().map_from_robot.x, -3.0, 0.05);
  EXPECT_NEAR(estimator->filter().Estimate().map_from_robot.y, 8.3, 0.05);
}

TEST(SlamEstimatorTest, WithoutRawScansLinesAreFusedAtOnce) {
  EstimatorOptions fresh = Noiseless();
  fresh.set_initial_pose_from_odometry(false);
  Status status;
  auto estimator = SlamEstimator::Create(fresh, nullptr, &status);
  ASSERT_TRUE(estimator) << status.message();
  ASSERT_TRUE(estimator->AddLines(At(1.0, 0).lines).ok());
  EXPECT_EQ(estimator->join_stats().waited, 0u);
}

}  // namespace
}  // namespace mrslam
