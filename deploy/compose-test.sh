#!/usr/bin/env bash
# System test of docker/docker-compose.yml: the two-robot rig in containers, run for real.
# Installs Debian's docker.io, docker-compose (v1) and mmdebstrap where missing, starts a
# private dockerd (its own data root, exec root, pidfile and socket; no iptables, no IP
# forwarding, no default bridge: nothing of any other dockerd is touched), makes the base
# image debian:bookworm with mmdebstrap from this machine's apt sources (no registry is
# reached), builds the image (docker/Dockerfile, apt on the host's network), makes the
# keystore (docker/keystore), brings the project up on its own bridge network
# (10.250.0.0/29), waits for both wheelchairs' replays to end and checks, for each robot,
# what tests/system/rig_test.sh checks of the netns rig, that the two robots' outputs stay
# apart, that no container restarted or failed, and that the web view answers; then takes
# everything down (down -v) and stops its dockerd, also on failure.
#
#   deploy/compose-test.sh [--keep]      --keep: keep the outputs and logs on success too
#
# Exit 0: passed; 1: failed (the FAIL: lines say what); 77: Docker cannot run on this
# machine (not root, dockerd would not start, containers cannot start), with the reason.
# MRSLAM_DOCKER_ROOT (default /var/lib/mrslam-docker) is the dockerd's data root, kept
# between runs so that a second run reuses the base image and the layer cache.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.." || exit 1
# Debian's docker CLI: another docker client may sit in /usr/local/bin.
export PATH=/usr/bin:/usr/sbin:/bin:/sbin:$PATH

keep=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --keep) keep=1 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "compose-test.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done

robots=(wheelchair1 wheelchair2)
compose_file=docker/docker-compose.yml
data_root=${MRSLAM_DOCKER_ROOT:-/var/lib/mrslam-docker}
project=mrslamtest$$
start_all=$(date +%s)
stage_start=$start_all
stage_name=""
timings=()
# stage NAME: ends the previous stage (its time is printed and kept for the summary).
stage() {
  local now
  now=$(date +%s)
  if [[ -n $stage_name ]]; then
    echo "== $stage_name: $((now - stage_start)) s"
    timings+=("$stage_name $((now - stage_start)) s")
  fi
  stage_name=$1 stage_start=$now
  [[ -n $stage_name ]] && echo "== $stage_name"
}
skip() { echo "SKIP: $*"; exit 77; }

if [[ $(id -u) -ne 0 ]]; then skip "the compose test needs root (apt-get, dockerd)"; fi

# ---------------------------------------------------------------------------------------
stage "install docker.io, docker-compose, mmdebstrap"
packages=(docker.io docker-compose mmdebstrap curl)
installed=" $(dpkg-query -W -f='${Package}:${db:Status-Status} ' "${packages[@]}" 2>/dev/null || true) "
missing=()
for p in "${packages[@]}"; do [[ "$installed" == *" $p:installed "* ]] || missing+=("$p"); done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "compose-test: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if [[ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mmin -1440 2>/dev/null | head -1)" ]]; then
    apt-get update -qq
  fi
  # policy-rc.d: the package must not start the system's own dockerd.
  had_policy=0; [[ -e /usr/sbin/policy-rc.d ]] && had_policy=1
  if [[ $had_policy -eq 0 ]]; then
    printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d && chmod +x /usr/sbin/policy-rc.d
  fi
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/compose-test-apt.$$.log 2>&1
  apt_rc=$?
  [[ $had_policy -eq 1 ]] || rm -f /usr/sbin/policy-rc.d
  if [[ $apt_rc -ne 0 ]]; then
    tail -20 /tmp/compose-test-apt.$$.log
    echo "FAIL: apt-get install ${missing[*]}"; exit 1
  fi
  rm -f /tmp/compose-test-apt.$$.log
fi

