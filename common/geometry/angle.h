#ifndef MRSLAM_COMMON_GEOMETRY_ANGLE_H_
#define MRSLAM_COMMON_GEOMETRY_ANGLE_H_

#include <cmath>

namespace mrslam {

constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to (-pi, pi]. Every angle is wrapped before it is compared or averaged.
inline double WrapAngle(double a) {
  // Most angles are within a turn of (-pi, pi], and std::remainder is slow (it was a fifth
  // of a FastSLAM run). There one subtraction of 2 pi gives what std::remainder gives: it
  // is exact (Sterbenz), as std::remainder's result is.
  if (a > kPi && a < 3.0 * kPi) {
    a -= 2.0 * kPi;
  } else if (a <= -kPi && a > -3.0 * kPi) {
    a += 2.0 * kPi;
  }
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// Signed smallest difference a - b, in (-pi, pi].
inline double AngleDifference(double a, double b) { return WrapAngle(a - b); }

inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace mrslam

#endif  // MRSLAM_COMMON_GEOMETRY_ANGLE_H_
