#!/usr/bin/env bash
# Latency from a scan's arrival to the updated pose fused at its stamp, and CPU use of each
# service, with the services on loopback and the simulated loop at --rate (default 1x)
# for --seconds of wall time (default 60). --security on|off|both (default off): DDS Security
# (identities from deploy/security/make-keystore.sh); "both" runs without, then with, one
# after the other in the same call, for figures side by side.
#   deploy/latency.sh [--rate X] [--seconds S] [--security on|off|both]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rate=1; seconds=60; domain=44; security=off
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rate) rate="$2"; shift ;;
    --seconds) seconds="$2"; shift ;;
    --security) security="$2"; shift ;;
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
[[ $security != off ]] && deploy/security/make-keystore.sh "$out/keystore" >/dev/null
run_once() {  # run_once on|off
  local secure=$1 s name
  enclave() {  # enclave SERVICE: its --set with security on, nothing off
    [[ $secure == on ]] &&
      echo "--set=dds.security.enclave=\"$(deploy/security/enclave.sh "$out/keystore" "$1")\""
    return 0
  }
  echo "== DDS Security $secure"
  pids=()
  for s in "mrslam-map-server --config deploy/config/map_server.pbtxt --map $out/map.lmap" \
           "mrslam-recorder --config deploy/config/recorder.pbtxt --out $out/run.rec" \
           "mrslam-line-extractor --config deploy/config/line_extractor.pbtxt" \
           "mrslam-estimator --config deploy/config/estimator.pbtxt"; do
    name=${s%% *}
    # shellcheck disable=SC2046,SC2086
    build/bin/$s --domain $domain $(enclave "$name") >"$out/$name.$secure.log" 2>&1 &
    pids+=($!)
  done
  sleep 1
  # shellcheck disable=SC2046
  build/bin/mrslam-acquisition --config deploy/config/acquisition.pbtxt --domain $domain \
    $(enclave mrslam-acquisition) sim --rate "$rate" --set min_scan_readers=3 \
    >"$out/mrslam-acquisition.$secure.log" 2>&1 &
  pids+=($!)
  local probe_enclave=()
  [[ $secure == on ]] && probe_enclave=("$(deploy/security/enclave.sh "$out/keystore" recorder)")
  build/bench/pipeline_latency_probe $domain "$seconds" "${probe_enclave[@]}"
  echo "CPU use over the run (% of one core):"
  for p in "${pids[@]}"; do
    ps -o pid=,pcpu=,comm= -p "$p" 2>/dev/null || true
  done
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
  done
  pids=()
}
case $security in
  on|off) run_once "$security" ;;
  both) run_once off; run_once on ;;
  *) echo "latency.sh: --security on|off|both, got $security" >&2; exit 2 ;;
esac
