#ifndef MRSLAM_COMMON_EVAL_RELATIONS_METRIC_H_
#define MRSLAM_COMMON_EVAL_RELATIONS_METRIC_H_

// The relations metric of Kümmerle et al. 2009 ("On measuring the accuracy of SLAM
// algorithms"): for every true relation delta* between stamps t1 and t2, the estimated
// relation delta = x(t1)^-1 x(t2) is compared by the error e = delta^-1 delta*; the
// translational error is |t(e)| (m), the rotational error |angle(e)| (deg). Reported as
// mean and standard deviation (population) of the absolute and of the squared errors.

#include <vector>

#include "common/eval/relations.h"
#include "common/eval/trajectory.h"
#include "common/time/time.h"

namespace mrslam::eval {

struct ErrorStatistics {
  double mean = 0.0;
  double std_dev = 0.0;
};

struct RelationsMetricOptions {
  // A relation stamp without an exact (ns) trajectory row is interpolated between the two
  // rows around it when those are at most this far apart; otherwise the relation is missed.
  Duration max_interpolation_gap = Duration::Milliseconds(500);
};

struct RelationsMetricResult {
  int used = 0;          // relations evaluated
  int missed = 0;        // relations with a stamp the trajectory does not cover
  int exact_stamps = 0;  // relation stamps found exactly among the trajectory's rows
  int interpolated_stamps = 0;
  ErrorStatistics translation;          // m
  ErrorStatistics translation_squared;  // m^2
  ErrorStatistics rotation;             // deg
  ErrorStatistics rotation_squared;     // deg^2
};

// The per-relation error of one estimated relation against the true one.
Pose2D RelationError(const Pose2D& estimated_from_T_to, const Pose2D& true_from_T_to);

// Mean and population standard deviation; zeros for an empty set.
ErrorStatistics ComputeStatistics(const std::vector<double>& values);

RelationsMetricResult EvaluateRelations(const Trajectory& trajectory,
                                        const std::vector<Relation>& relations,
                                        const RelationsMetricOptions& options = {});

}  // namespace mrslam::eval

#endif  // MRSLAM_COMMON_EVAL_RELATIONS_METRIC_H_
