#!/usr/bin/env bash
# The test command (README quickstart, second command; .ci/run calls it and nothing else):
# installs the Debian packages, configures, builds the libraries, services, integration and
# system tests and benchmarks (so they keep compiling) and runs those tests; then builds the
# libraries and unit tests with AddressSanitizer + UndefinedBehaviorSanitizer and runs the
# unit tests there. Each test is compiled and run once (compiling the unit tests in both
# builds took CI to 29.5 min of its 30 on a slow two-core machine). --no-sanitize: one
# plain build with every test, unit tests included. Between the two, where Docker can
# start (root, a dockerd that starts), deploy/compose-test.sh builds the image and runs
# docker/docker-compose.yml for real (elsewhere it says why not and is skipped; a failure
# where Docker runs fails the test). --no-compose leaves it out.
#
#   deploy/test.sh [--no-sanitize] [--no-compose] [--jobs N]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

sanitize=1
compose=1
jobs=$(nproc)
while [[ $# -gt 0 ]]; do
  case "$1" in
    --no-sanitize) sanitize=0 ;;
    --no-compose) compose=0 ;;
    --jobs) jobs="$2"; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "test.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done

start=$(date +%s)
deploy/install-deps.sh --tests
# The public logs: MRSLAM_DATASETS_DIR, else ../shared/datasets (tests/CMakeLists.txt).
logs=${MRSLAM_DATASETS_DIR:-../shared/datasets}
[[ -f "$logs/mit-csail.clf" ]] || echo "== no robot logs in $logs: the tests that need them" \
  "skip; deploy/fetch-datasets.sh DIR fetches them, then MRSLAM_DATASETS_DIR=DIR"

unit_here=$(( 1 - sanitize ))  # the unit tests: in build-asan/ unless --no-sanitize
# -g1: line tables only, enough for file:line in backtraces and sanitizer reports, and a
# quarter less compile time than -g on the Eigen-heavy files.
echo "== configure and build (build/)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMRSLAM_WERROR=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DMRSLAM_BUILD_UNIT_TESTS=$unit_here -DMRSLAM_BUILD_INTEGRATION_TESTS=ON >/dev/null
cmake --build build -j"$jobs"
echo "== ctest (all but the benchmarks$([[ $unit_here -eq 1 ]] || echo ', the unit tests'))"
ctest --test-dir build -LE bench -j"$jobs" --output-on-failure --timeout 300

if [[ $compose -eq 1 ]]; then
  # After ctest, not beside it: the image build takes both cores.
  echo "== docker compose: the two-robot rig in containers (deploy/compose-test.sh)"
  compose_rc=0
  deploy/compose-test.sh || compose_rc=$?
  if [[ $compose_rc -eq 77 ]]; then
    echo "== compose test skipped: Docker cannot run here (the SKIP line above says why)"
  elif [[ $compose_rc -ne 0 ]]; then
    echo "== compose test failed (exit $compose_rc)"
    exit "$compose_rc"
  fi
fi

if [[ $sanitize -eq 1 ]]; then
  # The unit tests cover every library the services are made of; the services themselves
  # are exercised by the integration tests above.
  echo "== ASan + UBSan build of the libraries and unit tests (build-asan/)"
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DMRSLAM_SANITIZE=ON -DMRSLAM_BUILD_BENCHMARKS=OFF -DMRSLAM_BUILD_SERVICES=OFF \
    -DMRSLAM_BUILD_UNIT_TESTS=ON -DMRSLAM_BUILD_INTEGRATION_TESTS=OFF -DMRSLAM_WERROR=ON >/dev/null
  cmake --build build-asan -j"$jobs"
  echo "== ctest -L unit under sanitizers"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -L unit -j"$jobs" --output-on-failure --timeout 600
fi
echo "== deploy/test.sh passed in $(( $(date +%s) - start )) s"
