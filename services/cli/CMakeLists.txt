mrslam_add_executable(mrslam_cli OUTPUT_NAME mrslam
  SOURCES
    main.cc
    version_command.cc
  DEPS CLI11::CLI11)
target_include_directories(mrslam_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(mrslam_cli PRIVATE MRSLAM_VERSION="${PROJECT_VERSION}")
# slam engineer: eval, plot and slam subcommands.
target_sources(mrslam_cli PRIVATE eval_command.cc plot_command.cc slam_command.cc)
target_link_libraries(mrslam_cli PRIVATE mrslam::eval mrslam::plot mrslam::slam mrslam::fusion
  mrslam::carmen mrslam::lines mrslam::map_file mrslam::holds mrslam::motion)
# holds engineer: mrslam holds.
target_sources(mrslam_cli PRIVATE holds_command.cc)
target_link_libraries(mrslam_cli PRIVATE mrslam::holds mrslam::motion mrslam::carmen)
# lines engineer: mrslam lines.
target_sources(mrslam_cli PRIVATE lines_command.cc)
target_link_libraries(mrslam_cli PRIVATE mrslam::carmen mrslam::lines mrslam::pose mrslam::config)
# sim engineer: mrslam sim, mrslam convert; the bundled scenarios are found in the source
# tree, in $MRSLAM_SCENARIOS_DIR or where they are installed.
target_sources(mrslam_cli PRIVATE sim_command.cc convert_command.cc)
target_link_libraries(mrslam_cli PRIVATE mrslam::sim mrslam::recording mrslam::carmen_writer
  mrslam::carmen mrslam::map_file mrslam::eval)
target_compile_definitions(mrslam_cli PRIVATE
  MRSLAM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  MRSLAM_SCENARIOS_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/mrslam/scenarios")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/scenarios/ DESTINATION share/mrslam/scenarios
  FILES_MATCHING PATTERN "*.pbtxt")
