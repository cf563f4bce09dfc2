#!/usr/bin/env bash
# Latency from a scan's arrival to the updated pose fused at its stamp, and CPU use of each
# service, with the services on loopback and the simulated loop at --rate (default 1x)
# for --seconds of wall time (default 60).
#   deploy/latency.sh [--rate X] [--seconds S]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rate=1; seconds=60; domain=44
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rate) rate="$2"; shift ;;
    --seconds) seconds="$2"; shift ;;
    *) echo "latency.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
cmake --build build --target mrslam-acquisition mrslam-line-extractor mrslam-estimator \
  mrslam-map-server mrslam-recorder pipeline_latency_probe >/dev/null
out=$(mktemp -d /tmp/latency.XXXXXX)
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
pids=()
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done' EXIT
for s in "mrslam-map-server --config deploy/config/map_server.pbtxt --map $out/map.lmap" \
         "mrslam-recorder --config deploy/config/recorder.pbtxt --out $out/run.rec" \
         "mrslam-line-extractor --config deploy/config/line_extractor.pbtxt" \
         "mrslam-estimator --config deploy/config/estimator.pbtxt"; do
  name=${s%% *}
  build/bin/$s --domain $domain >"$out/$name.log" 2>&1 &
  pids+=($!)
done
sleep 1
build/bin/mrslam-acquisition --config deploy/config/acquisition.pbtxt --domain $domain sim \
  --rate "$rate" --set min_scan_readers=3 >"$out/mrslam-acquisition.log" 2>&1 &
pids+=($!)
build/bench/pipeline_latency_probe $domain "$seconds"
echo "CPU use over the run (% of one core):"
for p in "${pids[@]}"; do
  ps -o pid=,pcpu=,comm= -p "$p" 2>/dev/null || true
done
