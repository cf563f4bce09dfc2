#!/usr/bin/env bash
# Issue #18's protocol for choosing a setting (docs/results/eval-suite.md, "The protocol"):
# the shipped deploy/config/fastslam.pbtxt against candidates, each a set of overrides.
#
#   deploy/protocol.sh --candidate 'NAME KEY=VALUE [KEY=VALUE...]' [--candidate ...]
#                      [--seeds S] [--log-seeds S] [--tuning RANGES] [--validation RANGES]
#                      [--logs DIR] [--no-logs] [--jobs J] [--out DIR] [--no-build]
#
# 1. Rank. The shipped configuration and every candidate (its KEY=VALUE pairs go to
#    `mrslam slam --set`) run on the tuning worlds (RANGES like 1-20, the default; comma
#    separated) with filter seeds 1..S (default 10), and on the three logs with seeds
#    1..--log-seeds (default 10). A candidate passes if the median over the worlds of its
#    per-world mean ATE is lower than the shipped one's and each log's mean relations error
#    is within 10 % of the shipped one's (so each leave-one-log-out fold holds).
# 2. Veto. The passing candidate with the lowest median, and only that one, runs on the
#    validation worlds (default 1001-1020,2001-2020) beside the shipped configuration, with
#    the same seeds. It is chosen if its median there is not higher. The validation worlds
#    answer yes or no once: they never rank, so there is little in them to tune to.
#
# Each world is generated once (`mrslam sim --scenario generated:W --seed W`) and kept in
# --out DIR (default a temporary folder), with every trajectory and results.txt (rows:
# config world-or-log seed error). It prints one row per configuration and the verdict;
# the exit status is 0 whatever the verdict, 2 for bad arguments. --jobs J runs J at a
# time (default: the number of cores). The logs come from DIR (default
# $MRSLAM_DATASETS_DIR or ../shared/datasets); missing ones are left out, and said so.
# MRSLAM_BIN=DIR runs the binaries in DIR instead of build/bin. Candidates that tie for the
# lowest median: the first one given goes on.
set -euo pipefail
script=$(realpath "$0")
usage() { sed -n '2,27p' "$script"; }
die() { echo "protocol.sh: $*" >&2; exit 2; }

seeds=10; log_seeds=10; tuning=1-20; validation=1001-1020,2001-2020; logs=""; use_logs=1
jobs=$(nproc); out=""; build=1; names=(); specs=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --candidate|--seeds|--log-seeds|--tuning|--validation|--logs|--jobs|--out)
      [[ $# -ge 2 ]] || die "$1 needs a value" ;;
  esac
  case "$1" in
    --candidate)
      read -r -a words <<<"$2"
      [[ ${#words[@]} -ge 2 ]] || die "--candidate '$2': a name and at least one KEY=VALUE"
      [[ ${words[0]} =~ ^[A-Za-z0-9._-]+$ && ${words[0]} != shipped ]] ||
        die "--candidate '$2': the name (letters, digits, . _ -; not 'shipped') comes first"
      for w in "${words[@]:1}"; do
        [[ $w =~ ^[A-Za-z0-9_.]+=[^=]+$ ]] || die "--candidate '$2': '$w' is not KEY=VALUE"
      done
      for n in "${names[@]}"; do [[ $n != "${words[0]}" ]] || die "two candidates named ${words[0]}"; done
      names+=("${words[0]}"); specs+=("${words[*]:1}"); shift ;;
    --seeds) seeds=$2; shift ;;
    --log-seeds) log_seeds=$2; shift ;;
    --tuning) tuning=$2; shift ;;
    --validation) validation=$2; shift ;;
    --logs) logs=$2; shift ;;
    --no-logs) use_logs=0 ;;
    --jobs) jobs=$2; shift ;;
    --out) out=$2; shift ;;
    --no-build) build=0 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument $1 (see --help)" ;;
  esac
  shift
