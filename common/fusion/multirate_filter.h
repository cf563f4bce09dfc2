#ifndef MRSLAM_COMMON_FUSION_MULTIRATE_FILTER_H_
#define MRSLAM_COMMON_FUSION_MULTIRATE_FILTER_H_

// The interface through which the multirate scheduler (multirate_scheduler.h) drives an
// estimator: FastSLAM 1.0/2.0 and MCL (common/slam), the estimator service, and test
// recorders implement it. The scheduler decides WHEN (data time, stamp order, at least
// every Ts); the filter decides WHAT a prediction and an update do.

#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

#include "common/holds/hold.h"
#include "common/sensor/sensor_data.h"
#include "common/time/time.h"

namespace mrslam {

// One input stream's hold output for a prediction step.
struct HeldInput {
  Eigen::VectorXd value;  // the stream's dimension; zeros when status is kEmpty
  HoldStatus status = HoldStatus::kEmpty;
};

class MultirateFilter {
 public:
  virtual ~MultirateFilter() = default;

  // Advances the state from `from` to `to` (to > from, to - from <= Ts in multirate mode)
  // with each input held constant over the step. `inputs[i]` belongs to the i-th input
  // stream registered with the scheduler; in multirate mode it is the hold evaluated at
  // the step's midpoint (second-order accurate for a smooth input, and the same as the
  // step start for a ZOH). A status other than kFresh/kExtrapolated tells the filter that
  // the input is not being extrapolated (kHorizonExceeded: bounded; kEmpty: no input yet),
  // e.g. to inflate its process noise or report itself degraded.
  // The vector and its values are only valid during the call.
  virtual void Predict(Time from, Time to, const std::vector<HeldInput>& inputs) = 0;

  // Fuses a measurement from measurement stream `stream` (the id AddMeasurementStream
  // returned). The filter has just been predicted to `scan.stamp` (PAPER.md 4: the update
  // is fused at the time the scan was sampled, not when its lines arrived); the first
  // event of a run may be a measurement, with no prediction before it.
  virtual void Update(int stream, const LineScan& scan) = 0;
};

// A MultirateFilter made of two callables, for tools and tests that need no class.
// An empty callable is not called.
class CallbackFilter : public MultirateFilter {
 public:
  using PredictFn = std::function<void(Time from, Time to, const std::vector<HeldInput>&)>;
  using UpdateFn = std::function<void(int stream, const LineScan&)>;
  CallbackFilter(PredictFn predict, UpdateFn update)
      : predict_(std::move(predict)), update_(std::move(update)) {}
  void Predict(Time from, Time to, const std::vector<HeldInput>& inputs) override {
    if (predict_) predict_(from, to, inputs);
  }
  void Update(int stream, const LineScan& scan) override {
    if (update_) update_(stream, scan);
  }

 private:
  PredictFn predict_;
  UpdateFn update_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_FUSION_MULTIRATE_FILTER_H_
