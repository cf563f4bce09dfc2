#ifndef MRSLAM_COMMON_FUSION_MULTIRATE_SCHEDULER_H_
#define MRSLAM_COMMON_FUSION_MULTIRATE_SCHEDULER_H_

// The multirate scheduler: the timing rules of PAPER.md 4 as a pure class over a
// MultirateFilter (multirate_filter.h). Several streams, each at its own rate and jitter,
// are merged into stamp order (the model is Cartographer's OrderedMultiQueue), and:
//
// - inputs (odometry (v, w), gyro yaw rate) go into one asynchronous hold per stream
//   (Algorithm 3); the filter is predicted to each input's stamp before the hold takes
//   the new sample, so every step uses the extrapolation that was valid during it;
// - in data time the filter is predicted at least every Ts (prediction_period_s), through
//   the holds, even when no input comes (the holds bound their extrapolation);
// - on a measurement, the filter is predicted to the measurement's own stamp, then
//   updated.
//
// Ordering. Samples are dispatched in the order of the key (stamp, stream id, seq). A
// sample waits until its key is "released": some sample (or AdvanceTo clock tick) newer
// than its stamp + max_lag has been seen, or, with streams_in_order, every other stream
// has delivered a sample after it in key order (its own stream is in order, so it never
// waits for its own next sample; a stream not heard from at all is waited on only for
// unheard_stream_grace_s after the first sample, unheard_measurement_grace_s for a
// measurement stream). Given the same samples, the calls on the filter
// are the same whatever the arrival interleaving, as long as no sample arrives after its stamp was
// released (within the lag window).
//
// measurement_release ON_ARRIVAL (live): a measurement releases everything up to its own
// stamp as it arrives, so it is fused at once, the inputs extrapolated by their holds to
// its stamp, instead of waiting for every input to pass it; only an input whose samples
// are stamped before they are known (SetWatermark) is waited for, up to the stamp. With
// samples in stamp order this gives the same calls as WHEN_ORDERED.
//
// Late-sample policy. A sample whose key is not after the last dispatched one (the filter
// has already passed its stamp) cannot be fused: no history is kept for re-fusion (a late
// scan would need the particle set as it was at the scan's stamp). A late measurement is
// refused with a Status that says so and counted in stats().streams[id].late. A late input
// still enters its hold if it is newer than the hold's newest sample (counted as
// late_held): the steps already taken are not redone, the steps to come extrapolate from
// it. (An input stamped at the filter time itself, behind a measurement of that stamp
// fused ON_ARRIVAL, missed no step: it enters its hold and is not counted late.) A sample after the
// filter time that arrives after its stamp was released is still fused, in order. Duplicates (same
// key) are dropped and counted.
//
// No I/O, no clock: data time comes in with the samples and AdvanceTo. This class is
// thread-compatible; the filter is called synchronously from Add*/AdvanceTo/Flush.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/fusion/multirate_filter.h"
#include "common/fusion/scheduler_options.pb.h"
#include "common/holds/hold.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

class MultirateScheduler {
 public:
  // Largest input dimension (the queued samples are stored without allocation).
  static constexpr int kMaxInputDimension = 8;

  struct StreamStats {
    std::string name;
    bool is_input = false;
    uint64_t accepted = 0;    // queued
    uint64_t dispatched = 0;  // given to the hold or the filter
    uint64_t late = 0;        // dropped: the filter had passed its stamp
    uint64_t late_held = 0;   // an input after the filter passed its stamp: hold only
    uint64_t duplicates = 0;  // dropped: same (stamp, seq) as one already taken
    uint64_t rejected = 0;    // refused: bad dimension, not finite, rejected by the hold
    std::optional<Time> last_stamp;
  };
  struct Stats {
    std::vector<StreamStats> streams;  // by stream id
    uint64_t predictions = 0;
    uint64_t updates = 0;
    Duration longest_prediction_step = Duration::Zero();
  };

  // Precondition: `filter` outlives the scheduler. Validates the options.
  static std::optional<MultirateScheduler> Create(const SchedulerOptions& options,
                                                  MultirateFilter* filter, Status* status);

