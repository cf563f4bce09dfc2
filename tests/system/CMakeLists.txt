# The two-host rig in network namespaces (root only; skipped with a reason otherwise).
foreach(variant multicast unicast kill two)
  add_test(NAME rig_${variant} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_test.sh ${variant}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(rig_${variant} PROPERTIES LABELS "system" TIMEOUT 180 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 ENVIRONMENT "MRSLAM_BIN=${PROJECT_BINARY_DIR}/bin")
endforeach()

add_test(NAME docker_compose_consistency COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docker_compose_consistency PROPERTIES LABELS "system" TIMEOUT 30)

# deploy/fetch-datasets.sh from the local copy of the logs, and a test without them.
add_test(NAME fetch_datasets COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fetch_datasets_test.sh
  ${MRSLAM_DATASETS_DIR} $<TARGET_FILE:command_line_test>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fetch_datasets PROPERTIES LABELS "system" TIMEOUT 60 SKIP_RETURN_CODE 77)

# deploy/eval-suite.sh on two generated worlds, offline and through the services.
add_test(NAME eval_suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eval_suite_test.sh
  ${PROJECT_BINARY_DIR}/bin 158 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eval_suite PROPERTIES LABELS "system" TIMEOUT 240)

# deploy/multirate-study.sh on one generated world, both modes, offline and through the services.
add_test(NAME multirate_study COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multirate_study_test.sh
  ${PROJECT_BINARY_DIR}/bin 159 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(multirate_study PROPERTIES LABELS "system" TIMEOUT 240)

# deploy/protocol.sh (choosing a setting): every branch of its rule on a stand-in mrslam,
# then once on the real binary.
add_test(NAME protocol COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/protocol_test.sh ${PROJECT_BINARY_DIR}/bin
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(protocol PROPERTIES LABELS "system" TIMEOUT 180)
