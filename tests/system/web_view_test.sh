#!/usr/bin/env bash
# The live view in a real browser: the simulated wheelchair's services and mrslam-web on
# loopback (DDS domain 156, tests/support/test_domains.h), headless Chromium driven by
# puppeteer-core (tests/system/web_view/web_view_check.mjs) opens the page, checks that the
# map's lines are drawn and the pose moves, kills the line extractor and checks that its
# health entry turns red within the view's health deadline, and keeps a screenshot.
#   tests/system/web_view_test.sh BIN_DIR ARTIFACT_DIR
# Needs node/npm (puppeteer-core is installed from the npm registry into ARTIFACT_DIR once)
# and /usr/bin/chromium (deploy/install-deps.sh --tests installs both).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
bin=$(realpath "$1")
artifacts=$(realpath -m "$2")
domain=156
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
start() {  # start NAME ARGS...: the service's PID is in $started
  local name=$1; shift
  "$bin/$name" --domain "$domain" --set "dds.cyclone_config=\"$cfg\"" "$@" \
    >"$artifacts/logs/$name.log" 2>&1 &
  started=$!
  pids+=("$started")
}
start mrslam-web --config deploy/config/web.pbtxt --listen 127.0.0.1:0
start mrslam-map-server --config deploy/config/map_server.pbtxt \
  --map "$artifacts/map.lmap" --svg "$artifacts/map.svg"
rm -f "$artifacts/map.lmap"
start mrslam-line-extractor --config deploy/config/line_extractor.pbtxt
extractor=$started
start mrslam-estimator --config deploy/config/estimator.pbtxt
start mrslam-acquisition --config deploy/config/acquisition.pbtxt sim --rate 4

port=""
for _ in $(seq 100); do
  port=$(grep -o 'live view at http://127.0.0.1:[0-9]*' "$artifacts/logs/mrslam-web.log" 2>/dev/null |
    grep -o '[0-9]*$')
  [[ -n $port ]] && break
  sleep 0.1
done
[[ -n $port ]] || { echo "FAIL: mrslam-web did not say where it serves"; cat "$artifacts/logs/mrslam-web.log"; exit 1; }
echo "ok: mrslam-web serves on 127.0.0.1:$port"

node "$driver/web_view_check.mjs" "http://127.0.0.1:$port/" "$extractor" \
  mrslam-line-extractor "$artifacts/web_view.png" 4 wheelchair
rc=$?
[[ $rc -eq 0 ]] || tail -n 5 "$artifacts"/logs/*.log
exit $rc
