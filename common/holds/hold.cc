#include "common/holds/hold.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "common/check/check.h"
#include "common/holds/hold_primitives.h"

namespace mrslam {

const char* HoldStatusName(HoldStatus status) {
  switch (status) {
    case HoldStatus::kEmpty:
      return "empty";
    case HoldStatus::kBeforeNewestSample:
      return "before_newest_sample";
    case HoldStatus::kFresh:
      return "fresh";
    case HoldStatus::kExtrapolated:
      return "extrapolated";
    case HoldStatus::kHorizonExceeded:
      return "horizon_exceeded";
  }
  return "unknown";
}

Status HoldConfig::Validate() const {
  if (order < 0 || order > kMaxOrder) {
    return Status::Error("hold order " + std::to_string(order) + " is outside 0.." +
                         std::to_string(kMaxOrder));
  }
  if (max_horizon <= Duration::Zero()) {
    return Status::Error("hold max_horizon must be greater than 0");
  }
  return Status::Ok();
}

Hold::Hold(const HoldConfig& config, int dimension) : config_(config) {
  MRSLAM_CHECK_MSG(config.Validate().ok(), config.Validate().message().c_str());
  MRSLAM_CHECK(dimension >= 1);
  const int capacity = config.primitive == HoldPrimitive::kZoh ? 1 : config.order + 1;
  stamps_.resize(capacity);
  tau_.assign(capacity, 0.0);
  values_ = Eigen::MatrixXd::Zero(dimension, capacity);
  coeffs_ = Eigen::MatrixXd::Zero(dimension, capacity);
  max_horizon_s_ = config.max_horizon == Duration::Max() ? std::numeric_limits<double>::infinity()
                                                         : config.max_horizon.seconds();
}

Status Hold::AddSample(Time stamp, const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (value.size() != dimension()) {
    return Status::Error("hold sample has dimension " + std::to_string(value.size()) +
                         ", expected " + std::to_string(dimension()));
  }
  if (!value.allFinite()) return Status::Error("hold sample has a value that is not finite");
  if (count_ > 0 && stamp <= stamps_[0]) {
    std::ostringstream os;
    os << "stale hold sample: stamp " << stamp << " is not newer than the newest held sample "
       << stamps_[0];
    return Status::Error(os.str());
  }
  // Algorithm 3: shift the register, newest first.
  const int cap = capacity();
  const int last = count_ < cap ? count_ : cap - 1;
  for (int l = last; l >= 1; --l) {
    stamps_[l] = stamps_[l - 1];
    values_.col(l) = values_.col(l - 1);
  }
  stamps_[0] = stamp;
  values_.col(0) = value;
  if (count_ < cap) ++count_;
  for (int l = 0; l < count_; ++l) tau_[l] = SecondsBetween(stamp, stamps_[l]);
  UpdateCoefficients();
  return Status::Ok();
}

void Hold::UpdateCoefficients() {
  const int degree = count_ - 1;
  switch (config_.primitive) {
    case HoldPrimitive::kZoh:
      ZohCoefficients(values_, &coeffs_);
      return;
    case HoldPrimitive::kLagrange:
      LagrangeCoefficients(tau_.data(), values_, degree, &coeffs_);
      return;
    case HoldPrimitive::kTaylor:
      if (config_.taylor_derivatives == TaylorDerivatives::kInterpolant) {
        LagrangeCoefficients(tau_.data(), values_, degree, &coeffs_);
      } else {
        TaylorBackwardDifferenceCoefficients(tau_.data(), values_, degree, &coeffs_);
      }
      return;
    case HoldPrimitive::kBezier:
      BezierCoefficients(tau_.data(), values_, degree, &coeffs_);
      return;
    case HoldPrimitive::kSpline:
      SplineCoefficients(tau_.data(), values_, degree, &coeffs_);
      return;
  }
}

void Hold::Horner(double tau, Eigen::VectorXd* value) const {
  const int top = count_ - 1;
  *value = coeffs_.col(top);
  for (int k = top - 1; k >= 0; --k) *value = *value * tau + coeffs_.col(k);
}

HoldStatus Hold::Evaluate(Time t, Eigen::VectorXd* value) const {
  if (value->size() != dimension()) value->resize(dimension());
  if (count_ == 0) {
    value->setZero();
    return HoldStatus::kEmpty;
  }
  if (t < stamps_[0]) {
    *value = values_.col(0);
    return HoldStatus::kBeforeNewestSample;
  }
  if (t == stamps_[0]) {
    *value = values_.col(0);
    return HoldStatus::kFresh;
  }
  const double tau = SecondsBetween(stamps_[0], t);
  if (tau <= max_horizon_s_) {
    Horner(tau, value);
    return HoldStatus::kExtrapolated;
  }
  // Bounded extrapolation (PAPER.md 3, ours): past the horizon, stop and say so.
  switch (config_.beyond_horizon) {
    case BeyondHorizon::kValueAtHorizon:
      Horner(max_horizon_s_, value);
      break;
    case BeyondHorizon::kLastSample:
      *value = values_.col(0);
      break;
    case BeyondHorizon::kZero:
      value->setZero();
      break;
  }
  return HoldStatus::kHorizonExceeded;
}

Hold::Output Hold::Evaluate(Time t) const {
  Output out;
  out.status = Evaluate(t, &out.value);
  return out;
}

}  // namespace mrslam
