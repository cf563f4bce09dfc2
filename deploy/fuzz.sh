#!/usr/bin/env bash
# Coverage-guided fuzzing of the parsers with libFuzzer (Debian's clang, ASan + UBSan): CARMEN
# lines, recording frames, map files, options text (tests/fuzz/fuzz_targets.h). Each target
# runs for --seconds (default 60) from the seeds of tests/fuzz and the inputs kept in
# tests/fuzz/regressions/<target>/; a crash, leak or hang it finds is written there, where
# fuzz_regression_test (ctest, every CI run, under the sanitizers) replays it from then on.
#
#   deploy/fuzz.sh [--seconds S] [--jobs N] [TARGET ...]   (targets: CarmenLines RecordingFrames
#                                                           MapFile OptionsText; default all)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds=60
jobs=$(nproc)
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1") ;;
  esac
  shift
done
[[ ${#targets[@]} -gt 0 ]] || targets=(CarmenLines RecordingFrames MapFile OptionsText)
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seconds takes a whole number" >&2; exit 2; }

deploy/install-deps.sh
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz.sh: installing clang and its runtime (libFuzzer)" >&2
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get install -y --no-install-recommends clang libclang-rt-14-dev >/dev/null
fi

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DMRSLAM_SANITIZE=ON -DMRSLAM_FUZZERS=ON \
  -DMRSLAM_BUILD_SERVICES=OFF -DMRSLAM_BUILD_INTEGRATION_TESTS=OFF \
  -DMRSLAM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j"$jobs" --target fuzz_regression_test \
  $(printf 'fuzz_%s ' "${targets[@]}")

corpus=build-fuzz/fuzz-corpus
MRSLAM_FUZZ_ITERATIONS=0 MRSLAM_FUZZ_WRITE_SEEDS="$corpus" build-fuzz/tests/fuzz/fuzz_regression_test >/dev/null
status=0
for t in "${targets[@]}"; do
  name=$(echo "$t" | sed -E 's/([a-z])([A-Z])/\1_\2/g' | tr 'A-Z' 'a-z')  # CarmenLines -> carmen_lines
  kept=tests/fuzz/regressions/$name
  mkdir -p "$kept" "$corpus/$name"
  echo "== $t for $seconds s (findings go to $kept/)"
  if ! build-fuzz/tests/fuzz/fuzz_$t -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$kept/" -print_final_stats=1 "$corpus/$name" "$kept" 2>&1 |
      grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|ERROR|SUMMARY|artifact"; then
    :
  fi
  [[ ${PIPESTATUS[0]} -eq 0 ]] || status=1
done
[[ $status -eq 0 ]] && echo "fuzz.sh: no finding" || echo "fuzz.sh: findings kept in tests/fuzz/regressions/: fix them, keep the inputs" >&2
exit $status
