#ifndef MRSLAM_COMMON_SLAM_FASTSLAM_H_
#define MRSLAM_COMMON_SLAM_FASTSLAM_H_

// Multirate asynchronous FastSLAM over line maps (PAPER.md 4, Algorithm 4): FastSLAM 1.0
// (motion proposal), FastSLAM 2.0 (proposal from the lines fused with the motion prior in
// information form) and MCL on a fixed known map (made by mcl.h's CreateMcl), one filter.
// Its parts: the scan-matching odometry that refines the motion prior
// (scan_match_odometry.h), what the laser could see for the miss count (laser_view.h), the
// association (data_association.h), the beams-to-map match (beam_map_matcher.h); here, per
// particle, the draw (DrawFromLineProposal, DrawFromMotion), the weight and the map update
// (UpdateParticleMap).
//
// Driving it: Initialize once, then, in time order, Predict to every instant the caller
// wants (every Ts, and to each scan's own stamp) with the input the hold gives for the
// step, and Update with each scan's lines at that stamp (PAPER.md 4: "predict to the
// measurement's own sampling time, then update").
//
// Prediction. All particles see the same input, so the motion since the last fused scan
// is integrated once per step for the whole set (its mean through the motion model and its
// covariance by F P F^T + Q, in the frame of the pose at the last fused scan): a step costs
// O(1), not O(M), and the discretisation is exactly that of the caller's Ts. Each
// particle's own draw from that motion happens at the next update: FastSLAM 1.0 and MCL
// sample it, FastSLAM 2.0 samples the proposal that fuses it with the lines.
//
// Update, per particle: predicted lines of the landmarks near the robot (spatial index),
// maximum-likelihood association with a gate (data_association.h), the pose draw and the
// importance weight, the landmark EKF updates, new landmarks by the inverse model,
// misses of landmarks in view and removal of the unstable ones; then normalisation and
// low-variance resampling when n_eff is low. Maps are shared copy-on-write between
// particles (landmark_store.h) and paths in a tree (path_tree.h).
//
// Deterministic for a given seed and call sequence. No I/O, no clock. Thread-compatible.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "common/geometry/angle.h"
#include "common/geometry/pose2d.h"
#include "common/map/line_map.h"
#include "common/motion/diff_drive_model.h"
#include "common/pose/pose_from_lines.h"
#include "common/pose/scan_matcher.h"
#include "common/sensor/pose_estimate.h"
#include "common/sensor/sensor_data.h"
#include "common/slam/beam_map_matcher.h"
#include "common/slam/data_association.h"
#include "common/slam/fastslam_options.pb.h"
#include "common/slam/landmark_store.h"
#include "common/slam/line_noise_estimator.h"
#include "common/slam/loop_closure.h"
#include "common/slam/path_tree.h"
#include "common/slam/scan_match_odometry.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam::slam {

// What the filter has done since Initialize.
struct FastSlamStats {
  uint64_t updates = 0;  // fused scans
  uint64_t resamples = 0;
  ScanMatchStats scan_match;  // the scan-matching odometry's (scan_match options)
  // Particle updates whose prior the beams-to-map match refined (map_match options), and
  // those where it was tried and refused, summed over particles.
  uint64_t map_matches = 0;
  uint64_t map_match_refusals = 0;
  // Fused scans whose motion was unknown (MarkMotionUnknown since the scan before).
  uint64_t unknown_motion_updates = 0;
};

struct UpdateResult {
  bool fused = false;  // false: too little motion since the last fused scan
  bool resampled = false;
  double n_eff = 0.0;         // before resampling
  int lines_used = 0;         // measurements after the length filter
  int matched = 0;            // in the best particle
  int new_landmarks = 0;      // in the best particle
  int removed_landmarks = 0;  // in the best particle
  uint32_t landmarks = 0;     // in the best particle's map after the update
  bool scan_matched = false;  // the motion prior was refined by scan matching
  // The line model noise the next scan's lines get (line_noise_adaptation), m and rad.
  double line_sigma_rho = 0.0;
  double line_sigma_theta = 0.0;
  // How well this scan's matched lines alone pin the best particle's pose: the sigma along
  // the least constrained direction of the position (m), and of the heading with the
  // position given (rad), from the lines' information sum H_x^T D^-1 H_x. A corridor's
  // parallel walls leave its axis free: kUnconstrained there, and with no matched line.
  static constexpr double kUnconstrained = 1000.0;
  double line_constraint_xy = kUnconstrained;
  double line_constraint_theta = kUnconstrained;
  // line_constraint_theta in degrees, kUnconstrained staying the same number.
  double line_constraint_theta_deg() const {
    return line_constraint_theta >= kUnconstrained ? kUnconstrained
                                                   : RadToDeg(line_constraint_theta);
  }
};

class FastSlam {
 public:
  // Validates the options (CheckOptions) and, for MCL, needs `known_map` (copied). For
  // FastSLAM 1.0/2.0 `known_map`, when given, is the map every particle starts from (a run
  // resumed after a restart), updated and extended from there.
  static std::unique_ptr<FastSlam> Create(const FastSlamOptions& options, const LineMap* known_map,
                                          Status* status);

