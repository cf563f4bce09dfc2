#include <iostream>

#include "services/cli/commands.h"

namespace mrslam::cli {

Command AddVersionCommand(CLI::App& tool) {
  Command command;
  command.app = tool.add_subcommand("version", "Print the version of the mrslam tools");
  command.run = [] {
    std::cout << "mrslam " << MRSLAM_VERSION << "\n";
    return 0;
  };
  return command;
}

}  // namespace mrslam::cli
