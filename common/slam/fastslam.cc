#include "common/slam/fastslam.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check/check.h"
#include "common/config/options_loader.h"
#include "common/geometry/angle.h"
#include "common/geometry/pose_mean.h"
#include "common/slam/curve_chords.h"
#include "common/slam/laser_view.h"
#include "common/slam/pose_graph.h"
#include "common/slam/resampling.h"

namespace mrslam::slam {
namespace {

double Sigmoid(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }

// A draw from N(0, cov) (3-d). cov must be symmetric positive definite.
Eigen::Vector3d SampleGaussian(const Eigen::Matrix3d& cov, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d e(normal(rng), normal(rng), normal(rng));
  Eigen::LLT<Eigen::Matrix3d> llt(cov);
  if (llt.info() != Eigen::Success) {
    // Not positive definite (round-off): fall back on the diagonal.
    return cov.diagonal().cwiseMax(0.0).cwiseSqrt().cwiseProduct(e);
  }
  return llt.matrixL() * e;
}

Pose2D AddToPose(const Pose2D& pose, const Eigen::Vector3d& d) {
  return Pose2D(pose.x + d.x(), pose.y + d.y(), pose.theta + d.z());
}

}  // namespace

std::unique_ptr<FastSlam> FastSlam::Create(const FastSlamOptions& options, const LineMap* known_map,
                                           Status* status) {
  if (Status s = CheckOptions(options); !s.ok()) {
    *status = s;
    return nullptr;
  }
  const LineNoiseAdaptation& adaptation = options.line_noise_adaptation();
  if (adaptation.min_sigma_rho_m() > adaptation.max_sigma_rho_m() ||
      adaptation.min_sigma_theta_deg() > adaptation.max_sigma_theta_deg()) {
    *status = Status::Error("line_noise_adaptation: a minimum above its maximum");
    return nullptr;
  }
  if (options.filter() == FastSlamOptions::MCL && known_map == nullptr) {
    *status = Status::Error("MCL needs a known map");
    return nullptr;
  }
  *status = Status::Ok();
  return std::unique_ptr<FastSlam>(new FastSlam(options, known_map));
}

FastSlam::FastSlam(const FastSlamOptions& options, const LineMap* known_map)
    : options_(options),
      motion_(options.motion()),
      scan_match_(options.scan_match()),
      line_noise_(options.line_noise_adaptation(), options.line_sigma_rho_m(),
                  DegToRad(options.line_sigma_theta_deg()), options.association_gate_chi2()),
      rng_(options.seed()) {
  association_.gate_chi2 = options.association_gate_chi2();
  association_.overlap_margin = options.overlap_margin_m();
  pose_options_.sigma_rho = options.line_sigma_rho_m();
  pose_options_.sigma_theta = DegToRad(options.line_sigma_theta_deg());
  pose_options_.fuse_prior = true;
  slam_ = options.filter() != FastSlamOptions::MCL;
  if (known_map) {  // MCL's fixed map, or the map a resumed SLAM run starts from
    LandmarkStore store(options.grid_cell_m());
    for (const MapLandmark& m : known_map->landmarks) {
      store.Add(LandmarkFromMap(m));
      first_landmark_id_ = std::max(first_landmark_id_, m.id + 1);
    }
    known_map_ = std::make_shared<const LandmarkStore>(std::move(store));
  }
}

void FastSlam::Initialize(Time stamp, const Pose2D& map_from_robot) {
  particles_.clear();
  particles_.resize(options_.particles());
  const double sigma_xy = options_.initial_sigma_xy_m();
  const double sigma_theta = DegToRad(options_.initial_sigma_theta_deg());
  std::normal_distribution<double> normal(0.0, 1.0);
  const PathNodePtr root = std::make_shared<PathNode>(stamp, map_from_robot, nullptr);
  for (Particle& p : particles_) {
    p.pose = map_from_robot;
    if (sigma_xy > 0.0 || sigma_theta > 0.0) {
      p.pose = Pose2D(map_from_robot.x + sigma_xy * normal(rng_),
                      map_from_robot.y + sigma_xy * normal(rng_),
                      map_from_robot.theta + sigma_theta * normal(rng_));
    }
    p.log_weight = 0.0;
    // Every particle starts from the known map; SLAM copies it on its first write (the
    // store shares its chunks), MCL never does.
    p.map = known_map_ ? known_map_ : std::make_shared<LandmarkStore>(options_.grid_cell_m());
    p.next_landmark_id = first_landmark_id_;
    p.node = sigma_xy > 0.0 || sigma_theta > 0.0
                 ? std::make_shared<PathNode>(stamp, p.pose, nullptr)
                 : root;
  }
  time_ = stamp;
  delta_ = Pose2D();
  delta_covariance_.setZero();
  travelled_ = turned_ = unknown_s_ = 0.0;
  first_update_ = true;
  pending_.clear();
  best_ = 0;
  stats_ = FastSlamStats();
  scan_match_.Reset();
  loop_keyframes_.clear();
  since_loop_keyframe_ = Pose2D();
  since_loop_keyframe_covariance_.setZero();
  last_fused_time_ = stamp;
  initialized_ = true;
}

void FastSlam::Predict(Time to, const Eigen::Vector2d& v_w, bool yaw_from_gyro) {
  if (!initialized_ || to <= time_) return;
  const double dt = SecondsBetween(time_, to);
  // PAPER.md 4: the prediction step at (at least) every Ts with the hold's input. EKF-style
  // propagation of the shared motion since the last update: P = F P F^T + Q, in substeps
  // (prediction_substep_s) so that P does not depend on how the caller splits the time.
  const double substep = options_.prediction_substep_s();
  const int n = substep > 0 ? static_cast<int>(std::clamp(std::ceil(dt / substep), 1.0, 1e4)) : 1;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d f = motion_.StateJacobian(delta_, v_w, h);
    delta_covariance_ = f * delta_covariance_ * f.transpose() +
                        motion_.ProcessNoiseCovariance(delta_, v_w, h, yaw_from_gyro);
    delta_ = motion_.Predict(delta_, v_w, h);
  }
  travelled_ += std::abs(v_w.x()) * dt;
  odometer_ += std::abs(v_w.x()) * dt;
  turned_ += std::abs(v_w.y()) * dt;
  time_ = to;
}

