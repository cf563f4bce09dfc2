#!/usr/bin/env bash
# The article's claim (a), multirate more accurate than single-rate, across the generated
# suite (issue #18): each world of the suite is run again with a slower laser and with
# faster turns, and each run is estimated both ways with the shipped configuration.
#
#   deploy/multirate-study.sh [--worlds N] [--first-world W] [--seeds S]
#                             [--periods "0.4 0.8 1.6"] [--turns "normal fast"]
#                             [--services] [--rate X] [--domain D] [--out DIR] [--doc FILE]
#                             [--no-build]
#
# Worlds W..W+N-1 (default the held-out 1001-1020, `mrslam sim --scenario generated:W`);
# for each laser period P (s; jitter 5 % of it) and turn style (normal: the wheelchair's
# 0.6 rad/s; fast: 1.2 rad/s, twice the yaw acceleration, half the slowdown in curves),
# the run is simulated once (seed W) and estimated by `mrslam slam --config
# deploy/config/fastslam.pbtxt --rate-mode multi` and `--rate-mode single` (the article's
# single-rate baseline: the filter predicted only at the scans, inputs held by ZOH) with
# filter seeds 1..S (default 2). ATE (RMSE, m) against the simulated truth. --services runs
# each (seed 1) through the services as well (deploy/live_eval.sh at --rate X, default 10,
# with --single-rate for the baseline), on DDS domain D (default 64).
#
# Prints, per condition, the median ATE of each mode over the worlds (per world: mean of
# the seeds), in how many worlds multirate is better, and the median of the per-world
# ratio single / multi; --doc FILE writes that as Markdown with an SVG figure beside it.
# MRSLAM_BIN=DIR runs the binaries in DIR instead of build/bin.
set -euo pipefail
script=$(realpath "$0")
usage() { sed -n '2,23p' "$script"; }

worlds=20; first_world=1001; seeds=2; periods="0.4 0.8 1.6"; turns="normal fast"
services=0; rate=10; domain=64; out=""; doc=""; build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --worlds) worlds="$2"; shift ;;
    --first-world) first_world="$2"; shift ;;
    --seeds) seeds="$2"; shift ;;
    --periods) periods="$2"; shift ;;
    --turns) turns="$2"; shift ;;
    --services) services=1 ;;
    --rate) rate="$2"; shift ;;
    --domain) domain="$2"; shift ;;
    --out) out="$2"; shift ;;
    --doc) doc="$2"; shift ;;
    --no-build) build=0 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "multirate-study.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for n in "$worlds" "$first_world" "$seeds"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "multirate-study.sh: --worlds, --first-world and --seeds take whole numbers, got $n" >&2; exit 2; }
