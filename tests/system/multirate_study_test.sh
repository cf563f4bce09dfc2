#!/usr/bin/env bash
# deploy/multirate-study.sh end to end on one generated world with a slow laser and fast
# turns, one seed, offline and through the services (single-rate included, on the test's
# own DDS domain): a finite ATE for each mode and source, the services near the offline
# figure (the plumbing, not the equality: under a parallel ctest a scan may arrive late),
# the table's row, the figure; and bad arguments refused.
#   multirate_study_test.sh BIN_DIR DOMAIN
set -euo pipefail
bin=$1 domain=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

MRSLAM_BIN=$bin deploy/multirate-study.sh --no-build --first-world 1 --worlds 1 --seeds 1 \
  --periods 1.6 --turns fast --services --rate 10 --domain "$domain" --out "$work/out" \
  --doc "$work/doc/table.md" > "$work/log" 2>&1 || { cat "$work/log"; fail "multirate-study.sh failed"; }
cat "$work/log"
for mode in multi single; do
  off=$(awk -F'\t' -v m="$mode" '$3 == "offline" && $4 == m { print $5 }' "$work/out/rows.txt")
  svc=$(awk -F'\t' -v m="$mode" '$3 == "services" && $4 == m { print $5 }' "$work/out/rows.txt")
  awk -v o="$off" -v s="$svc" 'BEGIN { d = s - o; if (d < 0) d = -d; exit !(o > 0 && o < 10 && d <= 0.25 * o + 0.02) }' ||
    fail "$mode: offline '$off' m, services '$svc' m"
done
grep -q "^| laser 1.6 s, fast turns | offline | [0-9.]* | [0-9.]* | [01] of 1 worlds |" "$work/doc/table.md" ||
  fail "no table row"
[[ $(grep -c "<rect x=" "$work/doc/table.svg") -eq 2 ]] || fail "the figure should have two bars"
if deploy/multirate-study.sh --no-build --turns slow > "$work/bad" 2>&1; then fail "--turns slow accepted"; fi
grep -q "normal and fast" "$work/bad" || fail "message for --turns slow"
if deploy/multirate-study.sh --no-build --periods 1s > "$work/bad" 2>&1; then fail "--periods 1s accepted"; fi
echo "ok: multirate-study.sh"
