# `mrslam`, the offline tool: one <name>_command.cc per subcommand (listed in main.cc).
mrslam_add_executable(mrslam_cli OUTPUT_NAME mrslam
  SOURCES
    main.cc
    convert_command.cc
    eval_command.cc
    holds_command.cc
    lines_command.cc
    plot_command.cc
    sim_command.cc
    slam_command.cc
    version_command.cc
  DEPS
    CLI11::CLI11
    mrslam::carmen mrslam::carmen_writer mrslam::config mrslam::eval mrslam::fusion
    mrslam::holds mrslam::lines mrslam::map_file mrslam::motion mrslam::plot mrslam::pose
    mrslam::recording mrslam::sim mrslam::slam mrslam::estimator mrslam::estimator_config
    mrslam::sensor_log mrslam::number_flag)
target_include_directories(mrslam_cli PRIVATE ${PROJECT_SOURCE_DIR})
# The bundled scenarios are found in the source tree, in $MRSLAM_SCENARIOS_DIR or where
# they are installed.
target_compile_definitions(mrslam_cli PRIVATE
  MRSLAM_VERSION="${PROJECT_VERSION}"
  MRSLAM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  MRSLAM_SCENARIOS_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/mrslam/scenarios")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/scenarios/ DESTINATION share/mrslam/scenarios
  FILES_MATCHING PATTERN "*.pbtxt")
