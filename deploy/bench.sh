#!/usr/bin/env bash
# Builds and runs every benchmark (ctest label "bench"; not part of deploy/test.sh), with
# repetitions so that medians are reported. JSON results go to out/bench/.
#   deploy/bench.sh [FILTER]    FILTER: a regex on benchmark program names
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deploy/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)"
mkdir -p out/bench
for bench in build/bench/*; do
  name=$(basename "$bench")
  [[ -x "$bench" && "$name" =~ ${1:-.} ]] || continue
  echo "== $name"
  "$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="out/bench/$name.json" --benchmark_out_format=json
done