  // Sets every particle to `map_from_robot` at `stamp` (MCL: spread by the initial
  // sigmas). Must be called first; may be called again to restart.
  void Initialize(Time stamp, const Pose2D& map_from_robot);
  bool initialized() const { return initialized_; }

  // Moves the set from the current time to `to` with the input v_w = (v, w) held over the
  // step. A step that does not advance time is ignored.
  void Predict(Time to, const Eigen::Vector2d& v_w, bool yaw_from_gyro = false);
  // Says that the motion since `since` (or since the last fused scan, if later) up to the
  // current time is unknown (the odometry silent): the motion's covariance grows by
  // FastSlamOptions.unknown_motion_* times that time, and the next Update fuses its scan
  // whatever the motion. Call it before that Update; again, it widens to the new time.
  // Nothing with those options 0.
  void MarkMotionUnknown(Time since);

  // Fuses one scan's lines (laser frame, LineScan::robot_from_laser gives the mounting)
  // at the current time, which should be lines.stamp. `scan`, when given, tells which
  // landmarks were occluded (for the miss count); without it every landmark within range
  // and the front half plane counts as in view.
  UpdateResult Update(const LineScan& lines, const LaserScan* scan = nullptr);

  // Weighted mean and covariance of the set at the current time.
  PoseEstimate Estimate() const;
  Time time() const { return time_; }

  // The best particle (highest weight; after resampling, the first child of the best).
  int best_index() const { return best_; }
  // Its whole path, one row per Update call (fused or not), oldest first.
  std::vector<PathPose> BestPath() const;
  // Its map (live landmarks).
  LineMap BestMap() const;
  uint32_t BestLandmarkCount() const;
  // The weighted mean of all particles' paths (path_tree.h MeanPath), the same rows.
  std::vector<PathPose> MeanPath() const;
  // The path FastSlamOptions.path_estimate chooses: BestPath or MeanPath, its loops
  // closed when FastSlamOptions.loop_closure is enabled (`loop_stats`, if given, says how).
  std::vector<PathPose> EstimatedPath(LoopClosureStats* loop_stats = nullptr) const;
  // The fused scans kept for loop closure.
  const std::vector<LoopKeyframe>& loop_keyframes() const { return loop_keyframes_; }

  // Moves particle i (tests; re-localisation of a kidnapped robot). Its path gets no row.
  void SetParticlePose(int i, const Pose2D& map_from_robot) { particles_[i].pose = map_from_robot; }

  int num_particles() const { return static_cast<int>(particles_.size()); }
  const Pose2D& particle_pose(int i) const { return particles_[i].pose; }
  double particle_log_weight(int i) const { return particles_[i].log_weight; }
  const LandmarkStore& particle_map(int i) const { return *particles_[i].map; }
  const FastSlamOptions& options() const { return options_; }
  // The line model noise (line_noise_adaptation) the next scan's lines get: m, rad.
  double line_sigma_rho() const { return line_noise_.sigma_rho(); }
  double line_sigma_theta() const { return line_noise_.sigma_theta(); }
  // The motion since the last fused scan, in the frame of the pose there, and its
  // covariance.
  const Pose2D& motion_since_update() const { return delta_; }
  const Eigen::Matrix3d& motion_covariance() const { return delta_covariance_; }
  FastSlamStats stats() const {
    FastSlamStats stats = stats_;
    stats.scan_match = scan_match_.stats();
    return stats;
  }
  // Seconds from where all particles' paths meet (their common ancestor in the path tree)
  // to now: how far back the set still holds alternatives, which is what a loop closure
  // chooses among; paths that started apart (initial spread) count from the start. Costs
  // particles times the depth below that point; for diagnostics.
  double SecondsSincePathsMet() const;

 private:
  struct Particle {
    Pose2D pose;  // at the last fused scan
    double log_weight = 0.0;
    // Shared between particles: resampling copies this pointer. Before its first write a
    // particle takes its own copy of the store, which itself shares the chunks and cells
    // (landmark_store.h); MCL's known map is never copied at all.
    std::shared_ptr<const LandmarkStore> map;
    PathNodePtr node;
    uint64_t next_landmark_id = 1;
  };
  struct ParticleOutcome {
    int matched = 0;
    int added = 0;
    int removed = 0;
    double log_weight = 0.0;  // this scan's, before options_.weight_exponent()
    // The misses of walls last updated far back, before options_.revisit_miss_exponent().
    double revisit_log_weight = 0.0;
  };

  FastSlam(const FastSlamOptions& options, const LineMap* known_map);

