// mrslam-estimator: multirate FastSLAM 1.0/2.0 or MCL over DDS (services/estimator/).
#include "common/estimator/estimator_config.h"
#include "services/common/run_service.h"
#include "services/estimator/estimator_service.h"

int main(int argc, char** argv) {
  std::string trajectory;
  std::string checkpoint;
  return mrslam::RunService<mrslam::EstimatorService, mrslam::EstimatorServiceOptions>(
      "mrslam-estimator",
      "Multirate asynchronous FastSLAM 1.0/2.0 or MCL: odometry, gyro, lines in; pose, map out",
      argc, argv,
      [&](CLI::App& app) {
        app.add_option("--trajectory", trajectory,
                       "write the filter's whole path (FastSlamOptions.path_estimate) here as it "
                       "goes (every trajectory_period_s, atomically) and on shutdown");
        app.add_option("--checkpoint", checkpoint,
                       "save the estimate here while running; resume from it on start");
      },
      [&](mrslam::EstimatorServiceOptions* options, const mrslam::ServiceFlags& flags) {
        if (!trajectory.empty()) options->set_trajectory_out(trajectory);
        if (!checkpoint.empty()) options->set_checkpoint_file(checkpoint);
        // estimator.fastslam_file: the one copy of the filter's settings (fastslam.pbtxt).
        return mrslam::ResolveFastSlamFile(mrslam::ConfigDirectory(flags.config_file),
                                           options->mutable_estimator());
      });
}
