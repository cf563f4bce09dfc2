cmake_minimum_required(VERSION 3.25)
# C is needed: idlc emits C, and without it the generated *_desc symbols do not link.
project(mrslam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MRSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MRSLAM_BUILD_TESTS "Build the unit, integration and system tests" ON)
# deploy/test.sh builds the unit tests only under the sanitizers and the integration tests
# only without them: each compiled once, which keeps CI within its time on two cores.
option(MRSLAM_BUILD_UNIT_TESTS "With MRSLAM_BUILD_TESTS: the unit tests (tests/unit)" ON)
option(MRSLAM_BUILD_INTEGRATION_TESTS
  "With MRSLAM_BUILD_TESTS: the integration and system tests (tests/integration, tests/system)" ON)
option(MRSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
option(MRSLAM_WERROR "Treat warnings in our own code as errors" OFF)
option(MRSLAM_BUILD_SERVICES "Build the services and the mrslam tool (off: libraries and unit tests only)" ON)

if(MRSLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12's -Wmaybe-uninitialized gives false positives inside libstdc++ (std::regex,
  # std::function) under the sanitizers' instrumentation; the regular build keeps it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)  # CMake's FindProtobuf: Debian ships no Protobuf CMake config.
find_package(spdlog REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC32 of recording records
find_package(CLI11 CONFIG REQUIRED)  # command-line parsing for the services and the tool
find_package(OpenSSL REQUIRED)  # DDS Security: a service checks its certificates' dates
# Cyclone's DDS Security plugins: Debian keeps them beside libddsc in libddsc0debian/.
find_file(MRSLAM_DDS_SECURITY_AUTH_PLUGIN libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
        /usr/local/lib /usr/lib
  NO_DEFAULT_PATH)
if(MRSLAM_DDS_SECURITY_AUTH_PLUGIN)
  get_filename_component(MRSLAM_DDS_SECURITY_PLUGIN_DIR ${MRSLAM_DDS_SECURITY_AUTH_PLUGIN} DIRECTORY)
else()
  message(WARNING "Cyclone's DDS Security plugins not found: services need dds.security.plugin_dir")
  set(MRSLAM_DDS_SECURITY_PLUGIN_DIR "")
endif()

# Flags for code we write (generated code is compiled without them).
function(mrslam_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(MRSLAM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# mrslam_add_library(NAME SOURCES ... [PROTOS ...] [DEPS ...] [PRIVATE_DEPS ...])
# Creates the static library mrslam_<NAME> with the alias mrslam::<NAME>. Headers are
# included from the repository root ("common/lines/line_fit.h"); generated Protobuf
# headers from the build root ("common/lines/line_extraction_options.pb.h").
function(mrslam_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PROTOS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target mrslam_${name})
  list(FILTER ARG_SOURCES INCLUDE REGEX "\\.(cc|c|h)$")
  set(compiled ${ARG_SOURCES})
  list(FILTER compiled INCLUDE REGEX "\\.(cc|c)$")
  if(NOT compiled AND NOT ARG_PROTOS)
    # Header-only module.
    add_library(${target} INTERFACE ${ARG_SOURCES})
    add_library(mrslam::${name} ALIAS ${target})
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(mrslam::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  mrslam_target_defaults(${target})
  if(ARG_PROTOS)
    set(protos)
    foreach(proto ${ARG_PROTOS})
      get_filename_component(proto ${proto} ABSOLUTE)
      list(APPEND protos ${proto})
    endforeach()
    # protobuf_generate passes -I${CMAKE_CURRENT_SOURCE_DIR} first, so protoc would name
    # a proto after its own folder ("config/x.proto") while imports name it from the root
    # ("common/config/x.proto"): two names, duplicate symbols. Seen from the root, every
    # proto has one name, its generated header lands at build/<same path>.pb.h, and
    # `import "common/config/validation.proto"` works from anywhere.
    set(CMAKE_CURRENT_SOURCE_DIR ${PROJECT_SOURCE_DIR})
    protobuf_generate(TARGET ${target} LANGUAGE cpp
      IMPORT_DIRS ${PROJECT_SOURCE_DIR}
      PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}
      PROTOS ${protos})
    target_link_libraries(${target} PUBLIC protobuf::libprotobuf)
  endif()
endfunction()

# mrslam_add_executable(NAME SOURCES ... [DEPS ...] [OUTPUT_NAME name])
function(mrslam_add_executable name)
  cmake_parse_arguments(ARG "" "OUTPUT_NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  mrslam_target_defaults(${name})
  if(ARG_OUTPUT_NAME)
    set_target_properties(${name} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
if(MRSLAM_BUILD_SERVICES)
  add_subdirectory(services)
  # A program from outside the project, built with it so that it keeps compiling against the IDL.
  add_subdirectory(examples/c_subscriber)
endif()

if(MRSLAM_BUILD_TESTS OR MRSLAM_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
