#include "services/web/web_service.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "common/dds/conversions.h"

namespace mrslam {
namespace {

dds::QosProfile BestEffort(const dds::TopicSpec& spec) {
  dds::QosProfile qos = spec.qos;
  qos.reliability = dds::Reliability::kBestEffort;
  return qos;
}

WebViewLimits LimitsFrom(const WebOptions& options) {
  WebViewLimits limits;
  limits.health_deadline = Duration::Seconds(options.health_deadline_s());
  limits.max_trajectory_points = static_cast<size_t>(options.max_trajectory_points());
  limits.trajectory_step_m = options.trajectory_step_m();
  return limits;
}

}  // namespace

WebService::WebService(const WebOptions& options, const dds::Participant& participant)
    : options_(options),
      map_topic_(participant, dds::topics::kMap, options.dds().topic_prefix()),
      pose_topic_(participant, dds::topics::kPose, options.dds().topic_prefix()),
      scan_topic_(participant, dds::topics::kScan, options.dds().topic_prefix()),
      lines_topic_(participant, dds::topics::kLines, options.dds().topic_prefix()),
      health_topic_(participant, dds::topics::kHealth, options.dds().topic_prefix()),
      pose_qos_(BestEffort(dds::topics::kPose)),
      scan_qos_(BestEffort(dds::topics::kScan)),
      lines_qos_(BestEffort(dds::topics::kLines)),
      map_reader_(participant, map_topic_),
      pose_reader_(participant, pose_topic_, "", &pose_qos_),
      scan_reader_(participant, scan_topic_, "", &scan_qos_),
      lines_reader_(participant, lines_topic_, "", &lines_qos_),
      health_reader_(participant, health_topic_),
      reactor_(participant),
      health_(participant, options.dds().topic_prefix(), options.dds().robot_id(), "mrslam-web",
              Duration::Seconds(options.health_period_s())),
      state_(LimitsFrom(options)),
      server_([this] { return StateJson(); }, Duration::Seconds(1.0 / options.update_hz())) {
  Take<mrslam_LineMap, LineMap>(map_reader_, map_topic_.name(),
                                [this](const std::string& robot, const LineMap& map) {
                                  state_.OnMap(robot, map);
                                });
  Take<mrslam_PoseEstimate, PoseEstimate>(
      pose_reader_, pose_topic_.name(),
      [this](const std::string& robot, const PoseEstimate& pose) { state_.OnPose(robot, pose); });
  Take<mrslam_LaserScan, LaserScan>(
      scan_reader_, scan_topic_.name(),
      [this](const std::string& robot, const LaserScan& scan) { state_.OnScan(robot, scan); });
  Take<mrslam_LineScan, LineScan>(
      lines_reader_, lines_topic_.name(),
      [this](const std::string& robot, const LineScan& lines) { state_.OnLines(robot, lines); });
  Take<mrslam_Health, HealthReport>(
      health_reader_, health_topic_.name(),
      [this](const std::string& robot, const HealthReport& report) {
        state_.OnHealth(robot, report, WallClockNow());
      });
  incompatible_qos_.WatchReader(map_reader_.handle(), map_topic_.name());
  incompatible_qos_.WatchReader(pose_reader_.handle(), pose_topic_.name());
  incompatible_qos_.WatchReader(scan_reader_.handle(), scan_topic_.name());
  incompatible_qos_.WatchReader(lines_reader_.handle(), lines_topic_.name());
  incompatible_qos_.WatchReader(health_reader_.handle(), health_topic_.name());
  const Status status = server_.Start(options.listen());
  if (!status.ok()) throw std::runtime_error(status.message());
  // The port is named even when 0 was asked for, so that scripts and tests find it.
  spdlog::info("serving the live view at http://{}:{}/",
               options.listen().substr(0, options.listen().rfind(':')), server_.port());
  PublishHealth(true);
}

WebService::~WebService() { server_.Stop(); }

template <typename Idl, typename Core, typename F>
void WebService::Take(dds::Reader<Idl>& reader, const std::string& topic, F on_sample) {
  reactor_.OnData(reader, [this, topic, on_sample](const Idl& msg, const dds_sample_info_t&) {
    Core core;
    const Status status = dds::FromIdl(msg, &core);
    const std::string robot = dds::RobotIdOf(msg);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!status.ok()) {
      ++dropped_;
      spdlog::warn("{} of robot \"{}\" dropped: {}", topic, robot, status.message());
      return;
    }
    on_sample(robot, core);
  });
}

std::string WebService::StateJson() {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.ToJson(WallClockNow());
}

void WebService::PublishHealth(bool force) {
  HealthReport report;
  report.state = ServiceState::kOk;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    report.metrics = {{"dropped", static_cast<double>(dropped_)}};
  }
  for (const auto& m : incompatible_qos_.Metrics()) report.metrics.push_back(m);
  health_.MaybePublish(report, WallClockNow(), force);
}

void WebService::SpinOnce(Duration timeout) {
  reactor_.WaitAndDispatch(timeout);
  PublishHealth(false);
}

void WebService::Run() {
  while (!reactor_.stopped()) SpinOnce(Duration::Milliseconds(100));
  server_.Stop();
  HealthReport report;
  report.state = ServiceState::kStopping;
  health_.MaybePublish(report, WallClockNow(), true);
}

void WebService::Stop() { reactor_.Stop(); }

}  // namespace mrslam
