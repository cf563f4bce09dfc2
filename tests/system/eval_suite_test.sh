#!/usr/bin/env bash
# deploy/eval-suite.sh end to end on two generated worlds, one seed, offline and through the
# services (on the test's own DDS domain): one row per world and source with a finite ATE,
# the services' figure near the offline one (the suite measures them equal on an idle
# machine; under a parallel ctest a scan may arrive late, so this checks the plumbing, not
# the equality), the suite's median line, the Markdown table and its SVG figure; and bad
# arguments refused.
#   eval_suite_test.sh BIN_DIR DOMAIN
set -euo pipefail
bin=$1 domain=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

MRSLAM_BIN=$bin deploy/eval-suite.sh --no-build --no-logs --domain "$domain" \
  --first-world 1 --worlds 2 --seeds 1 --services --rate 10 --out "$work/out" \
  --doc "$work/doc/table.md" > "$work/log" 2>&1 || { cat "$work/log"; fail "eval-suite.sh failed"; }
cat "$work/log"
for w in 1 2; do
  for source in offline services; do
    row=$(grep "^| world-$w | ATE | $source |" "$work/doc/table.md") || fail "no $source row for world $w"
    ate=$(echo "$row" | awk -F'|' '{ print $5 }' | tr -d ' ')
    awk -v a="$ate" 'BEGIN { exit !(a + 0 > 0 && a + 0 < 5) }' || fail "world $w $source ATE '$ate'"
  done
  off=$(grep "^| world-$w | ATE | offline |" "$work/doc/table.md" | awk -F'|' '{ print $5 }')
  svc=$(grep "^| world-$w | ATE | services |" "$work/doc/table.md" | awk -F'|' '{ print $5 }')
  awk -v o="$off" -v s="$svc" 'BEGIN { d = s - o; if (d < 0) d = -d; exit !(d <= 0.25 * o + 0.02) }' ||
    fail "world $w: services $svc m, offline $off m"
done
grep -q "^Suite, offline: 2 worlds, median ATE [0-9.]* m, worst world [0-9.]* m" "$work/doc/table.md" ||
  fail "no suite line"
grep -q "<svg" "$work/doc/table.svg" || fail "no figure"
[[ $(grep -c "<rect x=" "$work/doc/table.svg") -eq 2 ]] || fail "the figure should have one bar per world"
if deploy/eval-suite.sh --no-build --seeds x > "$work/bad" 2>&1; then fail "--seeds x accepted"; fi
grep -q "whole numbers" "$work/bad" || fail "message for --seeds x"
if deploy/eval-suite.sh --no-build --services --set seed=2 > "$work/bad" 2>&1; then
  fail "--set with --services accepted"
fi
echo "ok: eval-suite.sh"
