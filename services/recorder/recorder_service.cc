#include "services/recorder/recorder_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include "common/dds/conversions.h"
#include "common/io/unused_path.h"

namespace mrslam {

RecorderService::RecorderService(const RecorderOptions& options,
                                 const dds::Participant& participant)
    : options_(options),
      output_(UnusedPath(options.output())),
      participant_(participant),
      robot_id_(options.dds().robot_id()),
      reactor_(participant),
      health_(participant, options.dds().topic_prefix(), robot_id_, "mrslam-recorder",
              Duration::Seconds(options.health_period_s())) {
  if (output_ != options.output()) {
    spdlog::warn("{} exists (an earlier run, or this recorder before a restart): recording to {}",
                 options.output(), output_);
  }
  const std::filesystem::path parent = std::filesystem::path(output_).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  io::RecordingHeader header;
  header.set_created_by("mrslam-recorder");
  header.set_source("DDS domain " + std::to_string(options.dds().domain_id()));
  header.set_robot_id(robot_id_);
  const Status status = RecordingWriter::Open(output_, header, &writer_);
  if (!status.ok()) throw std::runtime_error(status.message());

  std::vector<std::string> topics(options.topics().begin(), options.topics().end());
  if (topics.empty()) {
    topics = {"mrslam/odometry", "mrslam/gyro",       "mrslam/scan", "mrslam/lines",
              "mrslam/pose",     "mrslam/map_update", "mrslam/map"};
  }
  for (const std::string& t : topics) {
    if (t == "mrslam/odometry") {
      Record<mrslam_WheelOdometry, OdometrySample>(t, dds::topics::kOdometry);
    } else if (t == "mrslam/gyro") {
      Record<mrslam_YawRate, YawRateSample>(t, dds::topics::kGyro);
    } else if (t == "mrslam/scan") {
      Record<mrslam_LaserScan, LaserScan>(t, dds::topics::kScan);
    } else if (t == "mrslam/lines") {
      Record<mrslam_LineScan, LineScan>(t, dds::topics::kLines);
    } else if (t == "mrslam/pose") {
      Record<mrslam_PoseEstimate, PoseEstimate>(t, dds::topics::kPose);
    } else if (t == "mrslam/map_update") {
      Record<mrslam_LineMap, LineMap>(t, dds::topics::kMapUpdate);
    } else if (t == "mrslam/map") {
      Record<mrslam_LineMap, LineMap>(t, dds::topics::kMap);
    } else {
      throw std::runtime_error("topics: \"" + t + "\" cannot be recorded");
    }
  }
  spdlog::info("recording {} topic(s) to {}", topics.size(), output_);
  PublishHealth(true);
}

RecorderService::~RecorderService() = default;

template <typename Idl, typename Core>
void RecorderService::Record(const std::string& topic, const dds::TopicSpec& spec) {
  auto t = std::make_shared<dds::Topic<Idl>>(participant_, spec, options_.dds().topic_prefix());
  // Deeper than the topic's history: a burst waits while a record is written.
  const dds::QosProfile deep = dds::CatchUpReader(spec.qos);
  auto r = std::make_shared<dds::Reader<Idl>>(participant_, *t, robot_id_, &deep);
  entities_.push_back(t);
  entities_.push_back(r);
  monitor_.AddInput(topic, /*required=*/false);
  incompatible_qos_.WatchReader(r->handle(), t->name());
  reactor_.OnLivelinessChanged(r->handle(), [this, topic](const dds_liveliness_changed_status_t& s) {
    monitor_.OnWriterAlive(topic, s.alive_count > 0);
  });
  reactor_.OnData(*r, [this, topic](const Idl& msg, const dds_sample_info_t&) {
    Core core;
    const Status status = dds::FromIdl(msg, &core);
    if (!status.ok()) {
      monitor_.OnDropped(topic);
      return;
    }
    monitor_.OnSample(topic, core.stamp);
    if constexpr (!std::is_same_v<Core, LineMap>) {  // a map's version may skip
      const uint64_t lost = monitor_.OnSequence(topic, core.seq);
      if (lost > 0) {
        lost_ += lost;
        spdlog::warn("{}: {} sample(s) lost before seq {} ({} in all)", topic, lost, core.seq,
                     monitor_.lost(topic));
      }
    }
    Write(RecordedSample{topic, std::move(core)});
  });
}

void RecorderService::Write(RecordedSample sample) {
  const Status status = writer_->Write(sample);
  if (!status.ok()) {
    if (write_errors_++ < 10) spdlog::error("{}", status.message());
    return;
  }
  ++recorded_;
  if (options_.sync_every() > 0 && recorded_ % options_.sync_every() == 0) (void)writer_->Sync();
}

void RecorderService::PublishHealth(bool force) {
  HealthReport report;
  report.state = write_errors_ == 0 ? ServiceState::kOk : ServiceState::kDegraded;
  report.message = write_errors_ == 0 ? "" : std::to_string(write_errors_) + " write errors";
  report.inputs = monitor_.Inputs();
  report.metrics = {{"recorded", static_cast<double>(recorded_)},
                    {"lost", static_cast<double>(lost_)},
                    {"bytes", static_cast<double>(writer_->bytes_written())}};
  for (const auto& m : incompatible_qos_.Metrics()) report.metrics.push_back(m);
  health_.MaybePublish(report, WallClockNow(), force);
}

void RecorderService::SpinOnce(Duration timeout) {
  reactor_.WaitAndDispatch(timeout);
  PublishHealth(false);
}

void RecorderService::Run() {
  while (!reactor_.stopped()) SpinOnce(Duration::Milliseconds(100));
  // Samples that arrived with the stop are recorded too (a replay's last scans).
  reactor_.TakePending();
  const Status status = writer_->Close();
  if (!status.ok()) spdlog::error("closing {}: {}", output_, status.message());
  spdlog::info("recorded {} samples to {}; {} lost on the way (seq gaps)", recorded_, output_,
               lost_);
  HealthReport report;
  report.state = ServiceState::kStopping;
  health_.MaybePublish(report, WallClockNow(), true);
}

}  // namespace mrslam
