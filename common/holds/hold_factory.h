#ifndef MRSLAM_COMMON_HOLDS_HOLD_FACTORY_H_
#define MRSLAM_COMMON_HOLDS_HOLD_FACTORY_H_

// Holds from their names (DESIGN.md: `--hold zoh|lagrange1|lagrange2|spline2|bezier2|
// taylor2`, and higher orders such as lagrange3) and from HoldOptions
// (common/holds/hold_options.proto).

#include <optional>
#include <string>
#include <vector>

#include "common/holds/hold.h"
#include "common/holds/hold_options.pb.h"
#include "common/status/status.h"

namespace mrslam {

// Names: "zoh", "foh" (= lagrange1), and "<primitive><order>" with primitive one of
// lagrange, spline, bezier, taylor and order 0..HoldConfig::kMaxOrder ("lagrange0" is a
// ZOH). Sets primitive and order of `config`; leaves its other fields. The error lists
// the valid names.
Status ApplyHoldName(const std::string& name, HoldConfig* config);
Status ApplyHoldName(const std::string& name, HoldOptions* options);

// The canonical name of a primitive and order: "zoh", "lagrange2", ...
std::string HoldName(HoldPrimitive primitive, int order);
inline std::string HoldName(const HoldConfig& c) { return HoldName(c.primitive, c.order); }

// The holds of the article's Figure 3 and the DESIGN.md list, in that order.
std::vector<std::string> StandardHoldNames();

// Validated conversion (limits from the .proto, via common/config).
std::optional<HoldConfig> HoldConfigFromOptions(const HoldOptions& options, Status* status);

// A hold of `dimension` from options, or nullopt with the reason in `status`.
std::optional<Hold> MakeHold(const HoldOptions& options, int dimension, Status* status);
// A hold from a name with the default options otherwise.
std::optional<Hold> MakeHold(const std::string& name, int dimension, Status* status);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_HOLDS_HOLD_FACTORY_H_
