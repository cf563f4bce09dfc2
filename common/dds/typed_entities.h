#ifndef MRSLAM_COMMON_DDS_TYPED_ENTITIES_H_
#define MRSLAM_COMMON_DDS_TYPED_ENTITIES_H_

// Typed RAII topic, writer and reader over the generated IDL C types. QoS comes from the
// topic's profile (common/dds/qos_profiles.h), set on every entity.

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "common/dds/dds_error.h"
#include "common/dds/entity.h"
#include "common/dds/idl_traits.h"
#include "common/dds/matched_readers.h"
#include "common/dds/participant.h"
#include "common/dds/qos_profiles.h"
#include "common/status/status.h"

namespace mrslam::dds {

template <typename T>
class Topic {
 public:
  // `prefix` is prepended to the topic name (tests that share a domain use it).
  Topic(const Participant& participant, const TopicSpec& spec, const std::string& prefix = "")
      : spec_(spec), name_(TopicName(spec, prefix)) {
    Qos qos(spec.qos);
    topic_ = Entity(CheckDds(dds_create_topic(participant.handle(), IdlTraits<T>::descriptor(),
                                              name_.c_str(), qos.get(), nullptr),
                             "creating topic " + name_));
  }
  dds_entity_t handle() const { return topic_.handle(); }
  const TopicSpec& spec() const { return spec_; }
  const std::string& name() const { return name_; }

 private:
  TopicSpec spec_;
  std::string name_;
  Entity topic_;
};

template <typename T>
class Writer {
 public:
  // `qos_override` replaces the topic's profile (tests of incompatible QoS use it).
  Writer(const Participant& participant, const Topic<T>& topic,
         const QosProfile* qos_override = nullptr)
      : topic_name_(topic.name()) {
    Qos qos(qos_override ? *qos_override : topic.spec().qos);
    writer_ =
        Entity(CheckDds(dds_create_writer(participant.handle(), topic.handle(), qos.get(), nullptr),
                        "creating a writer on " + topic_name_));
  }

  // Serialises and sends now. Fails (does not throw) when DDS refuses, e.g. a reliable
  // reader's history stayed full past the blocking time.
  Status Write(const T& sample) {
    const dds_return_t rc = dds_write(writer_.handle(), &sample);
    if (rc < 0) return Status::Error(DdsErrorMessage("writing " + topic_name_, rc));
    return Status::Ok();
  }

  // Readers currently matched.
  uint32_t MatchedReaders() const {
    dds_publication_matched_status_t status{};
    CheckDds(dds_get_publication_matched_status(writer_.handle(), &status),
             "publication matched status of " + topic_name_);
    return status.current_count;
  }

  dds_entity_t handle() const { return writer_.handle(); }
  const std::string& topic_name() const { return topic_name_; }

 private:
  std::string topic_name_;
  Entity writer_;
};

template <typename T>
class Reader {
 public:
  // With a non-empty `robot_id`, samples of other robots are filtered out by DDS before
  // they reach this reader (and counted), so that one domain can carry several
  // wheelchairs: another robot's samples never enter this reader's history, its
  // instances miss no deadline here, and its writers' silence is not this robot's.
  Reader(const Participant& participant, const Topic<T>& topic, std::string robot_id = "",
         const QosProfile* qos_override = nullptr)
      : topic_name_(topic.name()) {
    Qos qos(qos_override ? *qos_override : topic.spec().qos);
    dds_entity_t read_from = topic.handle();
    if (!robot_id.empty()) {
      // Writers can tell this robot's readers from another's (MatchedReadersOfRobot).
      SetRobotUserData(robot_id, qos.get());
      // Cyclone filters per topic entity: a topic entity of the reader's own, on the same
      // DDS topic, carries the filter.
      filter_ = std::make_unique<RobotFilter>();
      filter_->robot_id = std::move(robot_id);
      Qos topic_qos(topic.spec().qos);
      filtered_topic_ = Entity(CheckDds(
          dds_create_topic(participant.handle(), IdlTraits<T>::descriptor(), topic_name_.c_str(),
                           topic_qos.get(), nullptr),
          "creating the robot-filtered topic " + topic_name_));
      dds_topic_filter filter{};
      filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
      filter.f.sample_arg = &RobotFilter::Accept;
      filter.arg = filter_.get();
      CheckDds(dds_set_topic_filter_extended(filtered_topic_.handle(), &filter),
               "filtering " + topic_name_ + " by robot");
      read_from = filtered_topic_.handle();
    }
    reader_ =
        Entity(CheckDds(dds_create_reader(participant.handle(), read_from, qos.get(), nullptr),
                        "creating a reader on " + topic_name_));
  }

  // Takes every available sample and calls `f(const T&, const dds_sample_info_t&)` for each
  // valid one, in reception order. Returns how many were delivered.
  template <typename F>
  int Take(F&& f) {
    constexpr int kBatch = 16;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    int delivered = 0;
    for (;;) {
      const dds_return_t n = dds_take(reader_.handle(), samples, infos, kBatch, kBatch);
      if (n < 0) throw DdsError("taking from " + topic_name_, n);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;  // dispose/unregister notifications
        f(*static_cast<const T*>(samples[i]), infos[i]);
        ++delivered;
      }
      if (n > 0) CheckDds(dds_return_loan(reader_.handle(), samples, n), "returning a loan");
      if (n < kBatch) return delivered;
    }
  }

  dds_entity_t handle() const { return reader_.handle(); }
  const std::string& topic_name() const { return topic_name_; }
  // Samples of other robots that DDS filtered out.
  uint64_t other_robot_samples() const { return filter_ ? filter_->rejected.load() : 0; }

 private:
  // The filter's argument: on the heap, so that its address stays put when the reader
  // moves. Accept runs on Cyclone's receive threads.
  struct RobotFilter {
    std::string robot_id;
    std::atomic<uint64_t> rejected{0};
    static bool Accept(const void* sample, void* arg) {
      auto* self = static_cast<RobotFilter*>(arg);
      const T& s = *static_cast<const T*>(sample);
      if (std::strncmp(s.robot_id, self->robot_id.c_str(), sizeof(s.robot_id)) == 0) return true;
      self->rejected.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
  };

  std::string topic_name_;
  std::unique_ptr<RobotFilter> filter_;
  Entity filtered_topic_;  // declared before reader_: the reader goes first
  Entity reader_;
};

// Copies `id` into a fixed IDL string field (truncated to fit, always terminated).
template <size_t N>
void CopyFixedString(const std::string& id, char (&field)[N]) {
  std::memset(field, 0, N);
  std::memcpy(field, id.data(), id.size() < N - 1 ? id.size() : N - 1);
}

}  // namespace mrslam::dds

#endif  // MRSLAM_COMMON_DDS_TYPED_ENTITIES_H_
