#ifndef MRSLAM_COMMON_SIM_GENERATED_WORLD_H_
#define MRSLAM_COMMON_SIM_GENERATED_WORLD_H_

// Scenarios drawn from a seed, for the evaluation suite (deploy/eval-suite.sh): worlds the
// filter was never tuned on, with what real buildings have and a line map finds hard.
//
// Each world is a ring of corridors (a rectangle of 24-60 m by 14-30 m, 2.2-3.4 m wide) that
// the wheelchair drives round once, back to where it started. Its four sides get one
// feature each, in an order drawn from the seed:
//   - curved: a round atrium the corridor runs through (curved walls, round pillars,
//     people in it) or a side that is one arc (concentric curved walls);
//   - line-poor: the longest straight side, either featureless (two parallel walls and
//     nothing else: degenerate along the corridor) or with one wall of glass, which
//     returns the beam only near normal incidence;
//   - missing walls: long gaps in one or both walls, open to the space behind;
//   - doors: a door every 4-9 m, open (the leaf at 90 deg) or closed.
// Clutter (people-sized blobs, furniture against the walls) is strewn along all of it.
// The sensors follow the seed too: seed % 3 picks the odometry's noise (low, the
// simulator's defaults, high: wheel slip, wheel radius and wheelbase errors, gyro bias and
// its drift), (seed / 3) % 2 the laser (361 beams at 0.5 deg, or 180 at 1 deg).
//
// Pure: the same seed gives the same scenario on every machine (its own uniform draws from
// std::mt19937_64, not the standard library's distributions, whose algorithms may differ).

#include <cstdint>

#include "common/sim/scenario.pb.h"

namespace mrslam::sim {

// The scenario of `seed`; its description says what was drawn. The run's own randomness
// (sensor noise) comes from the seed given to Simulate, which may differ.
ScenarioProto GenerateScenario(uint64_t seed);

}  // namespace mrslam::sim

#endif  // MRSLAM_COMMON_SIM_GENERATED_WORLD_H_
