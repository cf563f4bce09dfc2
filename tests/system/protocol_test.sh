#!/usr/bin/env bash
# deploy/protocol.sh end to end on two tuning worlds and one validation world, one seed, no
# logs: a row per configuration, a candidate equal to the shipped configuration refused (a
# tie does not pass), a verdict line that follows from the rows (the validation worlds run
# exactly when a candidate passes), the runs in results.txt; and bad arguments refused.
#   protocol_test.sh BIN_DIR
set -euo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

MRSLAM_BIN=$bin deploy/protocol.sh --no-build --no-logs --tuning 1-2 --validation 3 --seeds 1 \
  --jobs 2 --candidate "same seed=1" --candidate "loose line_sigma_theta_deg=3" \
  --out "$work/out" >"$work/log" 2>&1 || { cat "$work/log"; fail "protocol.sh failed"; }
cat "$work/log"
grep -Eq '^shipped +[0-9.]+ / [0-9.]+ m' "$work/log" || fail "no row for the shipped configuration"
grep -Eq '^same +[0-9.]+ / [0-9.]+ m +refused: median not lower$' "$work/log" ||
  fail "a candidate equal to the shipped configuration should be refused"
loose=$(grep -E '^loose +[0-9.]+ / [0-9.]+ m' "$work/log") || fail "no row for the candidate"
[[ $(grep -c '^verdict: ' "$work/log") -eq 1 ]] || fail "one verdict line expected"
if [[ $loose == *passes ]]; then
  grep -q '^validation worlds 3, seeds 1..1: shipped [0-9.]* / [0-9.]* m, loose [0-9.]* / [0-9.]* m' \
    "$work/log" || fail "a passing candidate runs on the validation worlds"
  grep -Eq '^verdict: (loose chosen \(line_sigma_theta_deg=3\)|nothing chosen: loose passed the ranking and the validation worlds vetoed it)$' \
    "$work/log" || fail "verdict after the validation worlds"
  runs=8  # 3 configurations x 2 worlds, then 2 x 1 validation world
else
  grep -q '^validation' "$work/log" && fail "the validation worlds ran though nothing passed"
  grep -q '^verdict: nothing chosen: no candidate passed the ranking$' "$work/log" || fail "verdict"
  runs=6
fi
[[ $(grep -Ec '^(shipped|same|loose) world-[123] 1 [0-9.]+$' "$work/out/results.txt") -eq $runs ]] ||
  fail "results.txt should hold $runs finite runs"

bad() {  # bad ARGS... : refused with status 2 and a message naming the problem (last arg)
  local want=${*: -1}
  set +e; deploy/protocol.sh --no-build "${@:1:$#-1}" >"$work/bad" 2>&1; local rc=$?; set -e
  [[ $rc -eq 2 ]] || fail "protocol.sh ${*:1:$#-1}: status $rc, not 2"
  grep -q "$want" "$work/bad" || { cat "$work/bad"; fail "protocol.sh ${*:1:$#-1}: no '$want'"; }
}
bad "no --candidate"
bad --candidate "shipped seed=2" "not 'shipped'"
bad --candidate "a b" "is not KEY=VALUE"
bad --candidate "a" "at least one KEY=VALUE"
bad --candidate "a seed=2" --candidate "a seed=3" "two candidates named a"
bad --candidate "a seed=2" --tuning 5-3 "the first world comes first"
bad --candidate "a seed=2" --seeds 0 "whole numbers from 1"
echo "ok: protocol.sh"
