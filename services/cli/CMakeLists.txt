mrslam_add_executable(mrslam_cli OUTPUT_NAME mrslam
  SOURCES
    main.cc
    version_command.cc
  DEPS CLI11::CLI11)
target_include_directories(mrslam_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(mrslam_cli PRIVATE MRSLAM_VERSION="${PROJECT_VERSION}")
