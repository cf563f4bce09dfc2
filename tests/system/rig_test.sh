#!/usr/bin/env bash
# System test of the two-host rig (deploy/rig/rig.sh): wheelchair and base station in
# their own network namespaces. Checks that the base station holds the map and the poses,
# and that after a 10 s cut of the link the wheelchair has kept estimating and the base
# station has caught up with the latest map. Exit 77 (ctest: skipped) without root or
# ip netns, saying why.
#   rig_test.sh multicast|unicast
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
variant=${1:-multicast}

if [[ $(id -u) -ne 0 ]]; then echo "SKIP: the rig needs root for ip netns"; exit 77; fi
if ! ip netns add mrslam-rig-probe 2>/dev/null; then
  echo "SKIP: ip netns is not available here"; exit 77
fi
ip netns del mrslam-rig-probe

out=$(mktemp -d /tmp/rig_test.XXXXXX)
args=(--rate 10 --out "$out")
[[ $variant == unicast ]] && args+=(--unicast)
[[ $variant == multicast ]] && args+=(--cut-at 6 --cut-for 10)
export RIG_PREFIX=t${variant:0:1}
deploy/rig/rig.sh run "${args[@]}" || { echo "FAIL: rig.sh run failed"; exit 1; }

fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
scans=$(wc -l <"$out/truth.txt")
rows=$(wc -l <"$out/trajectory.txt" 2>/dev/null || echo 0)
published=$(grep -o 'map version [0-9]*' "$out/logs/mrslam-estimator.log" | grep -o '[0-9]*$')
served=$(grep -o 'map version [0-9]* (' "$out/logs/mrslam-map-server.log" | grep -o '[0-9]*' | tail -1)
poses=$(grep -o 'recorded [0-9]*' "$out/logs/mrslam-recorder.log" | grep -o '[0-9]*')
# At 10x the scheduler's 0.5 s lag window is 50 ms of wall time: on a loaded machine a
# scan may come later than that and is dropped as late (counted in health), by design.
check "the wheelchair estimated through the run ($rows of $scans scans)" "[[ $rows -ge $((scans - 5)) ]]"
check "the base station saved a map file" "[[ -s $out/map.lmap ]]"
check "the base station has the latest map (version ${served:-none} of ${published:-none})" \
  "[[ -n '$published' && '$served' == '$published' ]]"
check "the base station recorded the run (${poses:-0} samples)" "[[ ${poses:-0} -gt 1000 ]]"
check "every process stopped cleanly" "! grep -l 'critical' $out/logs/*.log"
[[ $fail -eq 0 ]] && rm -rf "$out" || echo "logs in $out"
exit $fail
