find_package(PkgConfig REQUIRED)
# GLOBAL: the web service test uses them too.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(nlohmann_json REQUIRED GLOBAL)

# The page's files, compiled in (web_assets.h).
set(web_assets index.html app.js style.css)
list(JOIN web_assets "," web_assets_arg)
set(web_assets_paths ${web_assets})
list(TRANSFORM web_assets_paths PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/assets/)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
          -DASSETS=${web_assets_arg} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/assets
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${web_assets_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the live view's page" VERBATIM)

mrslam_add_library(web_view_state
  SOURCES web_view_state.h web_view_state.cc
  DEPS mrslam::health mrslam::map mrslam::sensor Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mrslam_add_library(web_service
  SOURCES web_service.h web_service.cc web_server.h web_server.cc web_assets.h
          ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
  PROTOS web_options.proto
  DEPS mrslam::service mrslam::dds mrslam::web_view_state
  PRIVATE_DEPS PkgConfig::HTTPLIB)
mrslam_add_executable(mrslam-web SOURCES main.cc DEPS mrslam::web_service)
