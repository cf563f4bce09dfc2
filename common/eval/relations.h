#ifndef MRSLAM_COMMON_EVAL_RELATIONS_H_
#define MRSLAM_COMMON_EVAL_RELATIONS_H_

// The relations files of the Freiburg SLAM benchmark (Kümmerle et al. 2009; see
// ../shared/datasets/README.md): rows `timestamp1 timestamp2 x y z roll pitch yaw`, the
// true motion from the pose at timestamp1 to the pose at timestamp2 in the frame of the
// first pose (m, rad). z, roll and pitch must be 0 (planar logs).

#include <istream>
#include <string>
#include <vector>

#include "common/geometry/pose2d.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam::eval {

struct Relation {
  Time from_stamp;
  Time to_stamp;
  Pose2D from_T_to;  // true motion, frame of the first pose
};

// Parses a whole relations text; a bad row is an error naming `source_name:line`.
// '#' lines and blank lines are skipped.
Status ParseRelations(std::istream& in, const std::string& source_name,
                      std::vector<Relation>* relations);
Status ReadRelationsFile(const std::string& path, std::vector<Relation>* relations);

}  // namespace mrslam::eval

#endif  // MRSLAM_COMMON_EVAL_RELATIONS_H_