void FastSlam::MarkMotionUnknown(Time since) {
  const double speed = options_.unknown_motion_speed_mps();
  const double yaw_rate = DegToRad(options_.unknown_motion_yaw_rate_deg_s());
  if (!initialized_ || (speed <= 0.0 && yaw_rate <= 0.0)) return;
  const double unknown = SecondsBetween(std::max(since, last_fused_time_), time_);
  if (!(unknown > unknown_s_)) return;
  // A bound, not a random walk: in t seconds the robot is within speed * t, so the sigma
  // (not the variance) grows linearly with the time unknown.
  const double grown = unknown * unknown - unknown_s_ * unknown_s_;
  delta_covariance_.diagonal() += Eigen::Vector3d(speed * speed * grown, speed * speed * grown,
                                                  yaw_rate * yaw_rate * grown);
  unknown_s_ = unknown;
}

double FastSlam::EndPointHeadingVariance(double segment_length) const {
  const double sigma_end = options_.line_sigma_end_m();
  if (!(sigma_end > 0.0)) return 0.0;
  // A segment shorter than min_line_length_m is left out anyway; the floor only keeps a
  // degenerate one finite.
  constexpr double kShortestLength = 0.1;
  const double length = std::max(kShortestLength, segment_length);
  return 2.0 * (sigma_end / length) * (sigma_end / length);
}

std::vector<LineMeasurement> FastSlam::MakeMeasurements(const LineScan& lines,
                                                        const LaserScan* scan) {
  const double sigma_rho = line_noise_.sigma_rho();
  const double sigma_theta = line_noise_.sigma_theta();
  const double var_rho = sigma_rho * sigma_rho;
  const double var_theta = sigma_theta * sigma_theta;
  std::vector<LineMeasurement> out;
  out.reserve(lines.lines.size());
  model_noise_.clear();
  const CurveChordOptions& chords = options_.curve_chords();
  const double view_cut_sigma = DegToRad(chords.view_cut_sigma_theta_deg());
  // Without the raw scan nothing tells where the view ends, so no chord is cut.
  const std::vector<double> chord_turns =
      view_cut_sigma > 0.0 && scan != nullptr
          ? ChordTurns(lines.lines, chords.max_gap_m(), DegToRad(chords.min_turn_deg()),
                       DegToRad(chords.max_turn_deg()))
          : std::vector<double>(lines.lines.size(), 0.0);
  for (size_t k = 0; k < lines.lines.size(); ++k) {
    const LineFeature& f = lines.lines[k];
    LineMeasurement noise_only;
    noise_only.line = CanonicalLine(f.rho, f.theta);
    noise_only.covariance << var_rho, 0.0, 0.0, var_theta;
    if (options_.line_noise_about_midpoint()) {
      // Offset dw and turn da about the segment's midpoint (fastslam_options.proto), moved
      // to the foot point: rho' = rho + dw + t da, theta' = theta + da, for the midpoint at
      // t along the line.
      const double t = AlongLine(noise_only.line, 0.5 * (f.first_point + f.last_point));
      noise_only.covariance << var_rho + t * t * var_theta, t * var_theta, t * var_theta, var_theta;
    }
    LineMeasurement in_laser = noise_only;
    in_laser.first_point = f.first_point;
    in_laser.last_point = f.last_point;
    const double length = in_laser.length();
    if (length < options_.min_line_length_m()) continue;
    in_laser.covariance = f.covariance + noise_only.covariance;
    in_laser.covariance(1, 1) += EndPointHeadingVariance(length);
    if (chord_turns[k] > 0.0 && EndsAtEdgeOfView(f, scan)) {
      // Heading only, about the foot point, and not model noise (line_noise_ leaves it out).
      in_laser.covariance(1, 1) += view_cut_sigma * view_cut_sigma;
    }
    if (!std::isfinite(in_laser.line.rho) || !std::isfinite(in_laser.line.theta) ||
        !in_laser.covariance.allFinite()) {
      continue;
    }
    out.push_back(TransformMeasurement(lines.robot_from_laser, in_laser));
    if (options_.line_noise_adaptation().enabled()) {  // only CollectInnovations reads it
      model_noise_.push_back(TransformMeasurement(lines.robot_from_laser, noise_only).covariance);
    }
  }
  return out;
}

