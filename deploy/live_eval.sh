#!/usr/bin/env bash
# Live accuracy: a whole log through the services (acquisition, line extractor and
# estimator as processes on loopback, the shipped deploy/config/*.pbtxt, the estimator in
# its deployed release mode) and, on the same input, through `mrslam slam --config
# deploy/config/fastslam.pbtxt` (the README's offline command); the relations error of
# each, seed by seed, then the mean, median and worst of both and their ratio.
#
#   deploy/live_eval.sh LOG [--rate X] [--seeds N] [--first-seed S] [--relations FILE]
#                       [--truth FILE] [--sensor-mount X Y YAW] [--single-rate] [--domain D]
#                       [--set KEY=VALUE]... [--out DIR] [--no-build]
#
# LOG is a CARMEN log or a recording; its relations default to LOG with the extension
# .relations. --truth GT (a simulated run's `stamp x y theta`) gives the ATE (RMSE, m)
# instead of the relations error. --single-rate runs both as the article's single-rate
# baseline (the estimator's scheduler.rate_mode SINGLE_RATE, `mrslam slam --rate-mode
# single`). --rate 10 (default) replays ten times faster than real time: intel.clf
# (2691 s) takes about 4.5 minutes a seed. --sensor-mount evaluates the path of a mounted
# sensor; without it a public log gets its own (eval-common.sh's log_eval_args: fr079 0.04
# 0 0, the frame its relations appear to be in). --set KEY=VALUE
# overrides a FastSLAM option in both (the estimator's estimator.fastslam.KEY, `mrslam
# slam --set KEY=VALUE`), so that a candidate setting is measured through the services
# too. Every process is stopped by PID when the script ends, however it ends.
# MRSLAM_BIN=DIR runs the binaries in DIR instead of build/bin.
set -euo pipefail
script=$(realpath "$0")

usage() { sed -n '2,22p' "$script"; }
[[ $# -ge 1 ]] || { usage >&2; exit 2; }
log=$1; shift
rate=10; seeds=10; first=1; relations=""; truth=""; mount=(); domain=61; out=""; build=1
single=0; overrides=(); offline_overrides=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rate) rate="$2"; shift ;;
    --seeds) seeds="$2"; shift ;;
    --first-seed) first="$2"; shift ;;
    --relations) relations="$2"; shift ;;
    --truth) truth="$2"; shift ;;
    --single-rate) single=1 ;;
    --set) overrides+=(--set "estimator.fastslam.$2"); offline_overrides+=(--set "$2"); shift ;;
    --sensor-mount) mount=(--sensor-mount "$2" "$3" "$4"); shift 3 ;;
    --domain) domain="$2"; shift ;;
    --out) out="$2"; shift ;;
    --no-build) build=0 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "live_eval.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ -f "$log" ]] || { echo "live_eval.sh: no log $log" >&2; exit 2; }
if [[ -n "$truth" ]]; then
  [[ -f "$truth" ]] || { echo "live_eval.sh: no truth $truth (--truth)" >&2; exit 2; }
  truth=$(realpath "$truth")
else
  [[ -n "$relations" ]] || relations="${log%.*}.relations"
  [[ -f "$relations" ]] || { echo "live_eval.sh: no relations $relations (--relations)" >&2; exit 2; }
  relations=$(realpath "$relations")
fi
# Paths as given, from the caller's directory; then to the repository root.
log=$(realpath "$log")
[[ -z "$out" ]] || { mkdir -p "$out"; out=$(realpath "$out"); }
cd "$(dirname "$script")/.."
[[ "$seeds" =~ ^[1-9][0-9]*$ && "$first" =~ ^[0-9]+$ ]] ||
  { echo "live_eval.sh: --seeds and --first-seed take whole numbers" >&2; exit 2; }
source=carmen
[[ "$log" == *.rec ]] && source=recording

