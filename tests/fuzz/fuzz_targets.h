#ifndef MRSLAM_TESTS_FUZZ_FUZZ_TARGETS_H_
#define MRSLAM_TESTS_FUZZ_FUZZ_TARGETS_H_

// The parsers that read what a user or a peer hands the project, each as a fuzz target
// with libFuzzer's signature: CARMEN lines, recording frames, map files, options text.
// A target must never crash, hang or trip a sanitizer whatever the bytes; it checks what
// must hold of any input it accepts. Built into `fuzz_regression_test` (every seed and
// regression input, then a bounded seeded mutation loop, under ASan + UBSan in CI) and,
// with clang, into libFuzzer programs (deploy/fuzz.sh).

#include <cstddef>
#include <cstdint>

namespace mrslam::fuzz {

int CarmenLines(const uint8_t* data, size_t size);
int RecordingFrames(const uint8_t* data, size_t size);
int MapFile(const uint8_t* data, size_t size);
int OptionsText(const uint8_t* data, size_t size);

}  // namespace mrslam::fuzz

#endif  // MRSLAM_TESTS_FUZZ_FUZZ_TARGETS_H_