void FastSlam::CollectInnovations(const LandmarkStore& map, const Eigen::Matrix3d& pose_covariance) {
  if (!collect_innovations_ || !options_.line_noise_adaptation().enabled()) return;
  const double separation = options_.line_noise_adaptation().min_separation_m();
  for (size_t i = 0; i < associations_.size(); ++i) {
    const LineAssociation& a = associations_[i];
    if (a.slot < 0) continue;
    const LineLandmark& l = map.at(static_cast<uint32_t>(a.slot));
    if (odometer_ - l.updated_at_m < separation) continue;
    const Eigen::Matrix2d other = a.landmark_and_noise - model_noise_[i] +
                                  a.pose_jacobian * pose_covariance * a.pose_jacobian.transpose();
    line_noise_.Add(a.innovation, other);
  }
}

void FastSlam::NoteLineInformation() {
  if (!collect_innovations_) return;
  line_information_.setZero();
  for (const LineAssociation& a : associations_) {
    if (a.slot < 0) continue;
    line_information_ +=
        a.pose_jacobian.transpose() * a.landmark_and_noise.inverse() * a.pose_jacobian;
  }
}

namespace {
// 1 / sqrt(information), or UpdateResult::kUnconstrained where it is (nearly) none.
double SigmaOfInformation(double information) {
  constexpr double kMinInformation = 1.0 / (UpdateResult::kUnconstrained * UpdateResult::kUnconstrained);
  return information > kMinInformation ? 1.0 / std::sqrt(information) : UpdateResult::kUnconstrained;
}
}  // namespace

Eigen::Matrix3d FastSlam::PriorCovariance(const Pose2D& pose_at_update) const {
  // delta_covariance_ is in the frame of the pose at the last update: rotate x, y.
  const double c = std::cos(pose_at_update.theta), s = std::sin(pose_at_update.theta);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(0, 0) = c;
  r(0, 1) = -s;
  r(1, 0) = s;
  r(1, 1) = c;
  Eigen::Matrix3d cov = r * delta_covariance_ * r.transpose();
  AddPriorFloors(&cov);
  return 0.5 * (cov + cov.transpose());
}

void FastSlam::AddPriorFloors(Eigen::Matrix3d* cov) const {
  const double sxy = options_.min_prior_sigma_xy_m();
  const double sth = DegToRad(options_.min_prior_sigma_theta_deg());
  (*cov)(0, 0) += sxy * sxy;
  (*cov)(1, 1) += sxy * sxy;
  (*cov)(2, 2) += sth * sth;
}

bool FastSlam::UsesLineProposal() const {
  return options_.filter() == FastSlamOptions::FASTSLAM2 ||
         (options_.filter() == FastSlamOptions::MCL && options_.mcl_line_proposal());
}

