# Processes over DDS on loopback; each test its own domain (tests/support/test_domains.h).
add_executable(dds_peer dds_peer.cc)
target_link_libraries(dds_peer PRIVATE mrslam::dds CLI11::CLI11)
mrslam_target_defaults(dds_peer)

mrslam_add_test(dds_two_process_test SOURCES dds_two_process_test.cc
  DEPS mrslam::dds LABELS "integration;dds" TIMEOUT 60)
add_dependencies(dds_two_process_test dds_peer)

# The services as processes. The binaries must be built first.
if(TARGET mrslam-estimator)
  mrslam_add_test(pipeline_test SOURCES pipeline_test.cc
    DEPS mrslam::eval mrslam::map_file mrslam::recording LABELS "integration;dds" TIMEOUT 300)
  add_dependencies(pipeline_test mrslam-acquisition mrslam-line-extractor mrslam-estimator
    mrslam-map-server mrslam-recorder mrslam-pose-listener)
  mrslam_add_test(service_faults_test SOURCES service_faults_test.cc
    DEPS mrslam::dds mrslam::eval LABELS "integration;dds" TIMEOUT 120)
  add_dependencies(service_faults_test mrslam-estimator mrslam-map-server mrslam-acquisition
    mrslam-line-extractor mrslam-recorder)
  mrslam_add_test(deploy_configs_test SOURCES deploy_configs_test.cc
    DEPS mrslam::acquisition_service mrslam::estimator_service mrslam::line_extractor_service
      mrslam::map_server_service mrslam::recorder_service mrslam::web_service mrslam::config
      mrslam::estimator_config
    LABELS "integration")
  mrslam_add_test(live_offline_test SOURCES live_offline_test.cc
    DEPS mrslam::eval mrslam::dds LABELS "integration;dds" TIMEOUT 300)
  add_dependencies(live_offline_test mrslam-acquisition mrslam-line-extractor mrslam-estimator
    mrslam_cli)
  mrslam_add_test(estimator_service_test SOURCES estimator_service_test.cc
    DEPS mrslam::estimator_service mrslam::estimator_config LABELS "integration;dds")
  mrslam_add_test(services_in_process_test SOURCES services_in_process_test.cc
    DEPS mrslam::line_extractor_service mrslam::map_server_service mrslam::recorder_service
      mrslam::acquisition_service LABELS "integration;dds")
  mrslam_add_test(security_test SOURCES security_test.cc
    DEPS mrslam::dds LABELS "integration;dds" TIMEOUT 180)
  add_dependencies(security_test mrslam-acquisition mrslam-line-extractor mrslam-estimator
    mrslam-map-server mrslam-pose-listener dds_peer)
  mrslam_add_test(web_service_test SOURCES web_service_test.cc
    DEPS mrslam::web_service PkgConfig::HTTPLIB nlohmann_json::nlohmann_json LABELS "integration;dds")
  # The live view in headless Chromium, during a run of the services (a script).
  add_test(NAME web_view_browser COMMAND ${PROJECT_SOURCE_DIR}/tests/system/web_view_test.sh
    ${PROJECT_BINARY_DIR}/bin ${PROJECT_BINARY_DIR}/test-artifacts/web_view
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(web_view_browser PROPERTIES LABELS "system" TIMEOUT 180)
  mrslam_add_test(command_line_test SOURCES command_line_test.cc LABELS "integration")
  add_dependencies(command_line_test mrslam-acquisition mrslam-estimator mrslam_cli)
endif()
