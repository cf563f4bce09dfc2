# The parsers' fuzz targets. Always: fuzz_regression_test (unit label: in CI under ASan +
# UBSan), seeds, kept regressions and a bounded mutation loop. With clang and
# -DMRSLAM_FUZZERS=ON: one libFuzzer program per target (deploy/fuzz.sh).
mrslam_add_library(fuzz_targets SOURCES fuzz_targets.h fuzz_targets.cc
  DEPS mrslam::carmen mrslam::recording mrslam::map_file mrslam::config mrslam::estimator)
mrslam_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cc
  DEPS mrslam::fuzz_targets mrslam::recording mrslam::map_file TIMEOUT 300)

option(MRSLAM_FUZZERS "Build libFuzzer programs of the parsers (needs clang)" OFF)
if(MRSLAM_FUZZERS)
  foreach(target CarmenLines RecordingFrames MapFile OptionsText)
    add_executable(fuzz_${target} libfuzzer_main.cc)
    target_compile_definitions(fuzz_${target} PRIVATE MRSLAM_FUZZ_TARGET=${target})
    target_link_libraries(fuzz_${target} PRIVATE mrslam::fuzz_targets)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