bool FastSlam::MatchBeamsToParticleMap(const LandmarkStore& map, Pose2D* prior,
                                       Eigen::Matrix3d* prior_cov, double* log_weight) {
  const MapMatchOptions& map_match = options_.map_match();
  if (!map_match.enabled() || !current_points_) return false;
  walls_.clear();
  // MCL's known map is trusted whatever its walls' hit counts (a map built elsewhere may
  // not carry them).
  const uint32_t min_hits = slam_ ? static_cast<uint32_t>(map_match.min_landmark_hits()) : 0;
  for (uint32_t slot : candidates_) {
    const LineLandmark& landmark = map.at(slot);
    if (landmark.alive && landmark.hits >= min_hits) walls_.push_back(MakeMapSegment(landmark));
  }
  const std::optional<BeamMapMatch> match =
      MatchBeamsToMap(*current_points_, walls_, *prior, *prior_cov, map_match);
  if (match && (map_match.max_prior_mahalanobis2() <= 0.0 ||
                match->prior_mahalanobis2 <= map_match.max_prior_mahalanobis2())) {
    // The beams' part of the importance weight: the motion prior's likelihood of the
    // pose the map pulls the particle to.
    *log_weight -= 0.5 * map_match.weight_gain() * match->prior_mahalanobis2;
    *prior = match->map_from_robot;
    *prior_cov = match->covariance;
    AddPriorFloors(prior_cov);
    ++stats_.map_matches;
    return true;
  }
  // A particle whose map the beams do not fit must not outweigh one they fit: it pays
  // the gate, or the 99 % quantile of chi-square with 3 degrees of freedom.
  constexpr double kChi2Dof3Quantile99 = 11.34;
  const double refusal = map_match.max_prior_mahalanobis2() > 0.0
                             ? map_match.max_prior_mahalanobis2()
                             : kChi2Dof3Quantile99;
  *log_weight -= 0.5 * map_match.weight_gain() * refusal;
  ++stats_.map_match_refusals;
  return false;
}

Pose2D FastSlam::DrawFromLineProposal(const std::vector<LineMeasurement>& measurements,
                                      const std::vector<double>& log_floors,
                                      const LandmarkStore& map, const Pose2D& prior,
                                      const Eigen::Matrix3d& prior_cov, bool map_matched,
                                      double* log_weight) {
  // Associate against the motion prior, or the beams-to-map match when there is one
  // (innovations widened by H_x Sigma H_x^T).
  AssociateLines(measurements, prior, prior_cov, map, candidates_, association_, &associations_);
  CollectInnovations(map, prior_cov);
  NoteLineInformation();
  // Proposal (PAPER.md 4, FastSLAM 2.0 with section 2's PoseEst): the line model is
  // linear in the pose, z = z(prior) + H_x (x - prior), so fusing the lines with the
  // motion prior in information form is exact for the given association:
  //   Sigma_p^-1 = Sigma^-1 + sum H_x^T D_i^-1 H_x,  mu_p = prior + Sigma_p sum H_x^T D_i^-1 nu_i
  // with D_i = H_m P H_m^T + R. Parallel walls only (a corridor) leave the information
  // along the corridor to the prior: the proposal widens there instead of collapsing.
  const Eigen::Matrix3d prior_info = prior_cov.inverse();
  Eigen::Matrix3d info = prior_info;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double quad = 0.0, log_det_d = 0.0;
  int matched = 0;
  for (size_t i = 0; i < measurements.size(); ++i) {
    const LineAssociation& a = associations_[i];
    if (a.slot < 0) {
      *log_weight += log_floors[i];
      continue;
    }
    ++matched;
    // A match far out in a wide gate counts about as if at robust_line_chi2 (the proto says).
    const double robust = options_.robust_line_chi2();
    const Eigen::Matrix2d d =
        robust > 0.0 && a.mahalanobis2 > robust
            ? Eigen::Matrix2d(a.landmark_and_noise * (a.mahalanobis2 / robust))
            : a.landmark_and_noise;
    const Eigen::Matrix2d d_inv = d.inverse();
    info += a.pose_jacobian.transpose() * d_inv * a.pose_jacobian;
    b += a.pose_jacobian.transpose() * d_inv * a.innovation;
    quad += a.innovation.dot(d_inv * a.innovation);
    log_det_d += std::log(d.determinant());
  }
  // z(x) = z(prior) + H_x dx, so the fused correction is dx = Sigma_p H_x^T D^-1 nu.
  const Eigen::Matrix3d proposal_cov_raw = info.inverse();
  const Eigen::Matrix3d proposal_cov = 0.5 * (proposal_cov_raw + proposal_cov_raw.transpose());
  const Eigen::Vector3d shift = proposal_cov * b;
  Pose2D proposal_mean = AddToPose(prior, shift);
  Eigen::Matrix3d sample_cov = proposal_cov;
  // The beams already carry the walls the lines come from: the lines only weigh.
  const bool beams_only = map_matched && !options_.map_match().fuse_lines();
  if (beams_only) {
    proposal_mean = prior;
    sample_cov = prior_cov;
  }
  if (options_.proposal() == FastSlamOptions::POSE_FROM_LINES && matched > 0 && !beams_only) {
    pairs_.clear();
    for (size_t i = 0; i < measurements.size(); ++i) {
      if (associations_[i].slot < 0) continue;
      pairs_.push_back(
          {measurements[i].line, map.at(static_cast<uint32_t>(associations_[i].slot)).line});
    }
    const PosePrior motion_prior{prior, prior_cov};
    pose_options_.sigma_rho = line_noise_.sigma_rho();
    pose_options_.sigma_theta = line_noise_.sigma_theta();
    const std::optional<PoseFromLines> fused =
        EstimatePoseFromLines(pairs_.data(), pairs_.size(), &motion_prior, pose_options_);
    if (fused && fused->covariance.allFinite()) {
      proposal_mean = fused->map_from_robot;
      sample_cov = 0.5 * (fused->covariance + fused->covariance.transpose());
    }
  }
  const Pose2D pose = AddToPose(proposal_mean, SampleGaussian(sample_cov, rng_));
  if (matched > 0) {
    // Importance weight: the marginal likelihood of the matched lines under the motion
    // prior, N(nu; 0, D + H_x Sigma H_x^T) for the stacked lines, by Woodbury and the
    // determinant lemma: nu^T S^-1 nu = sum nu_i^T D_i^-1 nu_i - b^T Sigma_p b,
    // log det S = sum log det D_i + log det Sigma - log det Sigma_p.
    const double mahalanobis = quad - b.dot(shift);
    const double log_det_s =
        log_det_d + std::log(prior_cov.determinant()) - std::log(proposal_cov.determinant());
    *log_weight += -0.5 * mahalanobis - 0.5 * log_det_s - matched * std::log(2.0 * kPi);
  }
  return pose;
}

