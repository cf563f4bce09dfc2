#ifndef MRSLAM_COMMON_ESTIMATOR_ESTIMATOR_CONFIG_H_
#define MRSLAM_COMMON_ESTIMATOR_ESTIMATOR_CONFIG_H_

// One copy of the filter's settings for the service and the offline tool: an
// EstimatorOptions may name a FastSlamOptions file (fastslam_file) instead of repeating it.
// deploy/config/estimator.pbtxt names deploy/config/fastslam.pbtxt, which is also what
// `mrslam slam --config` reads for the README's results.

#include <string>

#include "common/estimator/estimator_options.pb.h"
#include "common/status/status.h"

namespace mrslam {

// Fills options->fastslam from the file options->fastslam_file names, the fields already
// set in options->fastslam taking precedence (so a config file or a --set can still change
// one), then clears fastslam_file. A relative path starts at `base_dir`, the directory of
// the file that named it ("" for the working directory). Nothing to do without the field.
Status ResolveFastSlamFile(const std::string& base_dir, EstimatorOptions* options);

// The directory of a config file's path, for ResolveFastSlamFile ("" for a bare name).
std::string ConfigDirectory(const std::string& config_path);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_ESTIMATOR_ESTIMATOR_CONFIG_H_