done
for p in $periods; do
  [[ "$p" =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "multirate-study.sh: --periods takes seconds, got $p" >&2; exit 2; }
done
for t in $turns; do
  [[ "$t" == normal || "$t" == fast ]] || { echo "multirate-study.sh: --turns takes normal and fast, got $t" >&2; exit 2; }
done
[[ -z "$out" ]] || { mkdir -p "$out"; out=$(realpath "$out"); }
[[ -z "$doc" ]] || { mkdir -p "$(dirname "$doc")"; doc=$(realpath "$doc"); }
cd "$(dirname "$script")/.."

source deploy/eval-common.sh
[[ $build -eq 0 ]] || build_eval_binaries
bin=${MRSLAM_BIN:-build/bin}
[[ -n "$out" ]] || out=$(mktemp -d /tmp/multirate_study.XXXXXX)
rows=$out/rows.txt
: >"$rows"


echo "multirate-study.sh: worlds $first_world..$((first_world + worlds - 1)), laser periods $periods s, turns $turns, seeds 1..$seeds$([[ $services -eq 1 ]] && echo ", and the services at ${rate}x"), outputs in $out"
for ((w = first_world; w < first_world + worlds; ++w)); do
  for period in $periods; do
    for turn in $turns; do
      condition="laser ${period} s, ${turn} turns"
      dir=$out/world.$w.$period.$turn
      mkdir -p "$dir"
      scenario_set=(--set "sensors.laser.timing.period_s=$period"
                    --set "sensors.laser.timing.jitter_s=$(awk -v p="$period" 'BEGIN { print p * 0.05 }')")
      [[ $turn == normal ]] || scenario_set+=(--set robot.max_yaw_rate=1.2
        --set robot.max_yaw_acceleration=2.4 --set robot.curvature_slowdown=1.0)
      "$bin/mrslam" sim --scenario "generated:$w" --seed "$w" "${scenario_set[@]}" \
        --out "$dir/run.rec" --truth "$dir/truth.txt" >"$dir/sim.log" 2>&1 ||
        { echo "multirate-study.sh: the simulation failed ($dir/sim.log)" >&2; exit 1; }
      for mode in multi single; do
        values=()
        for ((seed = 1; seed <= seeds; ++seed)); do
          "$bin/mrslam" slam --log "$dir/run.rec" --config deploy/config/fastslam.pbtxt \
            --rate-mode "$mode" --seed "$seed" --quiet --trajectory "$dir/$mode.$seed.txt" \
            >"$dir/$mode.$seed.log" 2>&1 || true
          v=$(ate_of "$dir/$mode.$seed.txt" "$dir/truth.txt"); values+=("${v:-nan}")
        done
        printf '%s\t%s\toffline\t%s\t%s\n' "$w" "$condition" "$mode" "${values[*]}" >>"$rows"
        if [[ $services -eq 1 ]]; then
          single=(); [[ $mode == multi ]] || single=(--single-rate)
          deploy/live_eval.sh "$dir/run.rec" --truth "$dir/truth.txt" --seeds 1 --rate "$rate" \
            --domain "$domain" --out "$dir/live.$mode" --no-build "${single[@]}" \
            >"$dir/live.$mode.txt" 2>&1 || echo "multirate-study.sh: live_eval.sh failed ($dir/live.$mode.txt)" >&2
          v=$(awk '$1 ~ /^[0-9]+$/ { print $2 }' "$dir/live.$mode.txt")
          printf '%s\t%s\tservices\t%s\t%s\n' "$w" "$condition" "$mode" "${v:-nan}" >>"$rows"
        fi
      done
      grep -P "^$w\t$condition\t" "$rows" | tr '\t' ' '
    done
  done
done

# Per condition and source: the median of each mode's per-world mean, multirate's wins, and
# the median ratio single / multi.
table=$out/table.md
awk -F'\t' '
  function mean(s,   f, n, i, t) { n = split(s, f, " "); t = 0; for (i = 1; i <= n; ++i) { if (f[i] == "nan") return 1e9; t += f[i] } return t / n }
  function median(a, n,   i, j, t, b) { for (i = 1; i <= n; ++i) b[i] = a[i]
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (b[j] < b[i]) { t = b[i]; b[i] = b[j]; b[j] = t }
    return (n % 2) ? b[(n + 1) / 2] : (b[n / 2] + b[n / 2 + 1]) / 2 }
  { key = $2 "\t" $3; if (!(key in seen)) { seen[key] = 1; order[++keys] = key }
    value[key, $1, $4] = mean($5); worlds[key, $1] = 1; if (!((key, $1) in listed)) { listed[key, $1] = 1; wl[key, ++nw[key]] = $1 } }
  END {
    print "| condition | source | multirate median ATE (m) | single-rate median ATE (m) | multirate better in | median single / multi |"
    print "|---|---|---|---|---|---|"
    for (k = 1; k <= keys; ++k) {
      key = order[k]; n = 0; wins = 0
      for (i = 1; i <= nw[key]; ++i) {
        w = wl[key, i]; m = value[key, w, "multi"]; s = value[key, w, "single"]
        n++; mm[n] = m; ss[n] = s; rr[n] = (m > 0 && m < 1e9 && s < 1e9) ? s / m : 0; if (m < s) wins++
      }
      split(key, c, "\t")
      printf "| %s | %s | %.3f | %.3f | %d of %d worlds | %.2f |\n", c[1], c[2], median(mm, n), median(ss, n), wins, n, median(rr, n)
    }
  }' "$rows" >"$table"
cat "$table"

if [[ -n "$doc" ]]; then
  cp "$table" "$doc"
  # The figure: per condition (offline), the two medians as bars, log scale 1 cm to 10 m.
  awk -F'|' 'NR > 2 && $3 ~ /offline/ { print $2 "|" $4 "|" $5 }' "$table" | awk -F'|' '
    function y(v) { if (v < 0.01) v = 0.01; if (v > 10) v = 10; return 30 + (1 - log(v) / log(10)) / 3 * 300 }
    { c[NR] = $1; m[NR] = $2 + 0; s[NR] = $3 + 0 }
    END {
      W = 80 + NR * 90
      printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"420\" font-family=\"sans-serif\" font-size=\"11\">\n", W
      printf "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
      printf "<text x=\"60\" y=\"16\">median ATE over the worlds: multirate (blue) and single-rate (orange), log scale</text>\n"
      split("0.01 0.05 0.1 0.5 1 10", t, " ")
      for (i = 1; i <= 6; ++i) {
        printf "<line x1=\"55\" x2=\"%d\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#cccccc\"/>\n", W - 10, y(t[i]), y(t[i])
        printf "<text x=\"8\" y=\"%.1f\">%s m</text>\n", y(t[i]) + 4, t[i]
      }
      for (i = 1; i <= NR; ++i) {
        x = 70 + (i - 1) * 90
        printf "<rect x=\"%d\" y=\"%.1f\" width=\"30\" height=\"%.1f\" fill=\"#4060c0\"/>\n", x, y(m[i]), 330 - y(m[i])
        printf "<rect x=\"%d\" y=\"%.1f\" width=\"30\" height=\"%.1f\" fill=\"#e08020\"/>\n", x + 32, y(s[i]), 330 - y(s[i])
        gsub(/^ +| +$/, "", c[i]); split(c[i], words, ", ")
        printf "<text x=\"%d\" y=\"348\">%s</text><text x=\"%d\" y=\"362\">%s</text>\n", x, words[1], x, words[2]
      }
      print "</svg>"
    }' >"${doc%.*}.svg"
  echo "multirate-study.sh: wrote $doc and ${doc%.*}.svg"
fi