source deploy/eval-common.sh
# Without --sensor-mount a public log is scored in the frame its relations are in, as
# every other evaluation scores it (fr079: its laser's).
if [[ ${#mount[@]} -eq 0 && -z "$truth" ]]; then
  mapfile -t mount < <(log_eval_args "$(basename "${log%.*}")")
fi
[[ $build -eq 0 ]] || build_eval_binaries
bin=${MRSLAM_BIN:-build/bin}  # MRSLAM_BIN: binaries elsewhere (a copy, while build/ changes)
[[ -n "$out" ]] || out=$(mktemp -d /tmp/live_eval.XXXXXX)
mkdir -p "$out"

pids=()
cleanup() { for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done; }
trap cleanup EXIT

# The translational relations error (m) of a trajectory, or its ATE with --truth.
relations_error() {
  if [[ -n "$truth" ]]; then
    ate_of "$1" "$truth"
  else
    "$bin/mrslam" eval --trajectory "$1" --relations "$relations" "${mount[@]}" 2>/dev/null |
      awk '$1 == "translation_m" { print $2 }'
  fi
}

# Runs the services over the log with filter seed $1; the whole path lands in $2.
run_services() {
  local seed=$1 trajectory=$2 logs=$out/logs.$1
  mkdir -p "$logs"
  local common=(--domain "$domain" --set "estimator.fastslam.seed=$seed")
  [[ $single -eq 0 ]] || common+=(--set "estimator.scheduler.rate_mode=SINGLE_RATE")
  common+=("${overrides[@]}")
  "$bin/mrslam-line-extractor" --config deploy/config/line_extractor.pbtxt --domain "$domain" \
    >"$logs/mrslam-line-extractor.log" 2>&1 &
  pids+=($!); local extractor=$!
  "$bin/mrslam-estimator" --config deploy/config/estimator.pbtxt "${common[@]}" \
    --trajectory "$trajectory" >"$logs/mrslam-estimator.log" 2>&1 &
  pids+=($!); local estimator=$!
  sleep 1
  "$bin/mrslam-acquisition" --config deploy/config/acquisition.pbtxt --domain "$domain" \
    "$source:$log" --rate "$rate" >"$logs/mrslam-acquisition.log" 2>&1 &
  pids+=($!)
  wait $! || echo "live_eval.sh: the acquisition failed (seed $seed; $logs)" >&2
  kill -INT "$estimator" "$extractor" 2>/dev/null || true
  for _ in $(seq 300); do kill -0 "$estimator" 2>/dev/null || break; sleep 0.1; done
  wait "$estimator" 2>/dev/null || echo "live_eval.sh: the estimator failed (seed $seed; $logs)" >&2
  wait "$extractor" 2>/dev/null || true
  pids=()
}

echo "live_eval.sh: $log, ${truth:+truth $truth (ATE)}${relations:+relations $relations}, services at ${rate}x, seeds $first..$((first + seeds - 1)), outputs in $out"
printf '%-6s %-14s %-14s %s\n' seed "services (m)" "offline (m)" "services: inputs late into the hold, lines without their scan"
live_all=(); offline_all=()
for ((seed = first; seed < first + seeds; ++seed)); do
  run_services "$seed" "$out/live.$seed.txt"
  "$bin/mrslam" slam --log "$log" --config deploy/config/fastslam.pbtxt --seed "$seed" --quiet \
    --rate-mode "$([[ $single -eq 1 ]] && echo single || echo multi)" \
    "${offline_overrides[@]}" --trajectory "$out/offline.$seed.txt"
  live=$(relations_error "$out/live.$seed.txt"); live=${live:-nan}
  offline=$(relations_error "$out/offline.$seed.txt"); offline=${offline:-nan}
  live_all+=("$live"); offline_all+=("$offline")
  late=$(grep -o 'inputs_late_held [0-9]*' "$out/logs.$seed/mrslam-estimator.log" | awk '{print $2}')
  without=$(grep -o '[0-9]* without (' "$out/logs.$seed/mrslam-estimator.log" | awk '{print $1}')
  printf '%-6s %-14s %-14s %s, %s\n' "$seed" "$live" "$offline" "${late:-?}" "${without:-?}"
done
summary() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1; s += $1 } END {
  printf "mean %.4f  median %.4f  worst %.4f", s / NR, (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2), v[NR] }'; }
echo "services: $(summary "${live_all[@]}")"
echo "offline:  $(summary "${offline_all[@]}")"
ratio=$(paste <(printf '%s\n' "${live_all[@]}") <(printf '%s\n' "${offline_all[@]}") |
  awk '{ l += $1; o += $2 } END { if (o > 0) printf "%.3f", l / o; else print "nan" }')
echo "services / offline mean: $ratio (goal: within 10 %)"
