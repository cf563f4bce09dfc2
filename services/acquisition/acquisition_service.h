#ifndef MRSLAM_SERVICES_ACQUISITION_ACQUISITION_SERVICE_H_
#define MRSLAM_SERVICES_ACQUISITION_ACQUISITION_SERVICE_H_

#include <condition_variable>
#include <mutex>
#include <optional>

#include "common/dds/participant.h"
#include "common/dds/typed_entities.h"
#include "common/io/sensor_log.h"
#include "services/acquisition/acquisition_options.pb.h"
#include "services/common/health_publisher.h"

namespace mrslam {

// Loads its source whole (a simulated run, a CARMEN log or a recording) and publishes
// every sample at the wall time its stamp calls for, in stamp order, with mrslam/clock
// ticks in between; then lingers and returns. A topic the source does not have (no gyro
// in a CARMEN log) gets no writer: its absence is reported once, not as an error.
class AcquisitionService {
 public:
  // Throws std::runtime_error when the source cannot be read.
  AcquisitionService(const AcquisitionOptions& options, const dds::Participant& participant);

  void Run();
  void Stop();

  const SensorLog& log() const { return log_; }
  uint64_t published() const { return published_; }

 private:
  bool WaitUntil(std::chrono::steady_clock::time_point t);  // false when stopped
  void WaitForReaders();
  void PublishEvent(const SensorEvent& event);
  void PublishClock(Time stamp);
  void PublishHealth(ServiceState state, const std::string& message, bool force);

  AcquisitionOptions options_;
  std::string robot_id_;
  SensorLog log_;
  dds::Topic<mrslam_WheelOdometry> odometry_topic_;
  dds::Topic<mrslam_YawRate> gyro_topic_;
  dds::Topic<mrslam_LaserScan> scan_topic_;
  dds::Topic<mrslam_Clock> clock_topic_;
  dds::Writer<mrslam_WheelOdometry> odometry_writer_;
  std::optional<dds::Writer<mrslam_YawRate>> gyro_writer_;
  dds::Writer<mrslam_LaserScan> scan_writer_;
  dds::Writer<mrslam_Clock> clock_writer_;
  HealthPublisher health_;

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  uint64_t published_ = 0;
  uint64_t write_failures_ = 0;
  uint64_t clock_seq_ = 0;
  Time data_time_;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_ACQUISITION_ACQUISITION_SERVICE_H_
