#!/usr/bin/env bash
# The two-host rig on one machine: network namespaces `wheelchair` and `basestation`
# joined by a veth pair (wc0 10.250.0.2/29 <-> bs0 10.250.0.3/29, addresses inside the
# namespaces only; the same subnet as docker/docker-compose.yml, whose gateway takes .1).
# Acquisition, line extractor and estimator run on the wheelchair; map
# server and recorder on the base station, each host with its Cyclone config from
# deploy/cyclonedds/ (multicast discovery, or --unicast).
#
#   deploy/rig/rig.sh up | down
#   deploy/rig/rig.sh run [--rate X] [--out DIR] [--unicast] [--cut-at S --cut-for S]
#
# `run` sets the rig up, runs the simulated loop to the end, optionally cuts the link
# (ip link set wc0 down) at data-independent wall time S for S seconds, stops every
# process cleanly and tears the rig down; outputs and logs go to OUT (default out/rig).
# Needs root (ip netns). RIG_PREFIX (default "") prefixes the namespace names so that
# parallel runs do not collide.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

prefix=${RIG_PREFIX:-}
WC=${prefix}wheelchair
BS=${prefix}basestation
WC_IF=wc0
BS_IF=bs0

up() {
  down 2>/dev/null || true
  ip netns add "$WC"
  ip netns add "$BS"
  ip link add "${prefix}wc0" type veth peer name "${prefix}bs0"
  ip link set "${prefix}wc0" netns "$WC"
  ip link set "${prefix}bs0" netns "$BS"
  ip -n "$WC" link set "${prefix}wc0" name "$WC_IF"
  ip -n "$BS" link set "${prefix}bs0" name "$BS_IF"
  ip -n "$WC" addr add 10.250.0.2/29 dev "$WC_IF"
  ip -n "$BS" addr add 10.250.0.3/29 dev "$BS_IF"
  for ns in "$WC" "$BS"; do ip -n "$ns" link set lo up; done
  ip -n "$WC" link set "$WC_IF" up multicast on
  ip -n "$BS" link set "$BS_IF" up multicast on
  # Multicast for discovery stays on the link.
  ip -n "$WC" route add 224.0.0.0/4 dev "$WC_IF"
  ip -n "$BS" route add 224.0.0.0/4 dev "$BS_IF"
}

down() {
  ip netns del "$WC" 2>/dev/null || true
  ip netns del "$BS" 2>/dev/null || true
}

run() {
  local rate=10 out=out/rig variant="" cut_at="" cut_for=10 domain=7
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --rate) rate="$2"; shift ;;
      --out) out="$2"; shift ;;
      --unicast) variant="-unicast" ;;
      --cut-at) cut_at="$2"; shift ;;
      --cut-for) cut_for="$2"; shift ;;
      --domain) domain="$2"; shift ;;
      *) echo "rig.sh run: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
  done
  local bin=${MRSLAM_BIN:-build/bin}
  for b in mrslam-acquisition mrslam-line-extractor mrslam-estimator mrslam-map-server mrslam-recorder; do
    [[ -x $bin/$b ]] || { echo "rig.sh: $bin/$b missing: build first" >&2; exit 1; }
  done
  mkdir -p "$out/logs"
  rm -f "$out"/map.lmap "$out"/run.rec "$out"/trajectory.txt
  up
  local pids=()
  trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; down' EXIT
  local wc_cfg="file://$PWD/deploy/cyclonedds/wheelchair$variant.xml"
  local bs_cfg="file://$PWD/deploy/cyclonedds/basestation$variant.xml"
  start() {  # start NS CONFIG NAME ARGS...
    local ns=$1 cfg=$2 name=$3; shift 3
    ip netns exec "$ns" "$bin/$name" --domain "$domain" --set "dds.cyclone_config=\"$cfg\"" \
      "$@" >"$out/logs/$name.log" 2>&1 &
    pids+=($!)
  }
  start "$BS" "$bs_cfg" mrslam-map-server --config deploy/config/map_server.pbtxt \
    --map "$out/map.lmap" --svg "$out/map.svg"
  start "$BS" "$bs_cfg" mrslam-recorder --config deploy/config/recorder.pbtxt --out "$out/run.rec"
  start "$WC" "$wc_cfg" mrslam-line-extractor --config deploy/config/line_extractor.pbtxt
  start "$WC" "$wc_cfg" mrslam-estimator --config deploy/config/estimator.pbtxt \
    --trajectory "$out/trajectory.txt"
  sleep 2
  ip netns exec "$WC" "$bin/mrslam-acquisition" --domain "$domain" \
    --set "dds.cyclone_config=\"$wc_cfg\"" --config deploy/config/acquisition.pbtxt sim \
    --rate "$rate" --set "truth_out=\"$out/truth.txt\"" >"$out/logs/mrslam-acquisition.log" 2>&1 &
  local acquisition=$!
  pids+=($acquisition)
  if [[ -n "$cut_at" ]]; then
    sleep "$cut_at"
    echo "rig.sh: cutting the link for ${cut_for} s"
    ip -n "$WC" link set "$WC_IF" down
    sleep "$cut_for"
    ip -n "$WC" link set "$WC_IF" up
    ip -n "$WC" route replace 224.0.0.0/4 dev "$WC_IF"
    echo "rig.sh: link restored"
  fi
  wait "$acquisition" || true
  # Let the base station catch up with the last map update before stopping.
  sleep 2
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  done
  pids=()
  echo "rig.sh: outputs in $out/ (map.lmap and run.rec on the base station, trajectory.txt on the wheelchair)"
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  run) shift; run "$@" ;;
  *) sed -n '2,16p' "$0"; exit 2 ;;
esac
