#ifndef MRSLAM_COMMON_DDS_MATCHED_READERS_H_
#define MRSLAM_COMMON_DDS_MATCHED_READERS_H_

// Whose readers a writer is matched with. A reader of one robot's samples says so in its
// user data ("robot_id=wheelchair1"; Reader does it), so that a writer waiting for its
// consumers (the acquisition before a replay) does not take another robot's line
// extractor on the same domain for its own.

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace mrslam::dds {

// The user data a reader of `robot_id`'s samples carries.
std::string RobotUserData(const std::string& robot_id);

// Sets it on `qos`.
void SetRobotUserData(const std::string& robot_id, dds_qos_t* qos);

// How many of the readers `writer` is matched with take `robot_id`'s samples: those whose
// user data names it and those that name no robot (a viewer or a probe of every robot);
// a reader of another robot is not counted. 0 on error.
uint32_t MatchedReadersOfRobot(dds_entity_t writer, const std::string& robot_id);

}  // namespace mrslam::dds

#endif  // MRSLAM_COMMON_DDS_MATCHED_READERS_H_