# ---------------------------------------------------------------------------------------
stage "private dockerd"
mkdir -p "$data_root"
# One test at a time on a data root (the managed containerd keeps its state there).
exec 9>"$data_root.lock"
if ! flock -w 900 9; then echo "FAIL: $data_root is held by another compose test"; exit 1; fi
run_dir=$(mktemp -d /run/mrslam-docker.XXXXXX)
out=$(mktemp -d /tmp/compose_test.XXXXXX)
mkdir -p "$out/logs"
export DOCKER_HOST=unix://$run_dir/docker.sock
dockerd_pid=""
up=0
# stop_dockerd PID RUN_DIR: stops a dockerd of this script by its PID (SIGTERM, SIGKILL
# after 20 s), the containerd it started likewise, and unmounts what it left in RUN_DIR.
stop_dockerd() {
  local pid=$1 dir=$2 containerd_pid
  containerd_pid=$(cat "$dir/exec/containerd/containerd.pid" 2>/dev/null || true)
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 200); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    echo "compose-test: dockerd $pid did not stop in 20 s: SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
  # The containerd dockerd started stops with it; should it not, by its own PID.
  if [[ -n $containerd_pid ]] && kill -0 "$containerd_pid" 2>/dev/null; then
    sleep 2; kill -KILL "$containerd_pid" 2>/dev/null || true
  fi
  # What dockerd leaves mounted under its exec root (its netns/default).
  awk -v d="$dir/" 'index($2, d) == 1 { print $2 }' /proc/mounts | sort -r |
    while read -r m; do umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true; done
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [[ $up -eq 1 ]]; then
    docker-compose -f "$compose_file" -p "$project" down -v -t 10 >"$out/logs/down.log" 2>&1 ||
      { echo "compose-test: docker-compose down failed:"; tail -5 "$out/logs/down.log"; }
  fi
  if [[ -n $dockerd_pid ]]; then
    stop_dockerd "$dockerd_pid" "$run_dir"
    rm -f "$data_root.owner"
  fi
  cp "$run_dir/dockerd.log" "$out/logs/dockerd.log" 2>/dev/null || true
  rm -rf "$run_dir"
  if [[ $rc -eq 0 && $keep -eq 0 ]]; then rm -rf "$out"; else echo "compose-test: logs in $out"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
# A run killed outright (SIGKILL, a CI timeout) left its dockerd on this data root: stop it,
# by the PID it wrote, if that process is still that dockerd.
if [[ -f $data_root.owner ]] && read -r old_pid old_dir <"$data_root.owner" &&
   tr '\0' ' ' <"/proc/$old_pid/cmdline" 2>/dev/null | grep -q "^dockerd --data-root $data_root "; then
  echo "compose-test: stopping dockerd $old_pid, left by an interrupted run"
  stop_dockerd "$old_pid" "$old_dir"
  rm -rf "$old_dir"
fi
# nice: the image build runs under this dockerd and must not starve the rest of CI. 9>&-:
# the lock is this script's, not dockerd's nor its children's.
nice -n 10 dockerd --data-root "$data_root" --exec-root "$run_dir/exec" \
  --pidfile "$run_dir/dockerd.pid" -H "$DOCKER_HOST" \
  --iptables=false --ip-masq=false --ip-forward=false --bridge=none \
  >"$run_dir/dockerd.log" 2>&1 9>&- &
dockerd_pid=$!
echo "$dockerd_pid $run_dir" >"$data_root.owner"
for _ in $(seq 120); do
  docker version >/dev/null 2>&1 && break
  kill -0 "$dockerd_pid" 2>/dev/null || break
  sleep 0.5
done
if ! docker version >/dev/null 2>&1; then
  tail -5 "$run_dir/dockerd.log"
  skip "dockerd would not start here (its log above)"
fi
# This dockerd serves this script only: what an interrupted run left in it (containers,
# the network holding the rig's subnet, volumes) goes.
leftover=$(docker ps -aq)
if [[ -n $leftover ]]; then
  echo "compose-test: removing $(wc -w <<<"$leftover") container(s) left by an interrupted run"
  # shellcheck disable=SC2086
  docker rm -f $leftover >/dev/null
