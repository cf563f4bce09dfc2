// mrslam-map-server: keeps, saves and serves the line map (services/map_server/).
#include "services/common/run_service.h"
#include "services/map_server/map_server_service.h"

int main(int argc, char** argv) {
  std::string map_file, svg_file, mode;
  int svg_every = -1;
  return mrslam::RunService<mrslam::MapServerService, mrslam::MapServerOptions>(
      "mrslam-map-server", "Keeps, saves and serves the line map on mrslam/map", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--map", map_file, "map file to load, save (mapping) or serve");
        app.add_option("--mode", mode, "mapping or localization")
            ->check(CLI::IsMember({"mapping", "localization"}));
        app.add_option("--svg", svg_file, "write an SVG of the map here");
        app.add_option("--svg-every", svg_every, "SVG every N versions (0: on shutdown only)")
            ->check(CLI::NonNegativeNumber);
      },
      [&](mrslam::MapServerOptions* options, const mrslam::ServiceFlags&) {
        if (!map_file.empty()) options->set_map_file(map_file);
        if (!svg_file.empty()) options->set_svg_file(svg_file);
        if (svg_every >= 0) options->set_svg_every(svg_every);
        if (mode == "localization") options->set_mode(mrslam::MapServerOptions::LOCALIZATION);
        if (mode == "mapping") options->set_mode(mrslam::MapServerOptions::MAPPING);
        return mrslam::Status::Ok();
      });
}
