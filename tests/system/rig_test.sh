#!/usr/bin/env bash
# System test of the two-host rig (deploy/rig/rig.sh): wheelchair and base station in
# their own network namespaces. Checks that the base station holds the map and the poses,
# and (multicast) that after a 10 s cut of the link the wheelchair has kept estimating and
# the base station has caught up with the latest map; (kill) that with each service in
# turn SIGKILLed and restarted nothing else stops, the map server reloads its saved map,
# the estimator resumes in the same map frame and the run ends with the latest map on the
# base station; (two) that two wheelchairs on one base station keep their maps,
# recordings and trajectories apart and the live view shows both. Exit 77 (ctest:
# skipped) without root or ip netns, saying why.
#   rig_test.sh multicast|unicast|kill|two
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
# At 5x the loop lasts about 43 s: a kill every 6 s, the last (acquisition) at about 30 s.
[[ $variant == kill ]] && args=(--rate 5 --out "$out" --kill-each 6)
[[ $variant == two ]] && args+=(--robots 2)
export RIG_PREFIX=t${variant:0:1}
deploy/rig/rig.sh run "${args[@]}" | tee "$out/rig.out" || { echo "FAIL: rig.sh run failed"; exit 1; }

fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
if [[ $variant == kill ]]; then
  logs=$out/logs
  for s in mrslam-map-server mrslam-recorder mrslam-line-extractor mrslam-estimator mrslam-acquisition; do
    check "$s was killed and restarted" "grep -q 'restarted $s' $out/rig.out && [[ -s $logs/$s.2.log ]]"
    check "while $s was down, all the others kept running" \
      "grep -Eq 'while $s was down, ([0-9]+) of \\1 others kept running' $out/rig.out"
  done
  check "the restarted map server reloaded its saved map" \
    "grep -Eq 'loaded .*map.lmap \\(version [1-9]' $logs/mrslam-map-server.2.log"
  check "the restarted estimator resumed from its checkpoint on the served map" \
    "grep -Eq 'resumed at .* on map version [1-9]' $logs/mrslam-estimator.2.log"
  check "the restarted acquisition resumed its replay past the start" \
    "grep -Eq 'replaying [0-9]+ samples from data time [1-9]' $logs/mrslam-acquisition.2.log"
  published=$(grep -o 'map version [0-9]*' "$logs/mrslam-estimator.2.log" | tail -1 | grep -o '[0-9]*$')
  served=$(grep -o 'map version [0-9]* (' "$logs/mrslam-map-server.2.log" | grep -o '[0-9]*' | tail -1)
  check "the base station has the latest map (version ${served:-none} of ${published:-none})" \
    "[[ -n '$published' && '$served' == '$published' ]]"
  # One trajectory across the restart (the estimator appends to online.txt), in one map
  # frame: its error against the simulator's truth stays that of an undisturbed run
  # (about 0.1 m) rather than the metres of a restart at the origin.
  ate=$("${MRSLAM_BIN:-build/bin}/mrslam" eval --trajectory "$out/online.txt" --truth "$out/truth.txt" 2>&1 |
    grep -Eo 'ate_rmse_m [0-9.]+' | grep -Eo '[0-9.]+$' | head -1)
  check "one trajectory across the restarts, ATE ${ate:-none} m below 0.5 m" \
    "[[ -n '$ate' ]] && awk -v a='$ate' 'BEGIN { exit !(a < 0.5) }'"
  check "both recordings are kept (run.rec and run.1.rec)" "[[ -s $out/run.rec && -s $out/run.1.rec ]]"
  check "every process stopped cleanly" "! grep -l 'critical' $logs/*.log"
  [[ $fail -eq 0 ]] && rm -rf "$out" || echo "logs in $out"
  exit $fail
fi
if [[ $variant == two ]]; then
  bin=${MRSLAM_BIN:-build/bin}
  # ate TRAJECTORY TRUTH: the ATE (m), or nothing when the two share no stamps.
  ate() { "$bin/mrslam" eval --trajectory "$1" --truth "$2" 2>/dev/null |
    grep -Eo 'ate_rmse_m [0-9.]+' | grep -Eo '[0-9.]+$' | head -1; }
  for r in wheelchair1 wheelchair2; do
    o=$out/$r logs=$out/logs
    other=wheelchair$([[ $r == wheelchair1 ]] && echo 2 || echo 1)
    scans=$(wc -l <"$o/truth.txt" 2>/dev/null || echo 0)
    rows=$(wc -l <"$o/trajectory.txt" 2>/dev/null || echo 0)
    published=$(grep -o 'map version [0-9]*' "$logs/mrslam-estimator.$r.log" | grep -o '[0-9]*$')
    served=$(grep -o 'map version [0-9]* (' "$logs/mrslam-map-server.$r.log" | grep -o '[0-9]*' | tail -1)
    recorded=$(grep -o 'recorded [0-9]*' "$logs/mrslam-recorder.$r.log" | grep -o '[0-9]*')
    check "$r estimated through its own run ($rows of $scans scans)" \
      "[[ $scans -gt 100 && $rows -ge $((scans - 5)) && $rows -le $scans ]]"
    own=$(ate "$o/trajectory.txt" "$o/truth.txt")
    check "$r's trajectory follows its own truth (ATE ${own:-none} m < 0.5 m)" \
      "[[ -n '$own' ]] && awk -v a='$own' 'BEGIN { exit !(a < 0.5) }'"
    theirs=$(ate "$o/trajectory.txt" "$out/$other/truth.txt")
    check "$r's trajectory is not $other's (ATE against $other's truth ${theirs:-none: no common stamps} m)" \
      "[[ -z '$theirs' ]] || awk -v a='$theirs' 'BEGIN { exit !(a > 2) }'"
    check "the base station saved $r's map apart ($o/map.lmap)" "[[ -s $o/map.lmap ]]"
    check "the base station serves $r's latest map (version ${served:-none} of ${published:-none})" \
      "[[ -n '$published' && '$served' == '$published' ]]"
    check "$r's map server refused nothing (no other robot's update came near it)" \
      "! grep -q 'refused a map update' $logs/mrslam-map-server.$r.log"
    check "the base station recorded $r's run apart (${recorded:-0} samples)" \
      "[[ ${recorded:-0} -gt 1000 && -s $o/run.rec ]]"
    check "the live view shows $r's pose and map" \
      "node -e 'const s = require(\"$out/web_state.json\"); const r = s.robots[\"$r\"];
        process.exit(r && r.pose && r.map && r.map.version == $published && r.trajectory.length > 10 ? 0 : 1)'"
  done
  [[ $(cmp -s "$out/wheelchair1/truth.txt" "$out/wheelchair2/truth.txt"; echo $?) -ne 0 ]] ||
    { echo "FAIL: the two robots ran the same world: the checks above could not tell them apart"; fail=1; }
  check "every process stopped cleanly" "! grep -l 'critical' $out/logs/*.log"
  [[ $fail -eq 0 ]] && rm -rf "$out" || echo "logs in $out"
  exit $fail
fi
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
