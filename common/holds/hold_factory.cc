#include "common/holds/hold_factory.h"

#include <cctype>

#include "common/config/options_loader.h"

namespace mrslam {
namespace {

struct PrimitiveName {
  const char* name;
  HoldPrimitive primitive;
};
constexpr PrimitiveName kPrimitiveNames[] = {{"lagrange", HoldPrimitive::kLagrange},
                                             {"spline", HoldPrimitive::kSpline},
                                             {"bezier", HoldPrimitive::kBezier},
                                             {"taylor", HoldPrimitive::kTaylor}};

Status BadName(const std::string& name) {
  return Status::Error("unknown hold \"" + name +
                       "\": expected zoh, foh, or lagrangeN, splineN, bezierN, taylorN with N "
                       "in 0.." +
                       std::to_string(HoldConfig::kMaxOrder) + " (e.g. lagrange2)");
}

HoldOptions::Primitive ToProto(HoldPrimitive p) {
  switch (p) {
    case HoldPrimitive::kZoh:
      return HoldOptions::ZOH;
    case HoldPrimitive::kLagrange:
      return HoldOptions::LAGRANGE;
    case HoldPrimitive::kSpline:
      return HoldOptions::SPLINE;
    case HoldPrimitive::kBezier:
      return HoldOptions::BEZIER;
    case HoldPrimitive::kTaylor:
      return HoldOptions::TAYLOR;
  }
  return HoldOptions::ZOH;
}

HoldPrimitive FromProto(HoldOptions::Primitive p) {
  switch (p) {
    case HoldOptions::ZOH:
      return HoldPrimitive::kZoh;
    case HoldOptions::LAGRANGE:
      return HoldPrimitive::kLagrange;
    case HoldOptions::SPLINE:
      return HoldPrimitive::kSpline;
    case HoldOptions::BEZIER:
      return HoldPrimitive::kBezier;
    case HoldOptions::TAYLOR:
      return HoldPrimitive::kTaylor;
  }
  return HoldPrimitive::kZoh;
}

}  // namespace

Status ApplyHoldName(const std::string& name, HoldConfig* config) {
  if (name == "zoh") {
    config->primitive = HoldPrimitive::kZoh;
    config->order = 0;
    return Status::Ok();
  }
  if (name == "foh") {
    config->primitive = HoldPrimitive::kLagrange;
    config->order = 1;
    return Status::Ok();
  }
  for (const PrimitiveName& p : kPrimitiveNames) {
    const std::string prefix = p.name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 1 || !std::isdigit(static_cast<unsigned char>(digits[0]))) {
      return BadName(name);
    }
    const int order = digits[0] - '0';
    if (order > HoldConfig::kMaxOrder) return BadName(name);
    config->primitive = order == 0 ? HoldPrimitive::kZoh : p.primitive;
    config->order = order;
    return Status::Ok();
  }
  return BadName(name);
}

Status ApplyHoldName(const std::string& name, HoldOptions* options) {
  HoldConfig config;
  Status status = ApplyHoldName(name, &config);
  if (!status.ok()) return status;
  options->set_primitive(ToProto(config.primitive));
  options->set_order(config.order);
  return Status::Ok();
}

std::string HoldName(HoldPrimitive primitive, int order) {
  if (primitive == HoldPrimitive::kZoh || order == 0) return "zoh";
  for (const PrimitiveName& p : kPrimitiveNames) {
    if (p.primitive == primitive) return p.name + std::to_string(order);
  }
  return "zoh";
}

std::vector<std::string> StandardHoldNames() {
  return {"zoh", "lagrange1", "lagrange2", "spline2", "bezier2", "taylor2"};
}

std::optional<HoldConfig> HoldConfigFromOptions(const HoldOptions& options, Status* status) {
  Status checked = CheckOptions(options);
  if (!checked.ok()) {
    if (status) *status = checked;
    return std::nullopt;
  }
  HoldConfig config;
  config.primitive = FromProto(options.primitive());
  config.order = config.primitive == HoldPrimitive::kZoh ? 0 : options.order();
  config.max_horizon = Duration::Seconds(options.max_horizon_s());
  switch (options.beyond_horizon()) {
    case HoldOptions::VALUE_AT_HORIZON:
      config.beyond_horizon = BeyondHorizon::kValueAtHorizon;
      break;
    case HoldOptions::LAST_SAMPLE:
      config.beyond_horizon = BeyondHorizon::kLastSample;
      break;
    case HoldOptions::ZERO:
      config.beyond_horizon = BeyondHorizon::kZero;
      break;
  }
  config.taylor_derivatives = options.taylor_derivatives() == HoldOptions::INTERPOLANT_DERIVATIVES
                                  ? TaylorDerivatives::kInterpolant
                                  : TaylorDerivatives::kBackwardDifferences;
  Status valid = config.Validate();
  if (!valid.ok()) {
    if (status) *status = valid;
    return std::nullopt;
  }
  if (status) *status = Status::Ok();
  return config;
}

std::optional<Hold> MakeHold(const HoldOptions& options, int dimension, Status* status) {
  if (dimension < 1) {
    if (status) *status = Status::Error("hold dimension must be at least 1");
    return std::nullopt;
  }
  std::optional<HoldConfig> config = HoldConfigFromOptions(options, status);
  if (!config) return std::nullopt;
  return Hold(*config, dimension);
}

std::optional<Hold> MakeHold(const std::string& name, int dimension, Status* status) {
  HoldOptions options;
  Status named = ApplyHoldName(name, &options);
  if (!named.ok()) {
    if (status) *status = named;
    return std::nullopt;
  }
  return MakeHold(options, dimension, status);
}

}  // namespace mrslam