done
[[ ${#names[@]} -ge 1 ]] || die "no --candidate (see --help)"
for n in "$seeds" "$log_seeds" "$jobs"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || die "--seeds, --log-seeds and --jobs take whole numbers from 1, got '$n'"
done
# RANGES -> one world number per line.
expand() {
  local part
  IFS=, read -r -a parts <<<"$1"
  [[ ${#parts[@]} -ge 1 ]] || die "no worlds in '$1'"
  for part in "${parts[@]}"; do
    [[ $part =~ ^([0-9]+)(-([0-9]+))?$ ]] || die "'$1': ranges look like 1-20,1001-1020"
    local a=${BASH_REMATCH[1]} b=${BASH_REMATCH[3]:-${BASH_REMATCH[1]}}
    [[ $a -le $b ]] || die "'$part': the first world comes first"
    seq "$a" "$b"
  done | sort -nu  # each world once, however the ranges overlap
}
tuning_worlds=$(expand "$tuning")
validation_worlds=$(expand "$validation")
[[ -z "$out" ]] || { mkdir -p "$out"; out=$(realpath "$out"); }
[[ -z "$logs" ]] || logs=$(realpath "$logs")
[[ -z "${MRSLAM_BIN:-}" ]] || MRSLAM_BIN=$(realpath "$MRSLAM_BIN")
cd "$(dirname "$script")/.."
logs=${logs:-${MRSLAM_DATASETS_DIR:-../shared/datasets}}

source deploy/eval-common.sh
[[ $build -eq 0 ]] || build_eval_binaries
bin=${MRSLAM_BIN:-$(realpath build/bin)}
[[ -n "$out" ]] || out=$(mktemp -d /tmp/protocol.XXXXXX)
mkdir -p "$out/configs" "$out/worlds" "$out/runs"
results=$out/results.txt
: >"$results"

# Each configuration's overrides, one `--set` argument per line.
: >"$out/configs/shipped.args"
for i in "${!names[@]}"; do
  read -r -a pairs <<<"${specs[$i]}"  # split on blanks only: no globbing of the values
  for kv in "${pairs[@]}"; do printf -- '--set\n%s\n' "$kv"; done >"$out/configs/${names[$i]}.args"
done
log_names=()
if [[ $use_logs -eq 1 ]]; then
  for name in intel fr079 mit-csail; do
    if [[ -f $logs/$name.clf && -f $logs/$name.relations ]]; then log_names+=("$name")
    else echo "protocol.sh: no $logs/$name.clf or .relations: left out" >&2; fi
  done
fi

export bin out logs
# Stopped, it stops its runs too: xargs hands out no more work (the runs in flight finish).
trap 'pkill -TERM -P $$ || true; exit 130' INT
trap 'pkill -TERM -P $$ || true; exit 143' TERM
# One world, generated once, however many configurations run on it.
make_world() {
  local dir=$out/worlds/world.$1
  [[ -f $dir/truth.txt ]] && return 0
  mkdir -p "$dir"
  "$bin/mrslam" sim --scenario "generated:$1" --seed "$1" --out "$dir/run.rec" \
    --truth "$dir/truth.txt.part" >"$dir/sim.log" 2>&1 && mv "$dir/truth.txt.part" "$dir/truth.txt" ||
    echo "protocol.sh: the simulation of world $1 failed ($dir/sim.log)" >&2
}
# One run: prints "config item seed error" (nan where the run or its evaluation failed).
run_one() {
  local config=$1 item=$2 seed=$3 trajectory=$out/runs/$1.$2.$3.txt value=""
  local args=() extra=()
  mapfile -t args <"$out/configs/$config.args"
  if [[ $item =~ ^[0-9]+$ ]]; then
    local dir=$out/worlds/world.$item
    if [[ -f $dir/truth.txt ]] && "$bin/mrslam" slam --log "$dir/run.rec" --config \
         deploy/config/fastslam.pbtxt --seed "$seed" "${args[@]}" --quiet \
         --trajectory "$trajectory" >"$trajectory.log" 2>&1; then
      value=$(ate_of "$trajectory" "$dir/truth.txt")
    fi
    item=world-$item
  else
    mapfile -t extra < <(log_eval_args "$item")
    if "$bin/mrslam" slam --log "$logs/$item.clf" --config deploy/config/fastslam.pbtxt \
         --seed "$seed" "${args[@]}" --quiet --trajectory "$trajectory" >"$trajectory.log" 2>&1; then
      value=$(relations_of "$trajectory" "$logs/$item.relations" "${extra[@]}")
    fi
  fi
  echo "$config $item $seed ${value:-nan}"
}
export -f make_world run_one ate_of relations_of log_eval_args

# Runs CONFIGS on WORLDS (and the logs if the third argument is "logs"), appending to results.
run_all() {
  local configs=$1 worlds=$2 with_logs=$3
  # In the background, so that a signal reaches the trap above while they run.
  echo "$worlds" | xargs -P "$jobs" -I{} bash -c 'make_world {}' &
  wait $! || echo "protocol.sh: some worlds could not be made (see $out/worlds)" >&2
  {
    for c in $configs; do
      for w in $worlds; do for ((s = 1; s <= seeds; ++s)); do echo "$c $w $s"; done; done
      if [[ $with_logs == logs ]]; then
        for l in "${log_names[@]}"; do for ((s = 1; s <= log_seeds; ++s)); do echo "$c $l $s"; done; done
      fi
    done
  } | xargs -P "$jobs" -L 1 bash -c 'run_one "$0" "$1" "$2"' >>"$results" &
  wait $! || echo "protocol.sh: some runs failed (nan in $results)" >&2
}

# "config median worst" over WORLDS (a world with a failed run counts as failed: 1e9), and
# "config log mean" for each log, unrounded: the rule compares these, the table rounds.
summarise() {
  local worlds=$1
  awk -v worlds="$(echo $worlds)" '
    BEGIN { n = split(worlds, w, " "); for (i = 1; i <= n; ++i) want["world-" w[i]] = 1 }
    { key = $1 " " $2; if ($4 !~ /^[0-9.]+(e[-+]?[0-9]+)?$/) bad[key] = 1; else { sum[key] += $4; cnt[key]++ }
      configs[$1] = 1; if ($2 !~ /^world-/) logs[$1 " " $2] = 1 }
    END {
      for (c in configs) {
        m = 0
        for (item in want) { key = c " " item; if (!(key in cnt) && !(key in bad)) continue
          v[++m] = (key in bad) ? 1e9 : sum[key] / cnt[key] }
        for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
        if (m > 0) printf "%s median %.10g worst %.10g\n", c, (m % 2) ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2, v[m]
      }
      for (key in logs) printf "%s mean %.10g\n", key, (key in bad) ? 1e9 : sum[key] / cnt[key]
    }' "$results"
}
# Field F of the summary row whose first two fields are K.
figure() { awk -v k="$1" -v f="$2" '$1 " " $2 == k { print $f }' <<<"$3"; }
# A figure as the table shows it: 4 decimals, or "failed".
shown() { awk -v v="$1" 'BEGIN { if (v == "" || v + 0 >= 1e9) print "failed"; else printf "%.4f", v }'; }

echo "protocol.sh: tuning worlds $tuning, seeds 1..$seeds; logs ${log_names[*]:-none}${log_names[*]:+, seeds 1..$log_seeds}; validation worlds $validation; outputs in $out"
run_all "shipped ${names[*]}" "$tuning_worlds" logs
ranking=$(summarise "$tuning_worlds")

shipped_median=$(figure "shipped median" 3 "$ranking")
printf '%-16s %-22s' config "tuning median / worst"
for l in "${log_names[@]}"; do printf ' %-18s' "$l"; done
printf ' %s\n' verdict
best="" best_median="" best_spec=""
configs=(shipped "${names[@]}") config_specs=("" "${specs[@]}")
for k in "${!configs[@]}"; do
  c=${configs[$k]}
  median=$(figure "$c median" 3 "$ranking"); worst=$(figure "$c median" 5 "$ranking")
  printf '%-16s %-22s' "$c" "$(shown "$median") / $(shown "$worst") m"
  why=""
  [[ $c == shipped ]] || awk -v a="$median" -v b="$shipped_median" 'BEGIN { exit !(a < b) }' ||
    why="median not lower"
  for l in "${log_names[@]}"; do
    mean=$(figure "$c $l" 4 "$ranking"); base=$(figure "shipped $l" 4 "$ranking")
    ratio=$(awk -v a="$mean" -v b="$base" 'BEGIN { if (b > 0 && a < 1e9) printf "%.2f", a / b; else print "-" }')
    printf ' %-18s' "$(shown "$mean") ($ratio)"
    if [[ $c != shipped ]] && ! awk -v a="$mean" -v b="$base" 'BEGIN { exit !(a < 1e9 && a <= 1.10 * b) }'; then
      if [[ $ratio == - ]]; then why="${why:+$why, }$l failed"
      else why="${why:+$why, }$l +$(awk -v a="$mean" -v b="$base" 'BEGIN { printf "%.0f", (a / b - 1) * 100 }') %"; fi
    fi
  done
  if [[ $c == shipped ]]; then echo
  elif [[ -n $why ]]; then echo " refused: $why"
  else
    echo " passes"
    if [[ -z $best ]] || awk -v a="$median" -v b="$best_median" 'BEGIN { exit !(a < b) }'; then
      best=$c best_median=$median best_spec=${config_specs[$k]}
    fi
  fi
done

if [[ -z $best ]]; then
  echo "verdict: nothing chosen: no candidate passed the ranking"
  exit 0
fi
run_all "shipped $best" "$validation_worlds" no
check=$(summarise "$validation_worlds")
v_shipped=$(figure "shipped median" 3 "$check"); v_best=$(figure "$best median" 3 "$check")
echo "validation worlds $validation, seeds 1..$seeds: shipped $(shown "$v_shipped") / $(shown "$(figure "shipped median" 5 "$check")") m, $best $(shown "$v_best") / $(shown "$(figure "$best median" 5 "$check")") m (median / worst)"
if awk -v a="$v_best" -v b="$v_shipped" 'BEGIN { exit !(a <= b) }'; then
  echo "verdict: $best chosen ($best_spec)"
else
  echo "verdict: nothing chosen: $best passed the ranking and the validation worlds vetoed it"
fi
