#!/usr/bin/env bash
# The live view in a real browser: two simulated wheelchairs (wheelchair1 on the loop,
# wheelchair2 on the lshape run, each with its acquisition, line extractor, estimator and
# map server) and mrslam-web on loopback (DDS domain 156, tests/support/test_domains.h);
# headless Chromium driven by puppeteer-core (tests/system/web_view/web_view_check.mjs)
# opens the page, checks that the map's lines are drawn and both poses move, kills
# wheelchair1's line extractor and checks that its health entry turns red within the
# view's health deadline, and keeps a screenshot (ARTIFACT_DIR/web_view.png).
#   tests/system/web_view_test.sh BIN_DIR ARTIFACT_DIR
# Needs node/npm (puppeteer-core is installed from the npm registry into ARTIFACT_DIR once)
# and /usr/bin/chromium (deploy/install-deps.sh --tests installs both).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
bin=$(realpath "$1")
artifacts=$(realpath -m "$2")
domain=156
rm -rf "$artifacts/logs"
mkdir -p "$artifacts/logs"
for tool in node npm /usr/bin/chromium; do
  command -v "$tool" >/dev/null ||
    { echo "FAIL: $tool missing (deploy/install-deps.sh --tests installs it)"; exit 1; }
done

# puppeteer-core, pinned by the committed lock file, beside a copy of the driver.
driver=$artifacts/driver
mkdir -p "$driver"
cp tests/system/web_view/package.json tests/system/web_view/package-lock.json \
  tests/system/web_view/web_view_check.mjs "$driver/"
if [[ ! -d $driver/node_modules/puppeteer-core ]] ||
   ! cmp -s "$driver/package-lock.json" "$driver/node_modules/.package-lock.json" 2>/dev/null; then
  (cd "$driver" && npm ci --no-audit --no-fund --silent) ||
    { echo "FAIL: npm ci of puppeteer-core"; exit 1; }
fi

pids=()
cleanup() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
cfg="file://$PWD/deploy/cyclonedds/loopback.xml"
n=0
start() {  # start NAME ARGS...: the service's PID is in $started
  local name=$1; shift
  n=$((n + 1))
  "$bin/$name" --domain "$domain" --set "dds.cyclone_config=\"$cfg\"" "$@" \
    >"$artifacts/logs/$n.$name.log" 2>&1 &
  started=$!
  pids+=("$started")
}
start mrslam-web --config deploy/config/web.pbtxt --listen 127.0.0.1:0
for robot in wheelchair1 wheelchair2; do
  id=(--set "dds.robot_id=\"$robot\"")
  rm -f "$artifacts/$robot.lmap"
  start mrslam-map-server "${id[@]}" --config deploy/config/map_server.pbtxt \
    --map "$artifacts/$robot.lmap" --svg "$artifacts/$robot.svg"
  start mrslam-line-extractor "${id[@]}" --config deploy/config/line_extractor.pbtxt
  [[ $robot == wheelchair1 ]] && extractor=$started
  start mrslam-estimator "${id[@]}" --config deploy/config/estimator.pbtxt
done
start mrslam-acquisition --set 'dds.robot_id="wheelchair1"' --config deploy/config/acquisition.pbtxt \
  sim --rate 4
start mrslam-acquisition --set 'dds.robot_id="wheelchair2"' --config deploy/config/acquisition.pbtxt \
  sim --rate 4 --set 'scenario="lshape"'

port=""
for _ in $(seq 100); do
  port=$(grep -o 'live view at http://127.0.0.1:[0-9]*' "$artifacts/logs/1.mrslam-web.log" 2>/dev/null |
    grep -o '[0-9]*$')
  [[ -n $port ]] && break
  sleep 0.1
done
[[ -n $port ]] || { echo "FAIL: mrslam-web did not say where it serves"; cat "$artifacts/logs/1.mrslam-web.log"; exit 1; }
echo "ok: mrslam-web serves on 127.0.0.1:$port"

node "$driver/web_view_check.mjs" "http://127.0.0.1:$port/" "$extractor" \
  mrslam-line-extractor@wheelchair1 "$artifacts/web_view.png" 4 wheelchair1,wheelchair2
rc=$?
[[ $rc -eq 0 ]] || tail -n 5 "$artifacts"/logs/*.log
exit $rc