  // The scan's lines in the robot frame with the model noise added (more heading noise for
  // a short segment, line_sigma_end_m, and for a curve's chord that the edge of `scan`'s
  // view cuts, curve_chords); the model noise's own part of each one's covariance goes to
  // model_noise_ (for line_noise_, which leaves those two out).
  std::vector<LineMeasurement> MakeMeasurements(const LineScan& lines, const LaserScan* scan);
  // The heading variance (rad^2) that line_sigma_end_m adds to a segment this long (m).
  double EndPointHeadingVariance(double segment_length) const;
  // The previous best particle's matched lines tell line_noise_ how large the model noise
  // is: their innovation covariance `prior_part` (H_x Sigma H_x^T, zero for a drawn pose)
  // plus the landmark-and-noise term, less the model noise.
  void CollectInnovations(const LandmarkStore& map, const Eigen::Matrix3d& pose_covariance);
  // The previous best particle's matched lines' information about its pose (line_information_).
  void NoteLineInformation();
  // One particle's update: its pose drawn (DrawFromLineProposal or DrawFromMotion), its
  // weight, then its map (UpdateParticleMap) and its path.
  ParticleOutcome UpdateParticle(const std::vector<LineMeasurement>& measurements,
                                 const std::vector<double>& log_floors, const LineScan& lines,
                                 const LaserScan* scan, double query_radius,
                                 const SharedOffsets& offsets, Particle* particle);
  // FastSLAM 2.0's proposal, and MCL's with mcl_line_proposal.
  bool UsesLineProposal() const;
  // The beams-to-map match of the particle's map near the prior (candidates_), when the
  // map_match options ask for it and the scan has beams: on a match the prior becomes the
  // match; either way the weight pays the match's prior distance or the refusal.
  bool MatchBeamsToParticleMap(const LandmarkStore& map, Pose2D* prior, Eigen::Matrix3d* prior_cov,
                               double* log_weight);
  // FastSLAM 2.0: associates against the prior, draws from the lines fused with it in
  // information form (or from PoseEst, proposal POSE_FROM_LINES) and adds the matched
  // lines' marginal likelihood to the weight.
  Pose2D DrawFromLineProposal(const std::vector<LineMeasurement>& measurements,
                              const std::vector<double>& log_floors, const LandmarkStore& map,
                              const Pose2D& prior, const Eigen::Matrix3d& prior_cov,
                              bool map_matched, double* log_weight);
  // FastSLAM 1.0 and MCL: draws from the motion alone, then associates from the drawn pose
  // and weighs by the lines' likelihood.
  Pose2D DrawFromMotion(const std::vector<LineMeasurement>& measurements,
                        const std::vector<double>& log_floors, const LandmarkStore& map,
                        double query_radius, const Pose2D& pose_at_update, double* log_weight);
  // SLAM's map update from the drawn pose: EKF updates of the matched landmarks, misses of
  // those in view (removing the unstable ones), new landmarks from the unmatched lines.
  void UpdateParticleMap(const std::vector<LineMeasurement>& measurements, const LineScan& lines,
                         const LaserScan* scan, const Pose2D& pose, Particle* particle,
                         ParticleOutcome* outcome);
  Eigen::Matrix3d PriorCovariance(const Pose2D& pose_at_update) const;
  // Adds the floors of the motion prior (min_prior_sigma_*) to a covariance of (x, y, theta).
  void AddPriorFloors(Eigen::Matrix3d* cov) const;
  // Keeps the scan being fused (current_points_) for loop closure if the robot has moved
  // LoopClosureOptions.keyframe_spacing_* since the last one kept.
  void KeepLoopKeyframe(Time stamp);
  void Resample(const std::vector<double>& weights);

  FastSlamOptions options_;
  DiffDriveModel motion_;
  ScanMatchOdometry scan_match_;
  AssociationOptions association_;
  PoseFromLinesOptions pose_options_;
  LineNoiseEstimator line_noise_;
  bool collect_innovations_ = false;  // the particle being updated is the previous best
  std::vector<Eigen::Matrix2d> model_noise_;  // per measurement, robot frame
  Eigen::Matrix3d line_information_ = Eigen::Matrix3d::Zero();  // of this scan, best particle
  bool slam_ = true;  // false for MCL: the map is fixed
  std::shared_ptr<const LandmarkStore> known_map_;
  uint64_t first_landmark_id_ = 1;  // after the known map's ids
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  bool initialized_ = false;
  Time time_;
  Pose2D delta_;
  Eigen::Matrix3d delta_covariance_ = Eigen::Matrix3d::Zero();
  double travelled_ = 0.0;  // m since the last fused scan
  double turned_ = 0.0;     // rad since the last fused scan
  double odometer_ = 0.0;   // m since the start
  double unknown_s_ = 0.0;  // s of unknown motion (MarkMotionUnknown) widened for so far
  bool first_update_ = true;
  std::vector<StampedOffset> pending_;  // scans since the last fused one
  int best_ = 0;
  FastSlamStats stats_;  // its scan_match part lives in scan_match_
  Time last_fused_time_;
  std::optional<ScanPoints> current_points_;  // beams of the scan being fused
  std::vector<LoopKeyframe> loop_keyframes_;
  Pose2D since_loop_keyframe_;  // the motion since the last of them, and its covariance
  Eigen::Matrix3d since_loop_keyframe_covariance_ = Eigen::Matrix3d::Zero();
  // Scratch reused across particles.
  std::vector<uint32_t> candidates_;
  std::vector<LineAssociation> associations_;
  std::vector<LinePair> pairs_;
  std::vector<MapSegment> walls_;
  std::vector<ParticleOutcome> outcomes_;
};

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_FASTSLAM_H_