Pose2D FastSlam::DrawFromMotion(const std::vector<LineMeasurement>& measurements,
                                const std::vector<double>& log_floors, const LandmarkStore& map,
                                double query_radius, const Pose2D& pose_at_update,
                                double* log_weight) {
  Eigen::Matrix3d cov = delta_covariance_;
  AddPriorFloors(&cov);
  const Pose2D pose = pose_at_update * AddToPose(delta_, SampleGaussian(cov, rng_));
  map.Query(pose.translation(), pose.translation(), query_radius, &candidates_);
  AssociateLines(measurements, pose, Eigen::Matrix3d::Zero(), map, candidates_, association_,
                 &associations_);
  CollectInnovations(map, Eigen::Matrix3d::Zero());
  NoteLineInformation();
  for (size_t i = 0; i < measurements.size(); ++i) {
    const LineAssociation& a = associations_[i];
    *log_weight += a.slot < 0 ? log_floors[i] : std::max(a.log_likelihood, log_floors[i]);
  }
  return pose;
}

void FastSlam::UpdateParticleMap(const std::vector<LineMeasurement>& measurements,
                                 const LineScan& lines, const LaserScan* scan, const Pose2D& pose,
                                 Particle* particle, ParticleOutcome* outcome) {
  // Copy on write: this particle's own store from here on (shares chunks and grid index).
  if (particle->map.use_count() > 1) {
    particle->map = std::make_shared<LandmarkStore>(*particle->map);
  }
  // The only owner, and the store was made non-const (make_shared<LandmarkStore>): the
  // const_cast is safe.
  LandmarkStore& own_map = const_cast<LandmarkStore&>(*particle->map);
  // EKF updates of the matched landmarks from the drawn pose.
  for (size_t i = 0; i < measurements.size(); ++i) {
    const LineAssociation& a = associations_[i];
    if (a.slot < 0) continue;
    const uint32_t slot = static_cast<uint32_t>(a.slot);
    LineLandmark* landmark = own_map.Mutable(slot);
    UpdateLandmark(measurements[i], pose, landmark);
    landmark->updated_at_m = odometer_;
    ++landmark->hits;
    landmark->existence_log_odds =
        std::min(options_.max_log_odds(), landmark->existence_log_odds + options_.hit_log_odds());
    own_map.Reindex(slot);
  }
  // Misses: landmarks that should have been seen and were not (PAPER.md 4: "unstable
  // features (seen too rarely while in view) are removed").
  const LaserView view(pose * lines.robot_from_laser, scan);
  const ViewLimits limits{options_.view_range_m(), options_.min_visible_length_m(),
                          options_.occlusion_margin_m()};
  for (uint32_t slot : candidates_) {
    bool was_matched = false;
    for (const LineAssociation& a : associations_) was_matched |= a.slot == slot;
    if (was_matched) continue;
    const LineLandmark& landmark = own_map.at(slot);
    if (!InView(landmark, view, limits)) continue;
    // Negative information: a wall this particle's map puts in view that no line matched
    // speaks against the particle's pose, in proportion to how sure the map is of it; the
    // more so for a wall it comes back to (revisit_miss_after_m).
    const double revisit = options_.revisit_miss_after_m();
    const bool revisited = revisit > 0.0 && odometer_ - landmark.updated_at_m >= revisit;
    (revisited ? outcome->revisit_log_weight : outcome->log_weight) +=
        options_.missed_landmark_log_weight() * Sigmoid(landmark.existence_log_odds);
    LineLandmark* mutable_landmark = own_map.Mutable(slot);
    ++mutable_landmark->misses;
    mutable_landmark->existence_log_odds -= options_.miss_log_odds();
    if (mutable_landmark->existence_log_odds < options_.remove_log_odds()) {
      own_map.Remove(slot);
      ++outcome->removed;
    }
  }
  // New landmarks by the inverse measurement model.
  for (size_t i = 0; i < measurements.size(); ++i) {
    const LineAssociation& a = associations_[i];
    if (a.slot >= 0) continue;
    if (measurements[i].length() < options_.min_new_landmark_length_m()) continue;
    if (a.nearest_mahalanobis2 < options_.new_landmark_exclusion_chi2()) continue;
    LineLandmark added = InitializeLandmark(measurements[i], pose, particle->next_landmark_id++);
    added.updated_at_m = odometer_;
    own_map.Add(std::move(added));
    ++outcome->added;
  }
}

