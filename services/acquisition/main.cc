// mrslam-acquisition [SOURCE] [--rate X]: publishes a simulated run, a CARMEN log or a
// recording on DDS at each sensor's own times (services/acquisition/).
#include "services/acquisition/acquisition_service.h"
#include "services/common/run_service.h"

int main(int argc, char** argv) {
  std::string source;
  double rate = -1;
  return mrslam::RunService<mrslam::AcquisitionService, mrslam::AcquisitionOptions>(
      "mrslam-acquisition",
      "Publishes odometry, gyro, scans and the data clock from sim, carmen:FILE or "
      "recording:FILE",
      argc, argv,
      [&](CLI::App& app) {
        app.add_option("source", source, "sim (default), carmen:FILE or recording:FILE");
        app.add_option("--rate", rate, "data seconds per real second (0: as fast as possible)")
            ->check(CLI::Range(0.0, 1000.0));
      },
      [&](mrslam::AcquisitionOptions* options) {
        if (!source.empty()) options->set_source(source);
        if (rate >= 0) options->set_rate(rate);
        return mrslam::Status::Ok();
      });
}
