#ifndef MRSLAM_COMMON_HOLDS_HOLD_H_
#define MRSLAM_COMMON_HOLDS_HOLD_H_

// An asynchronous hold (PAPER.md 3, Algorithm 3): a shift register of the last n + 1 input
// samples (u_j, t_j), not uniformly spaced, and an extrapolation u(t) for any t >= t_j by
// one of the primitive functions of Table 2 (hold_primitives.h says which reading of each
// primitive we chose). Inputs are vectors: (v, w), wheel speeds, anything of a fixed
// dimension, all held by the same primitive.
//
// This class is thread-compatible. It does no I/O and reads no clock: stamps come in.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/status/status.h"
#include "common/time/time.h"

namespace mrslam {

enum class HoldPrimitive { kZoh, kLagrange, kSpline, kBezier, kTaylor };

enum class TaylorDerivatives { kBackwardDifferences, kInterpolant };

// What a hold answers past its horizon.
enum class BeyondHorizon { kValueAtHorizon, kLastSample, kZero };

// What a hold's answer is.
enum class HoldStatus {
  kEmpty,               // no sample yet: the value is zeros
  kBeforeNewestSample,  // t < t_j: not answered; the value is the newest sample
  kFresh,               // t == t_j: the newest sample itself
  kExtrapolated,        // t_j < t <= t_j + max_horizon: the primitive's extrapolation
  kHorizonExceeded,     // t > t_j + max_horizon: no extrapolation; see BeyondHorizon
};

const char* HoldStatusName(HoldStatus status);

// True for the statuses whose value is a usable input (fresh, extrapolated, or the bounded
// answer past the horizon).
inline bool HoldAnswered(HoldStatus s) {
  return s == HoldStatus::kFresh || s == HoldStatus::kExtrapolated ||
         s == HoldStatus::kHorizonExceeded;
}

struct HoldConfig {
  static constexpr int kMaxOrder = 6;

  HoldPrimitive primitive = HoldPrimitive::kLagrange;
  int order = 1;                                       // 0..kMaxOrder; ZOH uses 0 whatever is set
  Duration max_horizon = Duration::Milliseconds(500);  // > 0; Duration::Max(): unbounded
  BeyondHorizon beyond_horizon = BeyondHorizon::kValueAtHorizon;
  TaylorDerivatives taylor_derivatives = TaylorDerivatives::kBackwardDifferences;

  // Checks the ranges above; the message names the bad field.
  Status Validate() const;
};

class Hold {
 public:
  // Precondition: config.Validate().ok() and dimension >= 1 (checked: a bad configuration
  // is a programming error here; MakeHold in hold_factory.h validates and reports).
  Hold(const HoldConfig& config, int dimension);

  // Shifts a sample into the register (Algorithm 3, "a new sample arrives"). Rejected,
  // with the reason, and the register left unchanged, when the stamp is not newer than
  // the newest sample (stale or duplicate), the dimension is wrong or a value is not
  // finite.
  Status AddSample(Time stamp, const Eigen::Ref<const Eigen::VectorXd>& value);

  // u(t) into `value` (resized to dimension() if needed; no allocation when it already
  // has that size). Returns what the value is (HoldStatus).
  HoldStatus Evaluate(Time t, Eigen::VectorXd* value) const;

  struct Output {
    HoldStatus status;
    Eigen::VectorXd value;
  };
  // Convenience form of Evaluate (allocates the result).
  Output Evaluate(Time t) const;

  // Forgets every sample (e.g. after a long outage, so that old samples do not shape a
  // new extrapolation).
  void Reset() { count_ = 0; }

  const HoldConfig& config() const { return config_; }
  int dimension() const { return static_cast<int>(values_.rows()); }
  // Register length n + 1 (1 for the ZOH).
  int capacity() const { return static_cast<int>(values_.cols()); }
  // Samples held (<= capacity). Until the register is full the hold runs at the highest
  // order its samples allow: degree() = size() - 1.
  int size() const { return count_; }
  int degree() const { return count_ - 1; }
  bool empty() const { return count_ == 0; }
  // Stamp of the newest sample. Precondition: !empty().
  Time newest_stamp() const { return stamps_[0]; }
  // Column l is u_{j-l}, l < size().
  const Eigen::MatrixXd& register_values() const { return values_; }
  // Column k multiplies (t - t_j)^k (seconds), see hold_primitives.h.
  const Eigen::MatrixXd& coefficients() const { return coeffs_; }

 private:
  void UpdateCoefficients();
  void Horner(double tau, Eigen::VectorXd* value) const;

  HoldConfig config_;
  int count_ = 0;
  std::vector<Time> stamps_;  // stamps_[l] = t_{j-l}
  std::vector<double> tau_;   // tau_[l] = t_{j-l} - t_j, s
  Eigen::MatrixXd values_;    // dimension x (n + 1)
  Eigen::MatrixXd coeffs_;    // dimension x (n + 1)
  double max_horizon_s_;      // +inf when unbounded
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HOLDS_HOLD_H_
