# The DDS topic types: the public contract for other DDS applications. idlc emits C; the
# generated C is compiled once, into mrslam::idl, which everything else links.
set(MRSLAM_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/clock.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/odometry.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/scan.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/pose.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/map.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/health.idl)

# BASE_DIR keeps the folder in the output path (build/idl/idl/scan.h, included as
# "idl/scan.h"), so the generated names cannot collide with other headers.
idlc_generate(TARGET mrslam_idl_generated
  FILES ${MRSLAM_IDL_FILES}
  BASE_DIR ${PROJECT_SOURCE_DIR}
  DEFAULT_EXTENSIBILITY final)

add_library(mrslam_idl STATIC)
add_library(mrslam::idl ALIAS mrslam_idl)
target_link_libraries(mrslam_idl PRIVATE mrslam_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(mrslam_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
