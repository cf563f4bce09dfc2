#ifndef MRSLAM_COMMON_LINES_LINE_BOW_H_
#define MRSLAM_COMMON_LINES_LINE_BOW_H_

// How far the beams under a line bow away from it: the sagitta of the parabola fitted by
// least squares to their distances from the line, along the segment. A straight wall gives
// the range noise's share (a millimetre or two); a stretch of curved wall, or two facets of
// a polygonal arc merged into one line, gives centimetres. Such a line turns with the
// robot's view of the curve, so held to a landmark it makes a filter turn less than the
// robot did (docs/results/eval-suite.md, "Where it fails"). Pure: no state, no I/O.

#include "common/sensor/sensor_data.h"

namespace mrslam {

// |bow| in m for `line` of `scan` (both in the laser frame): the beams whose end points lie
// between the segment's ends and within `max_distance_m` of its line are fitted with
// d(s) = a + b s + c s^2, s from -1/2 to 1/2 along the segment, and the bow is |c| / 4 (the
// middle's offset from the chord between the ends). NaN with fewer than 5 such beams.
double LineBow(const LaserScan& scan, const LineFeature& line, double max_distance_m);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_LINES_LINE_BOW_H_
