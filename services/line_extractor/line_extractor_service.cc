#include "services/line_extractor/line_extractor_service.h"

#include <chrono>

#include "common/dds/conversions.h"

namespace mrslam {
namespace {
const char* kScanTopic = dds::topics::kScan.name;
}  // namespace

LineExtractorService::LineExtractorService(const LineExtractorServiceOptions& options,
                                           const dds::Participant& participant)
    : options_(options),
      robot_id_(options.dds().robot_id()),
      scan_topic_(participant, dds::topics::kScan, options.dds().topic_prefix()),
      lines_topic_(participant, dds::topics::kLines, options.dds().topic_prefix()),
      scan_reader_qos_(dds::CatchUpReader(dds::topics::kScan.qos)),
      scan_reader_(participant, scan_topic_, robot_id_, &scan_reader_qos_),
      lines_writer_(participant, lines_topic_),
      reactor_(participant),
      health_(participant, options.dds().topic_prefix(), robot_id_, "mrslam-line-extractor",
              Duration::Seconds(options.health_period_s())),
      warnings_(spdlog::default_logger(), std::chrono::milliseconds(static_cast<int64_t>(
                                              options.logging().warn_interval_s() * 1000))),
      extractor_(options.extraction()) {
  monitor_.AddInput(kScanTopic, /*required=*/true);
  reactor_.OnData(scan_reader_, [this](const mrslam_LaserScan& msg, const dds_sample_info_t& i) {
    if (intake_.FromChosenWriter(kScanTopic, *dds::topics::kScan.qos.deadline, scan_reader_.handle(),
                                 i)) OnScan(msg);
  });
  intake_.WatchHealth(scan_reader_.handle(), kScanTopic, [this] { PublishHealth(false); });
  incompatible_qos_.WatchWriter(lines_writer_.handle(), lines_topic_.name());
  PublishHealth(true);
}

void LineExtractorService::OnScan(const mrslam_LaserScan& msg) {
  if (!intake_.Convert(kScanTopic, msg, &scan_)) return;
  if (scan_.stamp < monitor_.input(kScanTopic).last_stamp) monitor_.OnLate(kScanTopic);
  monitor_.OnSample(kScanTopic, scan_.stamp);
  intake_.CountLost(kScanTopic, scan_.seq);

  const auto start = std::chrono::steady_clock::now();
  extractor_.Extract(scan_, &lines_);
  latency_.Add(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  lines_.seq = seq_++;
  lines_.scan_seq = scan_.seq;
  mrslam_LineScan out;
  dds::ToIdl(lines_, robot_id_, &segments_, &out);
  const Status written = lines_writer_.Write(out);
  if (!written.ok()) warnings_.Warn("write", written.message());
  ++scans_processed_;
}

void LineExtractorService::PublishHealth(bool force) {
  HealthReport report;
  report.state = monitor_.State(&report.message);
  report.inputs = monitor_.Inputs();
  report.latency_p50_ms = latency_.Percentile(0.5);
  report.latency_p99_ms = latency_.Percentile(0.99);
  report.latency_max_ms = latency_.Max();
  report.metrics = {{"scans_processed", static_cast<double>(scans_processed_)},
                    {"lost_scan", static_cast<double>(monitor_.lost(kScanTopic))}};
  for (const auto& m : incompatible_qos_.Metrics()) report.metrics.push_back(m);
  health_.MaybePublish(report, WallClockNow(), force);
}

void LineExtractorService::SpinOnce(Duration timeout) {
  reactor_.WaitAndDispatch(timeout);
  PublishHealth(false);
}

void LineExtractorService::Run() {
  reactor_.Run(Duration::Milliseconds(100), [this] { PublishHealth(false); });
  HealthReport report;
  report.state = ServiceState::kStopping;
  report.inputs = monitor_.Inputs();
  health_.MaybePublish(report, WallClockNow(), true);
}

}  // namespace mrslam
