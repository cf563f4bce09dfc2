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
#                         [--kill-each S] [--no-security] [--robots 2]
#
# --robots 2: two wheelchairs and one base station, three namespaces on one bridge (in
# the base station's namespace): wheelchair1 (10.250.0.2, robot_id wheelchair1, the loop
# scenario) and wheelchair2 (10.250.0.4, robot_id wheelchair2, the lshape scenario), each
# with its own acquisition, line extractor and estimator; the base station (10.250.0.3)
# runs one map server and one recorder per robot and one live view for both. Outputs go
# to OUT/wheelchair1/ and OUT/wheelchair2/. (Multicast discovery only; no cut or kill.)
# The live view (mrslam-web) serves on 10.250.0.3:8480 inside the base station's
# namespace; its last state before the services stop is kept in OUT/web_state.json.
#
# `run` sets the rig up, runs the simulated loop to the end, optionally cuts the link
# (ip link set wc0 down) at data-independent wall time S for S seconds, or kills each
# service in turn with SIGKILL every S seconds and restarts it a second later (the
# estimator resumes from its checkpoint, the acquisition where its replay was), stops
# every process cleanly and tears the rig down; outputs and logs go to OUT (default
# out/rig). DDS Security is on: each service authenticates as <service>.<its host> with
# an identity from OUT/keystore (deploy/security/make-keystore.sh); --no-security runs
# without it.
# Needs root (ip netns). RIG_PREFIX (default "") prefixes the namespace names so that
# parallel runs do not collide.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

prefix=${RIG_PREFIX:-}
WC=${prefix}wheelchair
BS=${prefix}basestation
WC_IF=wc0
BS_IF=bs0
WC1=${prefix}wheelchair1
WC2=${prefix}wheelchair2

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

# Two wheelchairs: each its own veth pair to a bridge in the base station's namespace,
# where the base station's address sits on the bridge.
up_two() {
  down 2>/dev/null || true
  ip netns add "$BS"
  ip -n "$BS" link add br0 type bridge
  # No IGMP querier on this link: with snooping the bridge would stop forwarding the
  # discovery multicast once its group entries age out.
  ip -n "$BS" link set br0 type bridge mcast_snooping 0
  ip -n "$BS" addr add 10.250.0.3/29 dev br0
  ip -n "$BS" link set lo up
  ip -n "$BS" link set br0 up multicast on
  ip -n "$BS" route add 224.0.0.0/4 dev br0
  local ns address i=0
  for ns in "$WC1" "$WC2"; do
    i=$((i + 1))
    address=10.250.0.$([[ $i -eq 1 ]] && echo 2 || echo 4)
    ip netns add "$ns"
    ip link add "${prefix}w${i}" type veth peer name "${prefix}b${i}"
    ip link set "${prefix}w${i}" netns "$ns"
    ip link set "${prefix}b${i}" netns "$BS"
    ip -n "$ns" link set "${prefix}w${i}" name "$WC_IF"
    ip -n "$BS" link set "${prefix}b${i}" name "wc$i" master br0
    ip -n "$BS" link set "wc$i" up
    ip -n "$ns" addr add "$address/29" dev "$WC_IF"
    ip -n "$ns" link set lo up
    ip -n "$ns" link set "$WC_IF" up multicast on
    ip -n "$ns" route add 224.0.0.0/4 dev "$WC_IF"
  done
}

down() {
  local ns
  for ns in "$WC" "$BS" "$WC1" "$WC2"; do ip netns del "$ns" 2>/dev/null || true; done
}

