#!/usr/bin/env bash
# The main job: the five services and the live view (mrslam-web, its address printed) on
# loopback with the simulated wheelchair's loop run, to the end; then it stops them
# cleanly and leaves in OUT (default out/):
#   map.lmap (line map file), trajectory.txt (the filter's whole path), truth.txt (ground
#   truth), online.txt (poses as published), run.rec (recording of every topic), map.svg
#   (map, trajectory and ground truth), logs/ (one log per service).
#
#   deploy/up.sh [--rate X] [--out DIR] [--scenario NAME] [--domain N] [--no-build]
#                [--no-security] [--web HOST:PORT] [--linger S]
#
# The live view is at http://127.0.0.1:8480/ (--web picks another address; 0.0.0.0:8480
# shows it to other machines); --linger S keeps the services and the view up S seconds
# after the run, to look at the end of it.
#
# DDS Security is on: every service authenticates with its own identity from OUT/keystore
# (made by deploy/security/make-keystore.sh from deploy/security/policy.txt; the CA is
# kept between runs), and every topic is encrypted. --no-security runs without it.
# --rate 1 (default) is real time: the loop run lasts about 4 minutes; --rate 10 takes
# about 25 s. Every process is stopped (by PID) when this script ends, however it ends.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

rate=1
out=out
scenario=loop
domain=42
build=1
security=1
web=127.0.0.1:8480
linger=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rate) rate="$2"; shift ;;
    --out) out="$2"; shift ;;
    --scenario) scenario="$2"; shift ;;
    --domain) domain="$2"; shift ;;
    --no-build) build=0 ;;
    --no-security) security=0 ;;
    --web) web="$2"; shift ;;
    --linger) linger="$2"; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "up.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if [[ $build -eq 1 ]]; then
  deploy/install-deps.sh
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build build -j"$(nproc)" --target mrslam mrslam-acquisition mrslam-line-extractor \
    mrslam-estimator mrslam-map-server mrslam-recorder mrslam-web
fi
bin=build/bin
mkdir -p "$out/logs"
rm -f "$out/map.lmap" "$out/trajectory.txt" "$out/online.txt" "$out/run.rec" "$out/map.svg"

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

if [[ $security -eq 1 ]]; then
  deploy/security/make-keystore.sh "$out/keystore" >/dev/null
fi
identity() {  # identity NAME: the --set naming NAME's enclave (nothing without security)
  [[ $security -eq 1 ]] &&
    echo "--set=dds.security.enclave=\"$(deploy/security/enclave.sh "$out/keystore" "$1")\""
  return 0
}

common=(--domain "$domain")
start() {  # start NAME ARGS...: runs build/bin/NAME in the background, log in $out/logs
  local name=$1; shift
  # shellcheck disable=SC2046  # identity prints one word or none
  "$bin/$name" "${common[@]}" $(identity "$name") "$@" >"$out/logs/$name.log" 2>&1 &
  pids+=($!)
}

echo "up.sh: starting the services on DDS domain $domain (loopback), DDS Security" \
  "$([[ $security -eq 1 ]] && echo "on ($out/keystore)" || echo off)"
start mrslam-map-server --config deploy/config/map_server.pbtxt --map "$out/map.lmap" \
  --svg "$out/map_server.svg"
start mrslam-recorder --config deploy/config/recorder.pbtxt --out "$out/run.rec"
start mrslam-web --config deploy/config/web.pbtxt --listen "$web"
start mrslam-line-extractor --config deploy/config/line_extractor.pbtxt
start mrslam-estimator --config deploy/config/estimator.pbtxt --trajectory "$out/trajectory.txt" \
  --set "online_trajectory_out=\"$out/online.txt\""
sleep 1
if grep -q "live view at" "$out/logs/mrslam-web.log" 2>/dev/null; then
  echo "up.sh: live view at $(grep -o 'http://[^ ]*' "$out/logs/mrslam-web.log" | head -1)"
else
  echo "up.sh: the live view did not start ($out/logs/mrslam-web.log): $(tail -n 1 "$out/logs/mrslam-web.log" 2>/dev/null)" >&2
fi

echo "up.sh: simulated wheelchair, scenario $scenario, rate ${rate}x"
# shellcheck disable=SC2046
"$bin/mrslam-acquisition" "${common[@]}" $(identity mrslam-acquisition) --config deploy/config/acquisition.pbtxt sim \
  --rate "$rate" --set min_scan_readers=2 --set "scenario=\"$scenario\"" --set "truth_out=\"$out/truth.txt\"" \
  2>&1 | tee "$out/logs/mrslam-acquisition.log" | grep -E "simulated|end of the source|error" || true

if [[ $linger != 0 ]]; then
  echo "up.sh: end of the run; the services and the live view stay up ${linger} s"
  sleep "$linger"
fi
echo "up.sh: end of the run; stopping the services"
for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
for pid in "${pids[@]}"; do
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
done
pids=()

"$bin/mrslam" plot --map "$out/map.lmap" --trajectory "$out/trajectory.txt" \
  --title "mrslam: simulated $scenario run" --out "$out/map.svg" >/dev/null 2>&1 ||
  cp "$out/map_server.svg" "$out/map.svg" 2>/dev/null || true

ok=1
for f in map.lmap trajectory.txt run.rec map.svg; do
  [[ -s "$out/$f" ]] || { echo "up.sh: missing $out/$f" >&2; ok=0; }
done
echo "up.sh: results in $out/"
echo "  map         $out/map.lmap"
echo "  trajectory  $out/trajectory.txt ($(wc -l <"$out/trajectory.txt" 2>/dev/null || echo 0) poses)"
echo "  truth       $out/truth.txt"
echo "  recording   $out/run.rec"
echo "  picture     $out/map.svg"
echo "  logs        $out/logs/"
if [[ -s "$out/trajectory.txt" && -s "$out/truth.txt" ]]; then
  "$bin/mrslam" eval --trajectory "$out/trajectory.txt" --truth "$out/truth.txt" 2>/dev/null || true
fi
[[ $ok -eq 1 ]]
