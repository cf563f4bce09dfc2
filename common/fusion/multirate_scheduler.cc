#include "common/fusion/multirate_scheduler.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "common/check/check.h"
#include "common/config/options_loader.h"
#include "common/holds/hold_factory.h"

namespace mrslam {

bool MultirateScheduler::KeyLess(Time s1, int id1, uint64_t q1, Time s2, int id2, uint64_t q2) {
  if (s1 != s2) return s1 < s2;
  if (id1 != id2) return id1 < id2;
  return q1 < q2;
}

bool MultirateScheduler::Later(const Event& a, const Event& b) {
  return KeyLess(b.stamp, b.stream, b.seq, a.stamp, a.stream, a.seq);
}

std::optional<MultirateScheduler> MultirateScheduler::Create(const SchedulerOptions& options,
                                                             MultirateFilter* filter,
                                                             Status* status) {
  Status valid = CheckOptions(options);
  if (valid.ok() && filter == nullptr) valid = Status::Error("the scheduler needs a filter");
  if (valid.ok()) HoldConfigFromOptions(options.input_hold(), &valid);
  if (status) *status = valid;
  if (!valid.ok()) return std::nullopt;
  return MultirateScheduler(options, filter);
}

MultirateScheduler::MultirateScheduler(const SchedulerOptions& options, MultirateFilter* filter)
    : options_(options),
      filter_(filter),
      single_rate_(options.rate_mode() == SchedulerOptions::SINGLE_RATE),
      period_(Duration::Seconds(options.prediction_period_s())),
      max_lag_(Duration::Seconds(options.max_lag_s())),
      unheard_grace_(Duration::Seconds(options.unheard_stream_grace_s())),
      unheard_measurement_grace_(Duration::Seconds(options.unheard_measurement_grace_s())) {}

std::optional<int> MultirateScheduler::AddInputStream(const std::string& name, int dimension,
                                                      Status* status, const HoldOptions* hold) {
  auto fail = [&](const std::string& message) -> std::optional<int> {
    if (status) *status = Status::Error("input stream \"" + name + "\": " + message);
    return std::nullopt;
  };
  if (newest_seen_) return fail("streams must be registered before the first sample");
  if (dimension < 1 || dimension > kMaxInputDimension) {
    return fail("dimension must be in 1.." + std::to_string(kMaxInputDimension));
  }
  HoldOptions hold_options = hold ? *hold : options_.input_hold();
  // Single-rate baseline: the input is held by a ZOH (PAPER.md 4).
  if (single_rate_) hold_options.set_primitive(HoldOptions::ZOH);
  Status made;
  std::optional<Hold> h = MakeHold(hold_options, dimension, &made);
  if (!h) return fail(made.message());
  Stream stream;
  stream.is_input = true;
  stream.input_index = static_cast<int>(holds_.size());
  stream.dimension = dimension;
  streams_.push_back(stream);
  holds_.push_back(std::move(*h));
  HeldInput held;
  held.value = Eigen::VectorXd::Zero(dimension);
  held_.push_back(held);
  StreamStats s;
  s.name = name;
  s.is_input = true;
  stats_.streams.push_back(s);
  if (status) *status = Status::Ok();
  return static_cast<int>(streams_.size()) - 1;
}

std::optional<int> MultirateScheduler::AddMeasurementStream(const std::string& name,
                                                            Status* status) {
  if (newest_seen_) {
    if (status) {
      *status = Status::Error("measurement stream \"" + name +
                              "\": streams must be registered before the first sample");
    }
    return std::nullopt;
  }
  streams_.push_back(Stream());
  StreamStats s;
  s.name = name;
  stats_.streams.push_back(s);
  if (status) *status = Status::Ok();
  return static_cast<int>(streams_.size()) - 1;
}

Status MultirateScheduler::SetInputHold(int stream, const HoldOptions& hold) {
  if (stream < 0 || stream >= static_cast<int>(streams_.size()) || !streams_[stream].is_input) {
    return Status::Error("SetInputHold: " + std::to_string(stream) + " is not an input stream id");
  }
  const StreamStats& s = stats_.streams[stream];
  if (s.accepted + s.late_held + s.rejected + s.late + s.duplicates > 0) {
    return Status::Error("input stream \"" + s.name +
                         "\": its hold is set before its first sample");
  }
  HoldOptions options = hold;
  if (single_rate_) options.set_primitive(HoldOptions::ZOH);
  Status made;
  std::optional<Hold> h = MakeHold(options, streams_[stream].dimension, &made);
  if (!h) return Status::Error("input stream \"" + s.name + "\": " + made.message());
  holds_[streams_[stream].input_index] = std::move(*h);
  return Status::Ok();
}

void MultirateScheduler::RaiseMaxLag(Duration lag) {
  if (lag > max_lag_) max_lag_ = lag;
}

void MultirateScheduler::SetWatermark(int stream, Time until) {
  MRSLAM_CHECK(stream >= 0 && stream < static_cast<int>(streams_.size()));
  MRSLAM_CHECK(streams_[stream].is_input);
  std::optional<Time>& w = streams_[stream].watermark;
  if (w && until <= *w) return;
  w = until;
  if (!first_seen_) first_seen_ = until;
  if (!newest_seen_ || until > *newest_seen_) newest_seen_ = until;
  Dispatch();
}

bool MultirateScheduler::WatermarksReach(Time t) const {
  for (const Stream& s : streams_) {
    if (s.is_input && s.watermark && *s.watermark < t) return false;
  }
  return true;
}

const Hold& MultirateScheduler::hold(int stream) const {
  MRSLAM_CHECK(stream >= 0 && stream < static_cast<int>(streams_.size()));
  MRSLAM_CHECK(streams_[stream].is_input);
  return holds_[streams_[stream].input_index];
}

MultirateScheduler::Admission MultirateScheduler::Admit(
    int stream, Time stamp, uint64_t seq, const Eigen::Ref<const Eigen::VectorXd>* input,
    Status* why) {
  StreamStats& s = stats_.streams[stream];
  if (!filter_time_) return Admission::kQueue;
  const bool after_last =
      !has_last_key_ || KeyLess(last_stamp_, last_stream_, last_seq_, stamp, stream, seq);
  if (stamp >= *filter_time_ && after_last) return Admission::kQueue;
  std::ostringstream os;
  if (has_last_key_ && stamp == last_stamp_ && stream == last_stream_ && seq == last_seq_) {
    ++s.duplicates;
    os << "duplicate sample on stream \"" << s.name << "\" at " << stamp << " seq " << seq
       << ": dropped";
  } else if (input && holds_[streams_[stream].input_index].AddSample(stamp, *input).ok()) {
    // The steps before the filter time were taken without it, but the hold extrapolates
    // the steps to come from it: better than dropping the newest thing known. At the
    // filter time itself no step was taken without it (a measurement at that stamp came
    // first, ON_ARRIVAL): the calls are those of the ordered run, so it is not late.
    ++(stamp == *filter_time_ ? s.dispatched : s.late_held);
    return Admission::kTakenByHold;
  } else {
    ++s.late;
    os << "late sample on stream \"" << s.name << "\": stamp " << stamp
       << " is before the filter time " << *filter_time_ << ": dropped";
  }
  *why = Status::Error(os.str());
  return Admission::kRefused;
}

Status MultirateScheduler::AddInput(int stream, Time stamp, uint64_t seq,
                                    const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (stream < 0 || stream >= static_cast<int>(streams_.size()) || !streams_[stream].is_input) {
    return Status::Error("AddInput: " + std::to_string(stream) + " is not an input stream id");
  }
  StreamStats& s = stats_.streams[stream];
  if (value.size() != streams_[stream].dimension || !value.allFinite()) {
    ++s.rejected;
    return Status::Error("input on stream \"" + s.name +
                         "\": wrong dimension or a value that is not finite");
  }
  Status why;
  const Admission admission = Admit(stream, stamp, seq, &value, &why);
  if (admission == Admission::kRefused) return why;
  NoteStamp(stream, stamp);
  if (admission == Admission::kQueue) {
    Event event;
    event.stamp = stamp;
    event.stream = stream;
    event.seq = seq;
    event.value = value;
    heap_.push_back(std::move(event));
    std::push_heap(heap_.begin(), heap_.end(), &Later);
    ++s.accepted;
  }
  Dispatch();
  return Status::Ok();
}

Status MultirateScheduler::AddMeasurement(int stream, LineScan scan) {
  if (stream < 0 || stream >= static_cast<int>(streams_.size()) || streams_[stream].is_input) {
    return Status::Error("AddMeasurement: " + std::to_string(stream) +
                         " is not a measurement stream id");
  }
  StreamStats& s = stats_.streams[stream];
  const Time stamp = scan.stamp;
  Status why;
  if (Admit(stream, stamp, scan.seq, nullptr, &why) != Admission::kQueue) return why;
  if (options_.measurement_release() == SchedulerOptions::ON_ARRIVAL &&
      (!released_until_ || stamp > *released_until_)) {
    released_until_ = stamp;
  }
  Event event;
  event.stamp = stamp;
  event.stream = stream;
  event.seq = scan.seq;
  event.scan = std::make_unique<LineScan>(std::move(scan));
  heap_.push_back(std::move(event));
  std::push_heap(heap_.begin(), heap_.end(), &Later);
  ++s.accepted;
  NoteStamp(stream, stamp);
  Dispatch();
  return Status::Ok();
}

void MultirateScheduler::NoteStamp(int stream, Time stamp) {
  std::optional<Time>& last = stats_.streams[stream].last_stamp;
  if (!last || stamp > *last) last = stamp;
  if (!first_seen_) first_seen_ = stamp;
  if (!newest_seen_ || stamp > *newest_seen_) newest_seen_ = stamp;
}

void MultirateScheduler::AdvanceTo(Time now) {
  if (!newest_seen_ || now > *newest_seen_) newest_seen_ = now;
  Dispatch();
}

void MultirateScheduler::Flush() {
  if (newest_seen_) flushed_until_ = newest_seen_;
  Dispatch();
}

bool MultirateScheduler::Released(Time t, int stream) const {
  if (flushed_until_ && t <= *flushed_until_) return true;
  if (newest_seen_ && t <= *newest_seen_ - max_lag_) return true;
  if (released_until_ && t <= *released_until_ && WatermarksReach(t)) return true;
  if (!options_.streams_in_order() || stats_.streams.empty()) return false;
  // Nothing that sorts before (t, stream) can still come from an in-order stream that has
  // delivered something after it. The sample's own stream has (the sample itself: its next
  // one sorts after it); another stream must have passed t, or reached t with a larger id.
  for (int id = 0; id < static_cast<int>(stats_.streams.size()); ++id) {
    if (id == stream) continue;
    // Up to its watermark a stream has nothing more to say that would change the calls.
    const std::optional<Time>& watermark = streams_[id].watermark;
    if (watermark && *watermark >= t) continue;
    const std::optional<Time>& last = stats_.streams[id].last_stamp;
    if (!last) {
      // Not heard from since the start: waited on only during the grace period.
      const Duration grace = streams_[id].is_input ? unheard_grace_ : unheard_measurement_grace_;
      if (first_seen_ && newest_seen_ && *newest_seen_ - *first_seen_ > grace) continue;
      return false;
    }
    if (*last > t) continue;
    if (*last == t && stream >= 0 && id > stream) continue;
    return false;
  }
  return true;
}

void MultirateScheduler::Dispatch() {
  while (true) {
    const bool has_next = !heap_.empty() && Released(heap_.front().stamp, heap_.front().stream);
    if (filter_time_ && !single_rate_) {
      // At least every Ts: predict to the next period unless an event comes first. A tick
      // before a released event is known to be complete (everything before the event is);
      // otherwise the tick waits for its own release, so that ticks and events interleave
      // the same way for any arrival order.
      const Time tick = *filter_time_ + period_;
      if (has_next ? tick < heap_.front().stamp : Released(tick, /*stream=*/-1)) {
        PredictTo(tick);
        continue;
      }
    }
    if (!has_next) return;
    std::pop_heap(heap_.begin(), heap_.end(), &Later);
    Event event = std::move(heap_.back());
    heap_.pop_back();
    DispatchEvent(event);
  }
}

void MultirateScheduler::DispatchEvent(Event& event) {
  StreamStats& s = stats_.streams[event.stream];
  if (has_last_key_ && event.stamp == last_stamp_ && event.stream == last_stream_ &&
      event.seq == last_seq_) {
    ++s.duplicates;
    return;
  }
  const Stream& stream = streams_[event.stream];
  const bool first = !filter_time_;
  if (first) {
    filter_time_ = event.stamp;
  } else if (!single_rate_ || !stream.is_input) {
    PredictTo(event.stamp);
  }
  has_last_key_ = true;
  last_stamp_ = event.stamp;
  last_stream_ = event.stream;
  last_seq_ = event.seq;
  if (stream.is_input) {
    Hold& hold = holds_[stream.input_index];
    if (hold.AddSample(event.stamp, event.value).ok()) {
      ++s.dispatched;
    } else {
      ++s.rejected;
    }
  } else {
    filter_->Update(event.stream, *event.scan);
    ++stats_.updates;
    ++s.dispatched;
  }
  // Single rate: the input for the next laser period is the one held now.
  if (single_rate_ && (first || !stream.is_input)) SnapshotInputs(event.stamp);
}

void MultirateScheduler::SnapshotInputs(Time at) {
  for (size_t i = 0; i < holds_.size(); ++i) {
    held_[i].status = holds_[i].Evaluate(at, &held_[i].value);
  }
}

void MultirateScheduler::PredictTo(Time to) {
  const Time from = *filter_time_;
  if (to <= from) return;
  if (!single_rate_) SnapshotInputs(from + (to - from) / 2);
  filter_->Predict(from, to, held_);
  ++stats_.predictions;
  stats_.longest_prediction_step = std::max(stats_.longest_prediction_step, to - from);
  filter_time_ = to;
}

}  // namespace mrslam
