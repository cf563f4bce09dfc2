#!/usr/bin/env bash
# deploy/protocol.sh. First on a stand-in for `mrslam` whose errors follow from the
# candidate's settings, so that every branch of the rule is taken and its verdict known:
# a tie refused, a log more than 10 % worse refused, a failed run refused, the lowest
# passing median sent to the validation worlds, and there chosen or vetoed. Then once on
# the real binary (two tuning worlds, one validation world, one seed): rows and a verdict.
# Bad arguments refused.
#   protocol_test.sh BIN_DIR
set -euo pipefail
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# The stand-in. ATE: world W below 1000 gives W / 100 times the setting `tuning`, a world
# from 1000 on gives 0.02 times `validation`; a log's relations error is 0.05 times `logs`
# (all 1 unless set), twice that when scored with --sensor-mount (fr079's laser frame, which
# deploy/eval-common.sh's log_eval_args gives it and only it). `broken=1` makes the run fail.
mkdir -p "$work/fake" "$work/logs"
cat >"$work/fake/mrslam" <<'FAKE'
#!/usr/bin/env bash
set -euo pipefail
cmd=$1; shift
declare -A set=([tuning]=1 [validation]=1 [logs]=1 [broken]=0)
log="" out="" truth="" trajectory="" world="" mount=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scenario) world=${2#generated:}; shift ;;
    --out) out=$2; shift ;;
    --truth) truth=$2; shift ;;
    --log) log=$2; shift ;;
    --trajectory) trajectory=$2; shift ;;
    --set) set[${2%%=*}]=${2#*=}; shift ;;
    --relations) truth=$2; shift ;;
    --sensor-mount) mount=2; shift 3 ;;
  esac
  shift
done
case $cmd in
  sim) echo "world $world" >"$out"; echo "$world" >"$truth" ;;
  slam)
    [[ ${set[broken]} == 0 ]] || exit 1
    if [[ $log == *.clf ]]; then echo "${set[logs]}" >"$trajectory"
    else
      w=$(sed 's/world //' "$log")
      if [[ $w -lt 1000 ]]; then echo "$w ${set[tuning]}"; else echo "1 ${set[validation]}"; fi >"$trajectory"
    fi ;;
  eval)
    if [[ $truth == *.relations ]]; then
      awk -v m="$mount" '{ printf "translation_m %.6f\n", 0.05 * m * $1 }' "$trajectory"
    else
      awk -v big="$(cat "$truth")" '{ printf "ate_rmse_m %.6f\n", (big < 1000 ? $1 / 100 : 0.02) * $2 }' "$trajectory"
    fi ;;
esac
FAKE
chmod +x "$work/fake/mrslam"
for l in intel fr079 mit-csail; do touch "$work/logs/$l.clf" "$work/logs/$l.relations"; done

protocol() {  # protocol NAME ARGS...: runs on the stand-in, output in $work/NAME
  local name=$1; shift
  MRSLAM_BIN=$work/fake deploy/protocol.sh --no-build --logs "$work/logs" --tuning 1-3 \
    --validation 1001-1002 --seeds 2 --log-seeds 2 --jobs 2 --out "$work/$name.out" "$@" \
    >"$work/$name" 2>&1 || { cat "$work/$name"; fail "protocol.sh $name failed"; }
  cat "$work/$name"
}
has() { grep -Eq "$2" "$work/$1" || fail "$1: no line matching '$2'"; }

protocol ranking --candidate "tie tuning=1" --candidate "intel_worse tuning=0.5 logs=1.11" \
  --candidate "broken tuning=0.5 broken=1" --candidate "good tuning=0.9 logs=1.08" \
  --candidate "better tuning=0.8"
has ranking '^shipped +0\.0200 / 0\.0300 m +0\.0500 \(1\.00\) +0\.1000 \(1\.00\) +0\.0500 \(1\.00\)'
has ranking '^tie +.* refused: median not lower$'
has ranking '^intel_worse +0\.0100 / .* refused: intel \+11 %, fr079 \+11 %, mit-csail \+11 %$'
has ranking '^broken +failed / failed m .* refused: median not lower, intel failed, fr079 failed, mit-csail failed$'
has ranking '^good +0\.0180 / 0\.0270 m +0\.0540 \(1\.08\) .* passes$'
has ranking '^better +0\.0160 / 0\.0240 m .* passes$'
has ranking '^validation worlds 1001-1002, seeds 1\.\.2: shipped 0\.0200 / 0\.0200 m, better 0\.0200 / 0\.0200 m'
has ranking '^verdict: better chosen \(tuning=0\.8\)$'
# The validation worlds ran for the shipped configuration and `better` only: 2 worlds x 2 seeds.
[[ $(grep -Ec '^(shipped|better) world-100[12] [12] ' "$work/ranking.out/results.txt") -eq 8 ]] ||
  fail "the validation worlds should run for the shipped configuration and the best candidate"
grep -Eq '^good world-1001' "$work/ranking.out/results.txt" && fail "only the best candidate is validated"

protocol veto --candidate "overfit tuning=0.5 validation=1.01" --candidate "modest tuning=0.9"
has veto '^verdict: nothing chosen: overfit passed the ranking and the validation worlds vetoed it$'
protocol none --candidate "worse tuning=1.2"
has none '^verdict: nothing chosen: no candidate passed the ranking$'
grep -q '^validation' "$work/none" && fail "the validation worlds ran though nothing passed"

# The real binary, end to end, no logs.
MRSLAM_BIN=$bin deploy/protocol.sh --no-build --no-logs --tuning 1-2 --validation 3 --seeds 1 \
  --jobs 2 --candidate "loose line_sigma_theta_deg=3" --out "$work/real.out" >"$work/real" 2>&1 ||
  { cat "$work/real"; fail "protocol.sh on the real binary failed"; }
cat "$work/real"
has real '^shipped +0\.[0-9]+ / 0\.[0-9]+ m'
has real '^loose +0\.[0-9]+ / 0\.[0-9]+ m +(passes|refused: median not lower)$'
has real '^verdict: '
[[ $(grep -Ec '^(shipped|loose) world-[12] 1 [0-9.]+$' "$work/real.out/results.txt") -eq 4 ]] ||
  fail "results.txt should hold 4 finite runs on the tuning worlds"

bad() {  # bad ARGS... MESSAGE: refused with status 2 and MESSAGE
  local want=${*: -1}
  set +e; deploy/protocol.sh --no-build "${@:1:$#-1}" >"$work/bad" 2>&1; local rc=$?; set -e
  [[ $rc -eq 2 ]] || fail "protocol.sh ${*:1:$#-1}: status $rc, not 2"
  grep -q -- "$want" "$work/bad" || { cat "$work/bad"; fail "protocol.sh ${*:1:$#-1}: no '$want'"; }
}
bad "no --candidate"
bad --candidate "shipped seed=2" "not 'shipped'"
bad --candidate "a b" "is not KEY=VALUE"
bad --candidate "a" "at least one KEY=VALUE"
bad --candidate "a seed=2" --candidate "a seed=3" "two candidates named a"
bad --candidate "a seed=2" --tuning 5-3 "the first world comes first"
bad --candidate "a seed=2" --seeds 0 "whole numbers from 1"
bad --candidate "a seed=2" --seeds "--seeds needs a value"
echo "ok: protocol.sh"
