// mrslam-recorder: records mrslam/* topics to a recording (services/recorder/).
#include "services/common/run_service.h"
#include "services/recorder/recorder_service.h"

int main(int argc, char** argv) {
  std::string output;
  std::vector<std::string> topics;
  return mrslam::RunService<mrslam::RecorderService, mrslam::RecorderOptions>(
      "mrslam-recorder", "Records mrslam/* topics to the recording format (.rec)", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--out", output, "recording file (.rec)");
        app.add_option("--topic", topics, "topic to record (repeatable; default all)");
      },
      [&](mrslam::RecorderOptions* options, const mrslam::ServiceFlags&) {
        if (!output.empty()) options->set_output(output);
        for (const std::string& t : topics) options->add_topics(t);
        return mrslam::Status::Ok();
      });
}
