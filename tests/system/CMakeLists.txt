# The two-host rig in network namespaces (root only; skipped with a reason otherwise).
foreach(variant multicast unicast kill)
  add_test(NAME rig_${variant} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_test.sh ${variant}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(rig_${variant} PROPERTIES LABELS "system" TIMEOUT 180 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 ENVIRONMENT "MRSLAM_BIN=${PROJECT_BINARY_DIR}/bin")
endforeach()

add_test(NAME docker_compose_consistency COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docker_compose_consistency PROPERTIES LABELS "system" TIMEOUT 30)