  // Register the streams before the first sample. Ids are 0, 1, ... in registration order
  // over both kinds; inputs are also numbered among themselves (the order of
  // MultirateFilter::Predict's inputs). An input stream uses SchedulerOptions.input_hold
  // unless `hold` is given. Returns the stream id, or nullopt with the reason.
  std::optional<int> AddInputStream(const std::string& name, int dimension, Status* status,
                                    const HoldOptions* hold = nullptr);
  std::optional<int> AddMeasurementStream(const std::string& name, Status* status);
  // Replaces the hold of input stream `stream` before its first sample (an estimator
  // that decides how to treat an input by what its first sample carries). An error when
  // the stream is not an input, has had a sample, or the options are invalid.
  Status SetInputHold(int stream, const HoldOptions& hold);
  // Raises max_lag_s (never lowers it): for an input whose samples are known only some
  // time after their stamp (a pose increment, at the end of its interval).
  void RaiseMaxLag(Duration lag);
  // Input stream `stream` will deliver no sample stamped before `until` (its watermark).
  // For an input whose samples are stamped before they can be known (a velocity from a
  // pose increment, stamped at the start or the middle of its interval, known at its
  // end): once a stream has a watermark, an ON_ARRIVAL measurement also waits for it to
  // reach the measurement's stamp, and the in-order rule counts the stream as passed up to
  // it. The calls stay those of the ordered run: a sample stamped at the watermark itself
  // only enters the hold (filter_time), as no step ends before it. Never moves back.
  void SetWatermark(int stream, Time until);
  Duration max_lag() const { return max_lag_; }

  // Queue one sample and dispatch whatever is released. The Status says why a sample was
  // not taken (late, duplicate, unknown stream, wrong kind or dimension, not finite).
  Status AddInput(int stream, Time stamp, uint64_t seq,
                  const Eigen::Ref<const Eigen::VectorXd>& value);
  Status AddMeasurement(int stream, LineScan scan);  // key (scan.stamp, stream, scan.seq)

  // Data time has reached `now` (mrslam/clock in replay and simulation, the system clock
  // live): releases what waited for it and lets the Ts predictions go on when no sensor
  // speaks. Never moves data time back.
  void AdvanceTo(Time now);

  // End of data: dispatch everything queued, in order (predicting every Ts between).
  void Flush();

  // Data time the filter has been predicted to (nullopt before the first dispatch).
  std::optional<Time> filter_time() const { return filter_time_; }
  // Samples queued, waiting for their release.
  size_t queued() const { return heap_.size(); }
  const Stats& stats() const { return stats_; }
  const SchedulerOptions& options() const { return options_; }
  // The hold of input stream `stream` (its stream id). Precondition: an input stream.
  const Hold& hold(int stream) const;

 private:
  using InputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxInputDimension, 1>;
  struct Event {
    Time stamp;
    int stream = 0;
    uint64_t seq = 0;
    InputVector value;
    std::unique_ptr<LineScan> scan;
  };
  struct Stream {
    bool is_input = false;
    int input_index = -1;
    int dimension = 0;
    std::optional<Time> watermark;  // SetWatermark
  };
  // Orders the heap so that the smallest key is on top.
  static bool Later(const Event& a, const Event& b);
  static bool KeyLess(Time s1, int id1, uint64_t q1, Time s2, int id2, uint64_t q2);

  MultirateScheduler(const SchedulerOptions& options, MultirateFilter* filter);
  enum class Admission { kQueue, kTakenByHold, kRefused };
  // Whether a sample is queued, or, being late, taken by its hold (an input, `input` given)
  // or refused with the reason in `why`.
  Admission Admit(int stream, Time stamp, uint64_t seq,
                  const Eigen::Ref<const Eigen::VectorXd>* input, Status* why);
  // Whether everything that sorts before (t, stream) is known; stream -1 for a Ts tick at t.
  bool Released(Time t, int stream) const;
  // Whether every input stream with a watermark has reached t.
  bool WatermarksReach(Time t) const;
  // A sample of `stream` at `stamp` was taken: the stream's newest stamp and data time.
  void NoteStamp(int stream, Time stamp);
  void Dispatch();
  void DispatchEvent(Event& event);
  void PredictTo(Time to);
  void SnapshotInputs(Time at);

  SchedulerOptions options_;
  MultirateFilter* filter_;
  bool single_rate_;
  Duration period_;
  Duration max_lag_;
  Duration unheard_grace_;
  Duration unheard_measurement_grace_;
  std::vector<Stream> streams_;
  std::vector<Hold> holds_;  // by input index
  std::vector<HeldInput> held_;
  std::vector<Event> heap_;
  std::optional<Time> newest_seen_;
  std::optional<Time> first_seen_;  // stamp of the first sample
  std::optional<Time> flushed_until_;
  std::optional<Time> released_until_;  // ON_ARRIVAL: the newest measurement's stamp
  std::optional<Time> filter_time_;
  bool has_last_key_ = false;
  Time last_stamp_;
  int last_stream_ = 0;
  uint64_t last_seq_ = 0;
  Stats stats_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_FUSION_MULTIRATE_SCHEDULER_H_
