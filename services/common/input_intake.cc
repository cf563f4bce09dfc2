#include "services/common/input_intake.h"

#include <algorithm>
#include <utility>

namespace mrslam {

void InputIntake::WatchHealth(dds_entity_t reader, const std::string& topic,
                              std::function<void()> on_change) {
  reactor_->OnDeadlineMissed(
      reader, [this, topic, on_change](const dds_requested_deadline_missed_status_t& s) {
        monitor_->OnDeadlineMissed(topic, s.total_count);
        if (on_change) on_change();
      });
  reactor_->OnLivelinessChanged(
      reader, [this, topic, on_change](const dds_liveliness_changed_status_t& s) {
        const uint32_t before = monitor_->alive_writers(topic);
        monitor_->OnAliveWriters(topic, s.alive_count);
        if (s.alive_count > 1 && s.alive_count != before) {
          warnings_->Warn(topic + " writers", topic + ": " + std::to_string(s.alive_count) +
                                                  " writers alive for this robot");
        }
        if (on_change) on_change();
      });
  qos_->WatchReader(reader, topic);
}

bool InputIntake::FromChosenWriter(const std::string& topic, Duration silent_after,
                                   dds_entity_t reader, const dds_sample_info_t& info) {
  const auto now = std::chrono::steady_clock::now();
  std::map<dds_instance_handle_t, Writer>& writers = writers_[topic];
  auto it = writers.find(info.publication_handle);
  if (it == writers.end()) {
    const std::optional<dds::WriterGuid> guid =
        dds::MatchedWriterGuid(reader, info.publication_handle);
    if (!guid) return writers.empty();  // a writer already gone: not a candidate
    it = writers.emplace(info.publication_handle, Writer{*guid, now}).first;
  }
  it->second.last_sample = now;
  if (writers.size() < 2) return true;
  // The candidates: the writers still sending.
  const auto silence = std::chrono::nanoseconds(silent_after.ns());
  for (auto w = writers.begin(); w != writers.end();) {
    w = now - w->second.last_sample <= silence ? std::next(w) : writers.erase(w);
  }
  if (writers.size() < 2) return true;
  const auto chosen = std::min_element(writers.begin(), writers.end(), [](const auto& a, const auto& b) {
    return a.second.guid < b.second.guid;
  });
  if (chosen->first == info.publication_handle) return true;
  Dropped(topic, Status::Error("from a second writer of this robot's input (" +
                               std::to_string(writers.size()) +
                               " writers sending: the one with the smallest GUID is taken)"));
  return false;
}

uint64_t InputIntake::CountLost(const std::string& topic, uint64_t seq) {
  const uint64_t lost = monitor_->OnSequence(topic, seq);
  if (lost > 0) {
    warnings_->Warn(topic + " lost", topic + ": " + std::to_string(lost) +
                                         " sample(s) lost before seq " + std::to_string(seq) +
                                         " (" + std::to_string(monitor_->lost(topic)) + " in all)");
  }
  return lost;
}

void InputIntake::Dropped(const std::string& topic, const Status& why) {
  monitor_->OnDropped(topic);
  warnings_->Warn(topic + " dropped", topic + ": dropped a sample: " + why.message());
}

void InputIntake::Refused(const std::string& topic, const Status& why) {
  monitor_->OnLate(topic);
  warnings_->Warn(topic + " refused", topic + ": " + why.message());
}

}  // namespace mrslam