FastSlam::ParticleOutcome FastSlam::UpdateParticle(const std::vector<LineMeasurement>& measurements,
                                                   const std::vector<double>& log_floors,
                                                   const LineScan& lines, const LaserScan* scan,
                                                   double query_radius,
                                                   const SharedOffsets& offsets,
                                                   Particle* particle) {
  ParticleOutcome outcome;
  const LandmarkStore& map = *particle->map;
  double log_weight = 0.0;
  Pose2D pose;
  if (UsesLineProposal()) {
    // FastSLAM 2.0 (and MCL with mcl_line_proposal): the pose drawn from the lines fused
    // with the motion prior, the prior pulled to the map by the beams first if asked.
    Pose2D prior = particle->pose * delta_;
    Eigen::Matrix3d prior_cov = PriorCovariance(particle->pose);
    map.Query(prior.translation(), prior.translation(), query_radius, &candidates_);
    const bool map_matched = MatchBeamsToParticleMap(map, &prior, &prior_cov, &log_weight);
    pose = DrawFromLineProposal(measurements, log_floors, map, prior, prior_cov, map_matched,
                                &log_weight);
  } else {
    // FastSLAM 1.0 / MCL: the pose drawn from the motion model alone.
    pose = DrawFromMotion(measurements, log_floors, map, query_radius, particle->pose, &log_weight);
  }
  outcome.log_weight = log_weight;
  for (const LineAssociation& a : associations_) outcome.matched += a.slot >= 0 ? 1 : 0;
  if (slam_) UpdateParticleMap(measurements, lines, scan, pose, particle, &outcome);
  particle->pose = pose;
  particle->node = std::make_shared<PathNode>(lines.stamp, pose, particle->node, offsets);
  return outcome;
}

