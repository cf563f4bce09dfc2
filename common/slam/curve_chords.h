#ifndef MRSLAM_COMMON_SLAM_CURVE_CHORDS_H_
#define MRSLAM_COMMON_SLAM_CURVE_CHORDS_H_

// Lines that are chords of a curved wall (an arc, a round atrium), and which of them the
// edge of the laser's view cuts (FastSlamOptions.curve_chords, issue #18). Split and merge
// cuts a curve into chords that meet end to end at a few degrees; walls of a building meet
// at corners far steeper. Where the view ends is where the robot is, so a chord the view
// cuts is the part of the curve in view: as the robot follows the curve it turns with the
// robot, and matched to the landmark it made earlier it holds the heading back.

#include <vector>

#include "common/sensor/sensor_data.h"

namespace mrslam::slam {

// How far each line turns from a neighbour it meets end to end: for line k, the largest
// turn (rad, in [0, pi/2]) between its direction and that of a line with an end point
// within `max_gap` (m) of one of its own, counting only turns in [min_turn, max_turn]; 0
// where there is none. The band leaves out corners, and the multiple fit's exactly
// parallel pieces of one wall. Every extracted line counts as a neighbour, short ones too
// (a tight curve is cut into short chords): clutter meeting a wall's end at a few degrees
// makes that wall a chord as well.
std::vector<double> ChordTurns(const std::vector<LineFeature>& lines, double max_gap,
                               double min_turn, double max_turn);

// Whether an end of `line` (laser frame) lies within kViewEdgeBeams beams of the first or
// last beam of `scan`; false without a scan or bearings, and for a laser that sees all
// round (its first and last beams are neighbours). The beam at the edge may miss the wall
// and a neighbour catch it, hence more than one.
constexpr double kViewEdgeBeams = 2.5;
bool EndsAtEdgeOfView(const LineFeature& line, const LaserScan* scan);

}  // namespace mrslam::slam

#endif  // MRSLAM_COMMON_SLAM_CURVE_CHORDS_H_