run() {
  local rate=10 out=out/rig variant="" cut_at="" cut_for=10 domain=7 kill_every="" security=1
  local robots=1
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --rate) rate="$2"; shift ;;
      --out) out="$2"; shift ;;
      --unicast) variant="-unicast" ;;
      --cut-at) cut_at="$2"; shift ;;
      --cut-for) cut_for="$2"; shift ;;
      --kill-each) kill_every="$2"; shift ;;
      --domain) domain="$2"; shift ;;
      --no-security) security=0 ;;
      --robots) robots="$2"; shift ;;
      *) echo "rig.sh run: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
  done
  case $robots in
    1) ;;
    2) [[ -z $variant && -z $cut_at && -z $kill_every ]] ||
         { echo "rig.sh run: --robots 2 takes no --unicast, --cut-at or --kill-each" >&2; exit 2; } ;;
    *) echo "rig.sh run: --robots is 1 or 2" >&2; exit 2 ;;
  esac
  local bin=${MRSLAM_BIN:-build/bin}
  for b in mrslam-acquisition mrslam-line-extractor mrslam-estimator mrslam-map-server \
           mrslam-recorder mrslam-web; do
    [[ -x $bin/$b ]] || { echo "rig.sh: $bin/$b missing: build first" >&2; exit 1; }
  done
  mkdir -p "$out/logs"
  local outputs=("$out")
  [[ $robots -eq 2 ]] && outputs=("$out/wheelchair1" "$out/wheelchair2")
  local o
  for o in "${outputs[@]}"; do
    mkdir -p "$o"
    rm -f "$o"/map.lmap "$o"/run*.rec "$o"/trajectory.txt "$o"/online.txt \
      "$o"/estimator.checkpoint*
  done
  rm -f "$out"/logs/*.log "$out"/web_state.json
  [[ $security -eq 1 ]] && deploy/security/make-keystore.sh "$out/keystore" >/dev/null
  if [[ $robots -eq 2 ]]; then up_two; else up; fi
  declare -gA pid=() starts=()
  trap 'for p in "${pid[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; down' EXIT
  local wc_cfg="file://$PWD/deploy/cyclonedds/wheelchair$variant.xml"
  local bs_cfg="file://$PWD/deploy/cyclonedds/basestation$variant.xml"
  # start NAME[@ROBOT] [EXTRA ARGS...]: NAME for ROBOT (the two-robot rig) or for the one
  # wheelchair; the first start logs to logs/NAME[.ROBOT].log, a restart to
  # logs/NAME[.ROBOT].2.log, ...
  start() {
    local key=$1; shift
    local name=${key%@*} robot="" host=""
    [[ $key == *@* ]] && robot=${key#*@}
    local ns=$WC cfg=$wc_cfg o=$out
    if [[ -n $robot ]]; then
      o=$out/$robot
      ns=${prefix}$robot host=$robot
      [[ $robot == wheelchair2 ]] && cfg="file://$PWD/deploy/cyclonedds/wheelchair2.xml"
      set -- --set "dds.robot_id=\"$robot\"" "$@"
    fi
    case $name in
      mrslam-map-server|mrslam-recorder|mrslam-web) host="" ;;
    esac
    [[ $security -eq 1 ]] &&
      set -- --set "dds.security.enclave=\"$(deploy/security/enclave.sh "$out/keystore" "$name" $host)\"" "$@"
    case $name in
      mrslam-map-server) ns=$BS cfg=$bs_cfg; set -- --config deploy/config/map_server.pbtxt \
          --map "$o/map.lmap" --svg "$o/map.svg" "$@" ;;
      mrslam-recorder) ns=$BS cfg=$bs_cfg; set -- --config deploy/config/recorder.pbtxt \
          --out "$o/run.rec" "$@" ;;
      mrslam-web) ns=$BS cfg=$bs_cfg; set -- --config deploy/config/web.pbtxt \
          --listen 10.250.0.3:8480 "$@" ;;
      mrslam-line-extractor) set -- --config deploy/config/line_extractor.pbtxt "$@" ;;
      # The checkpoint lets a restarted estimator resume in the same map frame.
      mrslam-estimator) set -- --config deploy/config/estimator.pbtxt \
          --trajectory "$o/trajectory.txt" --checkpoint "$o/estimator.checkpoint" \
          --set "online_trajectory_out=\"$o/online.txt\"" "$@" ;;
      mrslam-acquisition)
        local scenario=loop
        [[ $robot == wheelchair2 ]] && scenario=lshape
        set -- --config deploy/config/acquisition.pbtxt sim --rate "$rate" \
          --set "scenario=\"$scenario\"" --set "truth_out=\"$o/truth.txt\"" "$@" ;;
    esac
    local n=$(( ${starts[$key]:-0} + 1 ))
    starts[$key]=$n
    local log="$out/logs/${key/@/.}.log"
    [[ $n -gt 1 ]] && log="$out/logs/${key/@/.}.$n.log"
    ip netns exec "$ns" "$bin/$name" --domain "$domain" --set "dds.cyclone_config=\"$cfg\"" \
      "$@" >"$log" 2>&1 &
    pid[$key]=$!
  }
  if [[ $robots -eq 2 ]]; then
    local r
    start mrslam-web
    for r in wheelchair1 wheelchair2; do
      for name in mrslam-map-server mrslam-recorder mrslam-line-extractor mrslam-estimator; do
        start "$name@$r"
      done
    done
    sleep 2
    start mrslam-acquisition@wheelchair1
    start mrslam-acquisition@wheelchair2
    wait "${pid[mrslam-acquisition@wheelchair1]}" || true
    wait "${pid[mrslam-acquisition@wheelchair2]}" || true
    sleep 2
    stop_all "$out"
    echo "rig.sh: outputs in $out/wheelchair1/ and $out/wheelchair2/ (map.lmap and run.rec from the base station, trajectory.txt from each wheelchair)"
    return
  fi
  for name in mrslam-map-server mrslam-recorder mrslam-web mrslam-line-extractor mrslam-estimator; do
    start "$name"
  done
  sleep 2
  start mrslam-acquisition
  local replay_start
  replay_start=$(replay_started "$out/logs/mrslam-acquisition.log")
  local offset=0
  if [[ -n "$cut_at" ]]; then
    sleep "$cut_at"
    echo "rig.sh: cutting the link for ${cut_for} s"
    ip -n "$WC" link set "$WC_IF" down
    sleep "$cut_for"
    ip -n "$WC" link set "$WC_IF" up
    ip -n "$WC" route replace 224.0.0.0/4 dev "$WC_IF"
    echo "rig.sh: link restored"
  fi
  if [[ -n "$kill_every" ]]; then
    for name in mrslam-map-server mrslam-recorder mrslam-line-extractor mrslam-estimator \
                mrslam-acquisition; do
      sleep "$kill_every"
      kill -KILL "${pid[$name]}" 2>/dev/null || true
      wait "${pid[$name]}" 2>/dev/null || true
      echo "rig.sh: killed $name (SIGKILL)"
      sleep 1
      local alive=0 others=0 other
      for other in "${!pid[@]}"; do
        [[ $other == "$name" ]] && continue
        others=$((others + 1))
        if kill -0 "${pid[$other]}" 2>/dev/null; then alive=$((alive + 1)); else
          echo "rig.sh: $other stopped while $name was down"; fi
      done
      echo "rig.sh: while $name was down, $alive of $others others kept running"
      if [[ $name == mrslam-acquisition ]]; then
        # Resume the replay where it was, as a sensor driver coming back would: skip the
        # data already published (its data time ran at rate x wall time since it began).
        offset=$(awk -v o="$offset" -v a="$replay_start" -v b="$(date +%s.%N)" -v r="$rate" \
          'BEGIN { printf "%.3f", o + (b - a - 1) * r }')
        start "$name" --start-offset "$offset"
        replay_start=$(replay_started "$out/logs/$name.${starts[$name]}.log")
      else
        start "$name"
      fi
      echo "rig.sh: restarted $name"
    done
  fi
  wait "${pid[mrslam-acquisition]}" || true
  # Let the base station catch up with the last map update before stopping.
  sleep 2
  stop_all "$out"
  echo "rig.sh: outputs in $out/ (map.lmap and run.rec on the base station, trajectory.txt on the wheelchair)"
}

# stop_all OUT: keeps the live view's last state (OUT/web_state.json), then stops every
# service (SIGINT, so each saves what it must) and waits up to 10 s for each.
stop_all() {
  ip netns exec "$BS" curl -s --max-time 5 http://10.250.0.3:8480/api/state >"$1/web_state.json" ||
    echo "rig.sh: the live view did not answer" >&2
  local p
  for p in "${pid[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pid[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  done
  pid=()
}

# replay_started LOG: waits (up to 30 s) for the acquisition to start its replay and prints
# the wall time it did, in s.
replay_started() {
  for _ in $(seq 300); do
    grep -q "replaying .* samples from data time" "$1" 2>/dev/null && break
    sleep 0.1
  done
  date +%s.%N
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  run) shift; run "$@" ;;
  *) sed -n '2,26p' "$0"; exit 2 ;;
esac