UpdateResult FastSlam::Update(const LineScan& lines, const LaserScan* scan) {
  UpdateResult result;
  if (!initialized_) return result;
  const std::vector<LineMeasurement> measurements = MakeMeasurements(lines, scan);
  result.lines_used = static_cast<int>(measurements.size());
  result.line_sigma_rho = line_noise_.sigma_rho();
  result.line_sigma_theta = line_noise_.sigma_theta();
  const bool moved = travelled_ >= options_.min_update_translation_m() ||
                     turned_ >= DegToRad(options_.min_update_rotation_deg()) ||
                     unknown_s_ > 0.0;
  if (!first_update_ && !moved) {
    pending_.push_back({lines.stamp, delta_});
    result.landmarks = BestLandmarkCount();
    return result;
  }
  first_update_ = false;
  result.fused = true;
  ++stats_.updates;
  if (unknown_s_ > 0.0) ++stats_.unknown_motion_updates;
  // Initialize left no reference scan, so the first fused scan only becomes one.
  current_points_.reset();
  if (scan && (options_.scan_match().enabled() || options_.map_match().enabled() ||
               options_.loop_closure().enabled())) {
    current_points_ = MakeScanPoints(*scan, options_.scan_match());
  }
  if (options_.scan_match().enabled()) {
    // The prior of the match is the motion with the floors PriorCovariance adds, so that
    // it is positive definite even for a robot that stood still.
    Eigen::Matrix3d prior = delta_covariance_;
    AddPriorFloors(&prior);
    result.scan_matched = scan_match_.Refine(current_points_, prior, last_fused_time_, time_,
                                             &delta_, &delta_covariance_, &pending_);
  }
  last_fused_time_ = time_;
  if (options_.loop_closure().enabled()) KeepLoopKeyframe(lines.stamp);

  // Per-line likelihood floor: the density at the floor's Mahalanobis distance for an
  // innovation covariance of twice the line's noise (a landmark about as uncertain as
  // the line itself).
  std::vector<double> log_floors(measurements.size());
  double query_radius = options_.view_range_m();
  for (size_t i = 0; i < measurements.size(); ++i) {
    const Eigen::Matrix2d s = 2.0 * measurements[i].covariance;
    log_floors[i] = -0.5 * options_.likelihood_floor_chi2() - std::log(2.0 * kPi) -
                    0.5 * std::log(s.determinant());
    query_radius = std::max(
        {query_radius, measurements[i].first_point.norm(), measurements[i].last_point.norm()});
  }
  query_radius += options_.overlap_margin_m();

  const SharedOffsets offsets =
      pending_.empty() ? nullptr : std::make_shared<const std::vector<StampedOffset>>(pending_);
  pending_.clear();
  const int previous_best = best_;
  line_information_.setZero();
  outcomes_.resize(particles_.size());
  for (size_t k = 0; k < particles_.size(); ++k) {
    collect_innovations_ = static_cast<int>(k) == previous_best;
    outcomes_[k] = UpdateParticle(measurements, log_floors, lines, scan, query_radius, offsets,
                                  &particles_[k]);
  }
  collect_innovations_ = false;
  line_noise_.EndScan();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> xy(line_information_.topLeftCorner<2, 2>());
  result.line_constraint_xy = SigmaOfInformation(xy.eigenvalues()(0));
  result.line_constraint_theta = SigmaOfInformation(line_information_(2, 2));
  const ParticleOutcome& best_outcome = outcomes_[static_cast<size_t>(previous_best)];
  result.matched = best_outcome.matched;
  result.new_landmarks = best_outcome.added;
  result.removed_landmarks = best_outcome.removed;
  for (size_t k = 0; k < particles_.size(); ++k) {
    particles_[k].log_weight += options_.weight_exponent() * outcomes_[k].log_weight +
                                options_.revisit_miss_exponent() * outcomes_[k].revisit_log_weight;
  }
  delta_ = Pose2D();
  delta_covariance_.setZero();
  travelled_ = turned_ = unknown_s_ = 0.0;

  std::vector<double> log_weights(particles_.size());
  for (size_t k = 0; k < particles_.size(); ++k) log_weights[k] = particles_[k].log_weight;
  const std::vector<double> weights = NormalizeLogWeights(log_weights);
  best_ = static_cast<int>(std::max_element(weights.begin(), weights.end()) - weights.begin());
  result.n_eff = EffectiveSampleSize(weights);
  // Keep the log weights bounded (only their differences matter).
  const double max_log = *std::max_element(log_weights.begin(), log_weights.end());
  for (Particle& p : particles_) {
    p.log_weight = std::isfinite(max_log) ? p.log_weight - max_log : 0.0;
  }
  if (result.n_eff < options_.resample_neff_ratio() * particles_.size()) {
    Resample(weights);
    result.resampled = true;
  }
  result.landmarks = BestLandmarkCount();
  result.line_sigma_rho = line_noise_.sigma_rho();
  result.line_sigma_theta = line_noise_.sigma_theta();
  return result;
}

void FastSlam::Resample(const std::vector<double>& weights) {
  const std::vector<int> parents = LowVarianceResample(weights, rng_);
  std::vector<Particle> next;
  next.reserve(particles_.size());
  int new_best = -1;
  for (size_t k = 0; k < parents.size(); ++k) {
    next.push_back(particles_[parents[k]]);  // copies pointers: maps and paths are shared
    next.back().log_weight = 0.0;
    if (new_best < 0 && parents[k] == best_) new_best = static_cast<int>(k);
  }
  particles_ = std::move(next);
  best_ = std::max(new_best, 0);
  ++stats_.resamples;
}

