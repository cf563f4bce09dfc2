#ifndef MRSLAM_COMMON_DDS_CONVERSIONS_H_
#define MRSLAM_COMMON_DDS_CONVERSIONS_H_

// Conversions between the IDL C types and the core structs, at the services' edge.
//
// Outgoing (ToIdl): the IDL sample borrows memory: sequences point into the core struct
// (ranges) or into a `storage` vector the caller keeps. The sample is valid until either
// changes; dds_write serialises synchronously, so convert, write, and let both go.
// Incoming (FromIdl): copies into the core struct after validating the sample; a bad
// sample (NaN where a number is needed, lengths that do not fit) returns an error Status
// naming the problem and leaves `out` unspecified. A NaN range is not an error: it is a
// no-return, filtered by the line extractor.

#include <string>
#include <vector>

#include "common/dds/idl_traits.h"
#include "common/health/health_report.h"
#include "common/map/line_map.h"
#include "common/sensor/pose_estimate.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"

namespace mrslam::dds {

// Upper bounds for incoming sequences: anything longer is a corrupt or hostile sample.
constexpr uint32_t kMaxBeams = 8192;
constexpr uint32_t kMaxLinesPerScan = 1024;
constexpr uint32_t kMaxLandmarks = 1 << 20;

void ToIdl(const ClockTick& in, const std::string& robot_id, mrslam_Clock* out);
Status FromIdl(const mrslam_Clock& in, ClockTick* out);

void ToIdl(const OdometrySample& in, const std::string& robot_id, mrslam_WheelOdometry* out);
Status FromIdl(const mrslam_WheelOdometry& in, OdometrySample* out);

void ToIdl(const YawRateSample& in, const std::string& robot_id, mrslam_YawRate* out);
Status FromIdl(const mrslam_YawRate& in, YawRateSample* out);

// out->ranges points into in.ranges.
void ToIdl(const LaserScan& in, const std::string& robot_id, mrslam_LaserScan* out);
Status FromIdl(const mrslam_LaserScan& in, LaserScan* out);

void ToIdl(const LineScan& in, const std::string& robot_id,
           std::vector<mrslam_LineSegment>* storage, mrslam_LineScan* out);
Status FromIdl(const mrslam_LineScan& in, LineScan* out);

void ToIdl(const PoseEstimate& in, const std::string& robot_id, mrslam_PoseEstimate* out);
Status FromIdl(const mrslam_PoseEstimate& in, PoseEstimate* out);

void ToIdl(const LineMap& in, const std::string& robot_id, std::vector<mrslam_Landmark>* storage,
           mrslam_LineMap* out);
Status FromIdl(const mrslam_LineMap& in, LineMap* out);

struct HealthStorage {
  std::vector<mrslam_InputHealth> inputs;
  std::vector<mrslam_Metric> metrics;
};
void ToIdl(const HealthReport& in, const std::string& robot_id, HealthStorage* storage,
           mrslam_Health* out);
Status FromIdl(const mrslam_Health& in, HealthReport* out);

// The robot id of any topic sample.
template <typename T>
std::string RobotIdOf(const T& sample) {
  return std::string(sample.robot_id, strnlen(sample.robot_id, sizeof(sample.robot_id)));
}

}  // namespace mrslam::dds

#endif  // MRSLAM_COMMON_DDS_CONVERSIONS_H_
