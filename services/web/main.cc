// mrslam-web [--listen HOST:PORT]: the base station's live view (services/web/).
#include "services/common/run_service.h"
#include "services/web/web_service.h"

int main(int argc, char** argv) {
  std::string listen;
  return mrslam::RunService<mrslam::WebService, mrslam::WebOptions>(
      "mrslam-web",
      "Serves the live view of every robot's map, pose, scan and every service's health",
      argc, argv,
      [&](CLI::App& app) {
        app.add_option("--listen", listen, "HOST:PORT to serve on (overrides listen)");
      },
      [&](mrslam::WebOptions* options, const mrslam::ServiceFlags&) {
        if (!listen.empty()) options->set_listen(listen);
        std::string host;
        int port = 0;
        return mrslam::ParseListenAddress(options->listen(), &host, &port);
      });
}