PoseEstimate FastSlam::Estimate() const {
  PoseEstimate estimate;
  estimate.stamp = time_;
  estimate.n_particles = static_cast<uint32_t>(particles_.size());
  if (particles_.empty()) return estimate;
  std::vector<double> log_weights(particles_.size());
  for (size_t k = 0; k < particles_.size(); ++k) log_weights[k] = particles_[k].log_weight;
  const std::vector<double> weights = NormalizeLogWeights(log_weights);
  std::vector<Pose2D> poses(particles_.size());
  WeightedPoseMean weighted_mean;
  for (size_t k = 0; k < particles_.size(); ++k) {
    poses[k] = particles_[k].pose * delta_;
    weighted_mean.Add(poses[k], weights[k]);
  }
  const Pose2D mean = weighted_mean.Mean();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < particles_.size(); ++k) {
    const Eigen::Vector3d d(poses[k].x - mean.x, poses[k].y - mean.y,
                            AngleDifference(poses[k].theta, mean.theta));
    cov += weights[k] * d * d.transpose();
  }
  estimate.map_from_robot = mean;
  // The shared motion since the last update adds its own spread (rotated into the map
  // frame with the best particle's heading, close enough for a covariance).
  const double ch = std::cos(particles_[best_].pose.theta);
  const double sh = std::sin(particles_[best_].pose.theta);
  Eigen::Matrix3d r;
  r << ch, -sh, 0, sh, ch, 0, 0, 0, 1;
  cov += r * delta_covariance_ * r.transpose();
  estimate.covariance = cov;
  estimate.n_eff = EffectiveSampleSize(weights);
  estimate.n_landmarks = BestLandmarkCount();
  estimate.kind = delta_.x == 0.0 && delta_.y == 0.0 && delta_.theta == 0.0 ? PoseKind::kUpdated
                                                                            : PoseKind::kPredicted;
  estimate.status = EstimatorStatus::kOk;
  return estimate;
}

double FastSlam::SecondsSincePathsMet() const {
  std::vector<const PathNode*> leaves;
  leaves.reserve(particles_.size());
  for (const Particle& p : particles_) leaves.push_back(p.node.get());
  const PathNode* met = CommonAncestor(std::move(leaves));
  if (met == nullptr && !particles_.empty()) {
    // Started apart (an initial spread: a root each), the paths never met: since the start.
    met = particles_.front().node.get();
    while (met != nullptr && met->parent()) met = met->parent().get();
  }
  return met ? SecondsBetween(met->stamp(), time_) : 0.0;
}

std::vector<PathPose> FastSlam::BestPath() const {
  if (particles_.empty()) return {};
  std::vector<PathPose> path = ExtractPath(particles_[best_].node, pending_);
  return path;
}

std::vector<PathPose> FastSlam::MeanPath() const {
  std::vector<PathNodePtr> leaves;
  std::vector<double> log_weights;
  leaves.reserve(particles_.size());
  log_weights.reserve(particles_.size());
  for (const Particle& p : particles_) {
    leaves.push_back(p.node);
    log_weights.push_back(p.log_weight);
  }
  return slam::MeanPath(leaves, NormalizeLogWeights(log_weights), pending_);
}

std::vector<PathPose> FastSlam::EstimatedPath(LoopClosureStats* loop_stats) const {
  std::vector<PathPose> path =
      options_.path_estimate() == FastSlamOptions::WEIGHTED_MEAN ? MeanPath() : BestPath();
  if (!options_.loop_closure().enabled()) return path;
  return CloseLoops(path, loop_keyframes_, options_.loop_closure(), options_.scan_match(),
                    loop_stats);
}

void FastSlam::KeepLoopKeyframe(Time stamp) {
  since_loop_keyframe_covariance_ = ComposedCovariance(
      since_loop_keyframe_, since_loop_keyframe_covariance_, delta_, delta_covariance_);
  since_loop_keyframe_ = since_loop_keyframe_ * delta_;
  if (!current_points_) return;
  const LoopClosureOptions& o = options_.loop_closure();
  if (!loop_keyframes_.empty() &&
      since_loop_keyframe_.translation().norm() < o.keyframe_spacing_m() &&
      std::abs(since_loop_keyframe_.theta) < DegToRad(o.keyframe_spacing_deg())) {
    return;
  }
  loop_keyframes_.push_back({stamp, *current_points_, since_loop_keyframe_covariance_});
  since_loop_keyframe_ = Pose2D();
  since_loop_keyframe_covariance_.setZero();
}

uint32_t FastSlam::BestLandmarkCount() const {
  return particles_.empty() ? 0 : particles_[best_].map->num_alive();
}

LineMap FastSlam::BestMap() const {
  LineMap map;
  map.stamp = time_;
  map.version = stats_.updates;
  if (particles_.empty()) return map;
  for (const LineLandmark& l : particles_[best_].map->AliveLandmarks()) {
    MapLandmark m;
    m.id = l.id;
    m.line = l.line;
    m.covariance = l.covariance;
    m.first_point = l.first_point;
    m.last_point = l.last_point;
    m.hits = l.hits;
    m.misses = l.misses;
    m.existence = Sigmoid(l.existence_log_odds);
    map.landmarks.push_back(m);
  }
  return map;
}

}  // namespace mrslam::slam
