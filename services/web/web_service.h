#ifndef MRSLAM_SERVICES_WEB_WEB_SERVICE_H_
#define MRSLAM_SERVICES_WEB_WEB_SERVICE_H_

#include <mutex>
#include <string>

#include "common/dds/participant.h"
#include "common/dds/reactor.h"
#include "common/dds/typed_entities.h"
#include "services/common/health_publisher.h"
#include "services/common/incompatible_qos.h"
#include "services/web/web_options.pb.h"
#include "services/web/web_server.h"
#include "services/web/web_view_state.h"

namespace mrslam {

// The base station's live view: takes every robot's served map, poses, scans and lines
// and every service's health (no robot filter: one view for all wheelchairs) into a
// WebViewState, and serves it over HTTP (WebServer). Its readers are best effort for the
// streams (poses, scans, lines), so that a slow page never holds a sensor's writer back;
// the map and health are reliable and transient local, so a view started late shows them
// at once.
class WebService {
 public:
  WebService(const WebOptions& options, const dds::Participant& participant);
  ~WebService();

  void Run();
  void Stop();
  void SpinOnce(Duration timeout);

  int port() const { return server_.port(); }
  std::string StateJson();

 private:
  template <typename Idl, typename Core, typename F>
  void Take(dds::Reader<Idl>& reader, const std::string& topic, F on_sample);
  void PublishHealth(bool force);

  WebOptions options_;
  dds::Topic<mrslam_LineMap> map_topic_;
  dds::Topic<mrslam_PoseEstimate> pose_topic_;
  dds::Topic<mrslam_LaserScan> scan_topic_;
  dds::Topic<mrslam_LineScan> lines_topic_;
  dds::Topic<mrslam_Health> health_topic_;
  dds::QosProfile pose_qos_, scan_qos_, lines_qos_;
  dds::Reader<mrslam_LineMap> map_reader_;
  dds::Reader<mrslam_PoseEstimate> pose_reader_;
  dds::Reader<mrslam_LaserScan> scan_reader_;
  dds::Reader<mrslam_LineScan> lines_reader_;
  dds::Reader<mrslam_Health> health_reader_;
  dds::Reactor reactor_;
  HealthPublisher health_;
  IncompatibleQosWatch incompatible_qos_{&reactor_};

  std::mutex mutex_;  // state_: the reactor's thread writes, the server's threads read
  WebViewState state_;
  uint64_t dropped_ = 0;
  WebServer server_;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_WEB_WEB_SERVICE_H_
