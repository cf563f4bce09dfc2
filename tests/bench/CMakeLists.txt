find_package(benchmark REQUIRED)

# mrslam_add_benchmark(NAME SOURCES ... DEPS ...)
# A Google Benchmark program, built by default, registered with ctest under the label
# "bench" only (deploy/test.sh excludes it; deploy/bench.sh and `ctest -L bench` run it).
function(mrslam_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  target_compile_definitions(${name} PRIVATE
    MRSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MRSLAM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    MRSLAM_DATASETS_DIR="${MRSLAM_DATASETS_DIR}")
  mrslam_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS bench TIMEOUT 900 RUN_SERIAL TRUE)
endfunction()

mrslam_add_benchmark(dds_round_trip_bench SOURCES dds_round_trip_bench.cc DEPS mrslam::dds)
