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
      reader, [this, topic, reader, on_change](const dds_liveliness_changed_status_t& s) {
        UpdateAliveWriters(topic, reader, s.alive_count);
        if (on_change) on_change();
      });
  qos_->WatchReader(reader, topic);
}

void InputIntake::UpdateAliveWriters(const std::string& topic, dds_entity_t reader,
                                     uint32_t alive_on_topic) {
  // DDS counts the writers of the topic, of every robot on the domain; once writers have
  // sent this robot's samples, those of them still matched are the ones that count.
  uint32_t alive = alive_on_topic;
  const auto known = writers_.find(topic);
  if (known != writers_.end() && !known->second.empty()) {
    alive = 0;
    for (const auto& [handle, writer] : known->second) {
      if (dds::IsMatchedWriter(reader, handle)) ++alive;
    }
  }
  const uint32_t before = monitor_->alive_writers(topic);
  monitor_->OnAliveWriters(topic, alive);
  if (alive > 1 && alive != before) {
    warnings_->Warn(topic + " writers",
                    topic + ": " + std::to_string(alive) + " writers alive for this robot");
  }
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
    // A restarted writer: its liveliness came before its first sample said whose it is.
    UpdateAliveWriters(topic, reader, 0);
  }
  it->second.last_sample = now;
  if (writers.size() < 2) return true;
  // The candidates: the writers still sending. The others stay known (they count as this
  // robot's writers while they are matched) but are not chosen.
  const auto silence = std::chrono::nanoseconds(silent_after.ns());
  auto chosen = writers.end();
  size_t sending = 0;
  for (auto w = writers.begin(); w != writers.end(); ++w) {
    if (now - w->second.last_sample > silence) continue;
    ++sending;
    if (chosen == writers.end() || w->second.guid < chosen->second.guid) chosen = w;
  }
  if (sending < 2) return true;
  if (chosen->first == info.publication_handle) return true;
  Dropped(topic, Status::Error("from a second writer of this robot's input (" +
                               std::to_string(sending) +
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
