#ifndef MRSLAM_SERVICES_RECORDER_RECORDER_SERVICE_H_
#define MRSLAM_SERVICES_RECORDER_RECORDER_SERVICE_H_

#include <memory>
#include <optional>
#include <string>

#include "common/dds/participant.h"
#include "common/dds/reactor.h"
#include "common/dds/typed_entities.h"
#include "common/health/input_monitor.h"
#include "common/io/recording.h"
#include "services/common/health_publisher.h"
#include "services/common/incompatible_qos.h"
#include "services/recorder/recorder_options.pb.h"

namespace mrslam {

// Writes every sample of the chosen topics, in arrival order, to a recording that
// `mrslam-acquisition recording:FILE` plays back (sorted by stamp). Each record is written
// whole, so a crash loses at most the one being written; SIGINT/SIGTERM close the file.
class RecorderService {
 public:
  RecorderService(const RecorderOptions& options, const dds::Participant& participant);
  ~RecorderService();

  void Run();
  void Stop() { reactor_.Stop(); }
  void SpinOnce(Duration timeout);
  uint64_t recorded() const { return recorded_; }

 private:
  template <typename Idl, typename Core>
  void Record(const std::string& topic_suffix, const dds::TopicSpec& spec);
  void Write(RecordedSample sample);
  void PublishHealth(bool force);

  RecorderOptions options_;
  std::string output_;  // options_.output(), or a numbered name if that exists
  const dds::Participant& participant_;
  std::string robot_id_;
  dds::Reactor reactor_;
  HealthPublisher health_;
  IncompatibleQosWatch incompatible_qos_{&reactor_};
  InputMonitor monitor_;
  std::unique_ptr<RecordingWriter> writer_;
  // Type-erased owners of the topics and readers, one per recorded topic.
  std::vector<std::shared_ptr<void>> entities_;
  uint64_t recorded_ = 0;
  uint64_t lost_ = 0;  // samples missing by their writers' seq
  uint64_t write_errors_ = 0;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_RECORDER_RECORDER_SERVICE_H_
