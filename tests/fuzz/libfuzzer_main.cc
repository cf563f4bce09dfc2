// One libFuzzer program per target (deploy/fuzz.sh): MRSLAM_FUZZ_TARGET names it.
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mrslam::fuzz::MRSLAM_FUZZ_TARGET(data, size);
}
