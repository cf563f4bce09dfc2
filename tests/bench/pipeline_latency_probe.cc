// Measures, next to a running system, the latency from a scan's arrival on mrslam/scan to
// the arrival of the updated pose fused at that scan's stamp on mrslam/pose, both seen by
// this one process (one clock). Run by deploy/latency.sh; prints p50/p99/max in ms, and
// the compute inside (the line extractor's and the estimator's own latency, from their
// health), so that what the transport and the scheduling add can be read off.
//   pipeline_latency_probe DOMAIN SECONDS [ENCLAVE]
// ENCLAVE: a DDS Security identity that may read scan, pose and health (the recorder's).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <vector>

#include "common/dds/conversions.h"
#include "common/dds/participant.h"
#include "common/dds/reactor.h"
#include "common/dds/security.h"
#include "common/dds/typed_entities.h"

int main(int argc, char** argv) {
  using namespace mrslam;  // NOLINT
  if (argc < 3) {
    std::fprintf(stderr, "usage: pipeline_latency_probe DOMAIN SECONDS\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const double seconds = std::atof(argv[2]);
  dds::QosPtr secure;
  if (argc > 3) {
    const Status loaded =
        dds::LoadSecureParticipantQos(argv[3], "", std::chrono::system_clock::now(), &secure);
    if (!loaded.ok()) {
      std::fprintf(stderr, "%s\n", loaded.message().c_str());
      return 1;
    }
  }
  // CYCLONEDDS_URI picks the interfaces.
  dds::Participant participant(domain, "", secure.get());
  dds::Topic<mrslam_LaserScan> scan_topic(participant, dds::topics::kScan);
  dds::Topic<mrslam_PoseEstimate> pose_topic(participant, dds::topics::kPose);
  dds::Reader<mrslam_LaserScan> scans(participant, scan_topic);
  dds::Reader<mrslam_PoseEstimate> poses(participant, pose_topic);
  dds::Topic<mrslam_Health> health_topic(participant, dds::topics::kHealth);
  dds::Reader<mrslam_Health> health(participant, health_topic);
  dds::Reactor reactor(participant);
  std::map<std::string, HealthReport> last_health;
  reactor.OnData(health, [&](const mrslam_Health& m, const dds_sample_info_t&) {
    HealthReport h;
    if (dds::FromIdl(m, &h).ok()) last_health[h.service] = h;
  });
  using Clock = std::chrono::steady_clock;
  std::map<int64_t, Clock::time_point> scan_arrival;
  std::vector<double> latencies_ms;
  reactor.OnData(scans, [&](const mrslam_LaserScan& m, const dds_sample_info_t&) {
    scan_arrival[m.stamp_ns] = Clock::now();
  });
  reactor.OnData(poses, [&](const mrslam_PoseEstimate& m, const dds_sample_info_t&) {
    if (m.kind != mrslam_POSE_UPDATED) return;
    auto it = scan_arrival.find(m.stamp_ns);
    if (it == scan_arrival.end()) return;
    latencies_ms.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - it->second).count());
    scan_arrival.erase(scan_arrival.begin(), std::next(it));
  });
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  while (Clock::now() < end) reactor.WaitAndDispatch(Duration::Milliseconds(50));
  if (latencies_ms.empty()) {
    std::printf("no updated pose matched a scan\n");
    return 1;
  }
  std::sort(latencies_ms.begin(), latencies_ms.end());
  auto pct = [&](double p) {
    return latencies_ms[static_cast<size_t>(p * (latencies_ms.size() - 1))];
  };
  std::printf(
      "scan -> updated pose latency over %zu scans: p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
      latencies_ms.size(), pct(0.5), pct(0.99), latencies_ms.back());
  for (const char* service : {"mrslam-line-extractor", "mrslam-estimator"}) {
    auto it = last_health.find(service);
    if (it == last_health.end()) continue;
    std::printf("  of which %s compute (its health, recent scans): p50 %.2f ms, p99 %.2f ms\n",
                service, it->second.latency_p50_ms, it->second.latency_p99_ms);
  }
  return 0;
}