fi
docker network prune -f >/dev/null
docker volume prune -f >/dev/null
echo "compose-test: dockerd $dockerd_pid on $DOCKER_HOST, data root $data_root"

# ---------------------------------------------------------------------------------------
stage "base image debian:bookworm"
if docker image inspect debian:bookworm >/dev/null 2>&1; then
  echo "compose-test: debian:bookworm is there (made by an earlier run)"
else
  # The chroot's apt takes this machine's sources, and its apt settings that a frozen or
  # proxied mirror needs (Check-Valid-Until and the like), so that apt inside the image
  # reaches what apt here reaches.
  sources=()
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [[ -s $f ]] && grep -Eq '^[[:space:]]*(deb |URIs:)' "$f" && sources+=("$f")
  done
  [[ ${#sources[@]} -gt 0 ]] || { echo "FAIL: no apt sources in /etc/apt for mmdebstrap"; exit 1; }
  aptopts=()
  while IFS= read -r line; do aptopts+=(--aptopt="$line"); done < <(apt-config dump |
    grep -E '^Acquire::(Check-Valid-Until|Check-Date|https?::Proxy|ftp::Proxy) ')
  if ! nice -n 10 mmdebstrap --variant=apt --quiet "${aptopts[@]}" bookworm - "${sources[@]}" \
      2>"$out/logs/mmdebstrap.log" | docker import -c 'CMD ["bash"]' - debian:bookworm >/dev/null; then
    tail -20 "$out/logs/mmdebstrap.log"
    echo "FAIL: mmdebstrap --variant=apt bookworm | docker import"; exit 1
  fi
  echo "compose-test: debian:bookworm imported from mmdebstrap (${sources[*]})"
fi
if ! docker run --rm --network none debian:bookworm true >"$out/logs/smoke.log" 2>&1; then
  cat "$out/logs/smoke.log"
  skip "containers cannot start under this dockerd (above)"
fi

# ---------------------------------------------------------------------------------------
stage "image mrslam (docker/Dockerfile)"
# The build stage tagged too (mrslam:build), so that pruning the images earlier builds left
# untagged keeps the layers this one reuses next time.
for target in build runtime; do
  tag=mrslam; [[ $target == build ]] && tag=mrslam:build
  if ! docker build --network host --target "$target" -f docker/Dockerfile -t "$tag" . \
      >>"$out/logs/build.log" 2>&1; then
    tail -40 "$out/logs/build.log"
    echo "FAIL: docker build -f docker/Dockerfile --target $target"; exit 1
  fi
done
echo "compose-test: $(grep -c 'Using cache' "$out/logs/build.log") build steps taken from the cache"
docker image prune -f >/dev/null 2>&1 || true
in_image() { docker run --rm --network none mrslam bash -c "$1"; }

# ---------------------------------------------------------------------------------------
stage "keystore and up"
deploy/security/make-keystore.sh docker/keystore >/dev/null || { echo "FAIL: make-keystore.sh"; exit 1; }
services=$(docker-compose -f "$compose_file" -p "$project" config --services) ||
  { echo "FAIL: docker-compose config"; exit 1; }
# The web view (services/web, mrslam-web) is part of the image and of the rig.
if ! in_image 'command -v mrslam-web >/dev/null && test -f deploy/config/web.pbtxt'; then
  echo "FAIL: mrslam-web or deploy/config/web.pbtxt is not in the image"; exit 1
fi
# shellcheck disable=SC2086
if ! docker-compose -f "$compose_file" -p "$project" up -d --no-build $services \
    >"$out/logs/up.log" 2>&1; then
  up=1
  tail -20 "$out/logs/up.log"
  echo "FAIL: docker-compose up"; exit 1
fi
up=1
id_of() { docker-compose -f "$compose_file" -p "$project" ps -q "$1"; }
# Discovery is Cyclone's SPDP multicast across this bridge (the hosts' XML name no peers).
# Linux floods multicast on a bridge that has seen no IGMP querier, snooping or not.
network=$(docker network ls -q --filter "label=com.docker.compose.project=$project" | head -1)
bridge=br-${network:0:12}
echo "compose-test: bridge $bridge, multicast_snooping" \
  "$(cat "/sys/class/net/$bridge/bridge/multicast_snooping" 2>/dev/null || echo '?'), multicast_querier" \
  "$(cat "/sys/class/net/$bridge/bridge/multicast_querier" 2>/dev/null || echo '?')"

# ---------------------------------------------------------------------------------------
stage "both replays (sim --rate 10)"
fail=0
passed=0 failed=0
check() {
  if eval "$2"; then echo "ok: $1"; passed=$((passed + 1)); else
    echo "FAIL: $1"; fail=1; failed=$((failed + 1)); fi
}
state_of() { docker inspect -f '{{.State.Status}} {{.State.ExitCode}}' "$1" 2>/dev/null; }
declare -A acq=()
for r in "${robots[@]}"; do acq[$r]=$(id_of "$r-acquisition"); done
# The loop and the L-shape are 215 and 240 s of data time: 22 and 24 s at rate 10, after
# up to 10 s of waiting for readers. 300 s is far beyond a slow machine's run.
for _ in $(seq 600); do
  running=0
  for r in "${robots[@]}"; do [[ $(state_of "${acq[$r]}") == running* ]] && running=1; done
  [[ $running -eq 0 ]] && break
  sleep 0.5
done
for r in "${robots[@]}"; do
  check "$r: the acquisition replayed to its end (exited 0)" "[[ '$(state_of "${acq[$r]}")' == 'exited 0' ]]"
done
# As the rig: let the base station catch up with the last map update before stopping.
sleep 2

# The web view: GET / and GET /api/state from this host over the test's own bridge
# (10.250.0.1 is this host's end of it), before the services are stopped.
page=$(curl --noproxy '*' -fsS -m 10 http://10.250.0.3:8480/ 2>"$out/logs/web-curl.log" || true)
state=$(curl --noproxy '*' -fsS -m 10 http://10.250.0.3:8480/api/state 2>>"$out/logs/web-curl.log" || true)
printf '%s\n' "$state" >"$out/logs/web-state.json"
check "web view: GET http://10.250.0.3:8480/ returns the page (${#page} bytes)" \
  "grep -q 'src=\"/app.js\"' <<<\"\$page\""
for r in "${robots[@]}"; do
  check "web view: GET /api/state has heard $r" "grep -q '\"$r\":{' <<<\"\$state\""
done
poses=$(grep -o '"pose":{' <<<"$state" | wc -l)
check "web view: both robots' poses drawn ($poses)" "[[ $poses -eq ${#robots[@]} ]]"

# ---------------------------------------------------------------------------------------
stage "stop and collect"
docker-compose -f "$compose_file" -p "$project" stop -t 30 >"$out/logs/stop.log" 2>&1
declare -A cid=()
for s in $services; do
  cid[$s]=$(id_of "$s")
  docker logs "${cid[$s]}" >"$out/logs/$s.log" 2>&1
done
# Each host's volume, as its containers left it: wheelchairN/ and basestation/.
for host in "${robots[@]}" basestation; do
  first=$host-line-extractor
  [[ $host == basestation ]] && first=basestation-map-server-wheelchair1
  mkdir -p "$out/$host"
  docker run --rm --network none --volumes-from "${cid[$first]}" -v "$out/$host:/out" mrslam \
    bash -c 'cp -a /data/. /out/' || echo "compose-test: could not copy the volume of $host"
done

# ---------------------------------------------------------------------------------------
stage "checks"
for s in $services; do
  st=$(docker inspect -f '{{.RestartCount}} {{.State.Status}} {{.State.ExitCode}}' "${cid[$s]}")
  check "$s: no restart, stopped with exit 0 ($st)" "[[ '$st' == '0 exited 0' ]]"
done
check "every process stopped cleanly (no critical in the logs)" "! grep -l 'critical' $out/logs/*-*.log"
for r in "${robots[@]}"; do
  wc=$out/$r/$r bs=$out/basestation/$r logs=$out/logs
  scans=$(wc -l <"$wc/truth.txt" 2>/dev/null || echo 0)
  rows=$(wc -l <"$wc/trajectory.txt" 2>/dev/null || echo 0)
  published=$(grep -o 'map version [0-9]*' "$logs/$r-estimator.log" | grep -o '[0-9]*$' | tail -1)
  served=$(grep -o 'map version [0-9]* (' "$logs/basestation-map-server-$r.log" | grep -o '[0-9]*' | tail -1)
  poses=$(grep -o 'recorded [0-9]*' "$logs/basestation-recorder-$r.log" | grep -o '[0-9]*' | tail -1)
  check "$r: the wheelchair estimated through the run ($rows of $scans scans)" \
    "[[ $scans -gt 0 && $rows -ge $((scans - 5)) ]]"
  check "$r: the base station saved its map file" "[[ -s $bs/map.lmap && -s $bs/map.svg ]]"
  check "$r: the base station has the latest map (version ${served:-none} of ${published:-none})" \
    "[[ -n '$published' && '$served' == '$published' ]]"
  check "$r: the base station recorded the run (${poses:-0} samples, $(stat -c %s "$bs/run.rec" 2>/dev/null || echo 0) bytes)" \
    "[[ ${poses:-0} -gt 1000 && -s $bs/run.rec ]]"
  check "$r: the wheelchair's volume holds only its own folder" \
    "[[ \$(ls $out/$r) == $r ]]"
  # Its recording holds its own run only: no more scans than its simulator made, and most
  # of them (a recorder that took the other robot's samples too would hold both runs').
  recorded=$(docker run --rm --network none -v "$out:/out:ro" mrslam \
    mrslam convert --in "/out/basestation/$r/run.rec" --out /tmp/run.clf 2>&1 |
    grep -Eo '[0-9]+ scans' | grep -Eo '[0-9]+' | tail -1)
  check "$r: its recording holds its own run only (${recorded:-no} scans, its simulator made $scans)" \
    "[[ -n '$recorded' ]] && (( $recorded <= $scans && $recorded * 10 >= $scans * 9 ))"
done
# Apart: each trajectory fits its own robot's ground truth (as the rig's ATE check) and not
# the other's, which a mix of the two robots' data would not give.
declare -A ate=()
for r in "${robots[@]}"; do
  for t in "${robots[@]}"; do
    ate[$r.$t]=$(docker run --rm --network none -v "$out:/out:ro" mrslam \
      mrslam eval --trajectory "/out/$r/$r/trajectory.txt" --truth "/out/$t/$t/truth.txt" 2>&1 |
      grep -Eo 'ate_rmse_m [0-9.]+' | grep -Eo '[0-9.]+$' | head -1)
  done
done
for r in "${robots[@]}"; do
  check "$r: its trajectory fits its own truth, ATE ${ate[$r.$r]:-none} m below 0.5 m" \
    "[[ -n '${ate[$r.$r]}' ]] && awk -v a='${ate[$r.$r]}' 'BEGIN { exit !(a < 0.5) }'"
done
# above 2 m, or no fit at all (eval finds no poses in common)
far() { [[ -z $1 ]] || awk -v a="$1" 'BEGIN { exit !(a > 2) }'; }
check "the two robots are apart: against the other's truth ATE ${ate[wheelchair1.wheelchair2]:-none} and ${ate[wheelchair2.wheelchair1]:-none} m (above 2 m, or no fit)" \
  "far '${ate[wheelchair1.wheelchair2]}' && far '${ate[wheelchair2.wheelchair1]}'"

stage ""
echo "== compose test times: $(IFS=';'; echo "${timings[*]}" | sed 's/;/; /g'); total $(( $(date +%s) - start_all )) s"
echo "compose-test: $passed passed, $failed failed"
exit $fail
