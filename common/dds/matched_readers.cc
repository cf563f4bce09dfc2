#include "common/dds/matched_readers.h"

#include <vector>

namespace mrslam::dds {

std::string RobotUserData(const std::string& robot_id) { return "robot_id=" + robot_id; }

void SetRobotUserData(const std::string& robot_id, dds_qos_t* qos) {
  const std::string data = RobotUserData(robot_id);
  dds_qset_userdata(qos, data.data(), data.size());
}

uint32_t MatchedReadersOfRobot(dds_entity_t writer, const std::string& robot_id) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = dds_get_matched_subscriptions(writer, handles.data(), handles.size());
    if (n < 0) return 0;
    const bool all = static_cast<size_t>(n) <= handles.size();
    handles.resize(static_cast<size_t>(n));
    if (all) break;
  }
  const std::string wanted = RobotUserData(robot_id);
  const std::string any_robot_prefix = RobotUserData("");
  uint32_t count = 0;
  for (dds_instance_handle_t handle : handles) {
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_subscription_data(writer, handle);
    if (endpoint == nullptr) continue;  // unmatched since
    void* data = nullptr;
    size_t size = 0;
    std::string user_data;
    if (endpoint->qos != nullptr && dds_qget_userdata(endpoint->qos, &data, &size) &&
        data != nullptr) {
      user_data.assign(static_cast<const char*>(data), size);
    }
    const bool names_a_robot = user_data.rfind(any_robot_prefix, 0) == 0;
    if (!names_a_robot || user_data == wanted) ++count;
    dds_free(data);
    dds_builtintopic_free_endpoint(endpoint);
  }
  return count;
}

}  // namespace mrslam::dds
