#ifndef MRSLAM_TESTS_SUPPORT_WALL_SEGMENTS_H_
#define MRSLAM_TESTS_SUPPORT_WALL_SEGMENTS_H_

// The walls of a wall world (wall_world.h) as the beams-to-map matcher's segments. Tests
// that use it link mrslam::slam.

#include <vector>

#include "common/slam/beam_map_matcher.h"
#include "tests/support/wall_world.h"

namespace mrslam::testing {

inline std::vector<slam::MapSegment> MapSegmentsOf(const std::vector<Wall>& walls) {
  std::vector<slam::MapSegment> out;
  for (const MapLandmark& m : MapOf(walls).landmarks) {
    slam::LineLandmark landmark;
    landmark.line = m.line;
    landmark.first_point = m.first_point;
    landmark.last_point = m.last_point;
    out.push_back(slam::MakeMapSegment(landmark));
  }
  return out;
}

}  // namespace mrslam::testing

#endif  // MRSLAM_TESTS_SUPPORT_WALL_SEGMENTS_H_
