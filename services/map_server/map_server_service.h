#ifndef MRSLAM_SERVICES_MAP_SERVER_MAP_SERVER_SERVICE_H_
#define MRSLAM_SERVICES_MAP_SERVER_MAP_SERVER_SERVICE_H_

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/dds/participant.h"
#include "common/dds/reactor.h"
#include "common/dds/typed_entities.h"
#include "common/health/input_monitor.h"
#include "common/map/line_map.h"
#include "services/common/health_publisher.h"
#include "services/common/incompatible_qos.h"
#include "services/map_server/map_server_options.pb.h"

namespace mrslam {

// Keeps the newest map and publishes it on mrslam/map (reliable, transient local, keep
// last 1), so a process that joins late gets it at once. MAPPING: takes the estimator's
// map updates (newer versions only), saves every N versions and on shutdown (atomically:
// a crash never leaves a half-written map), and reloads the saved map when restarted.
// LOCALIZATION: serves a map file for MCL. Draws the map (and the poses it heard) as SVG.
class MapServerService {
 public:
  MapServerService(const MapServerOptions& options, const dds::Participant& participant);

  void Run();
  void Stop() { reactor_.Stop(); }
  void SpinOnce(Duration timeout);

  const std::optional<LineMap>& map() const { return map_; }
  uint64_t saves() const { return saves_; }
  uint64_t refused_updates() const { return refused_updates_; }

 private:
  void OnMapUpdate(const mrslam_LineMap& msg, const dds_sample_info_t& info);
  // Whether `writer` may update the map: the writer of the served map while it is
  // matched (the robot's estimator), else the first that comes.
  bool FromMapOwner(dds_instance_handle_t writer);
  void Refuse(const std::string& why);
  void OnPose(const mrslam_PoseEstimate& msg);
  void Publish();
  void Save();
  void WriteSvg();
  void PublishHealth(bool force);

  MapServerOptions options_;
  std::string robot_id_;
  dds::Topic<mrslam_LineMap> map_topic_;
  dds::Topic<mrslam_LineMap> map_update_topic_;
  dds::Topic<mrslam_PoseEstimate> pose_topic_;
  dds::Writer<mrslam_LineMap> map_writer_;
  dds::Reader<mrslam_LineMap> map_update_reader_;
  dds::Reader<mrslam_PoseEstimate> pose_reader_;
  dds::Reactor reactor_;
  HealthPublisher health_;
  IncompatibleQosWatch incompatible_qos_{&reactor_};
  InputMonitor monitor_;

  std::optional<LineMap> map_;
  std::optional<dds_instance_handle_t> owner_;  // the writer of the served map
  uint64_t refused_updates_ = 0;
  std::vector<Eigen::Vector2d> poses_;
  uint64_t versions_since_save_ = 0;
  uint64_t versions_since_svg_ = 0;
  uint64_t saves_ = 0;
  bool dirty_ = false;
  std::string last_error_;
  std::vector<mrslam_Landmark> storage_;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_MAP_SERVER_MAP_SERVER_SERVICE_H_
