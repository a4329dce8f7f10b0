#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/reproduce --quick into a scratch folder: every file the results pages are made of comes
# out, the CSVs hold a row per method and coefficient count, the plots and pictures are PNGs, and
# the tables have a row per compared view. usage: reproduce_quick_test.sh <source dir> <build dir> <work dir>
set -euo pipefail
src=$1 build=$2 work=$3
fail() { echo "reproduce_quick_test: FAILED: $*" >&2; exit 1; }
rm -rf "$work"
"$src/scripts/reproduce" --quick --out "$work" --bin "$build" >"$work.log" 2>&1 || fail "exit $?: $(tail -20 "$work.log")"
for f in results-fig4.csv results-fig4.png results-fig4-baked.csv results-fig4-baked.png tables.md \
  images/results-compare-alpha-0.05.png images/results-heat-map-alpha-0.05.png measurements/results-compare-stats.json; do
  [ -s "$work/$f" ] || fail "$f was not written"
done
for f in results-fig4.png results-fig4-baked.png images/results-compare-alpha-0.05.png images/results-heat-map-alpha-0.05.png; do
  [ "$(head -c 8 "$work/$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$f is not a PNG"
done
# The quick sweeps: 4 methods x 2 coefficient counts, one roughness each.
for csv in results-fig4.csv results-fig4-baked.csv; do
  rows=$(tail -n +2 "$work/$csv" | grep -c '^0.05,\(ceob\|cpca\|ksvd\|sh\),[24],[0-9.]*,' || true)
  [ "$rows" -eq 8 ] || fail "$csv has $rows rows of the 8 expected: $(cat "$work/$csv")"
done
views=$(grep -c '^| \(CEOB\|CPCA\|SH\) | [0-9.]* | [0-9.]*:1 | [0-9]* |' "$work/tables.md" || true)
[ "$views" -eq 3 ] || fail "tables.md has $views view rows of 3: $(cat "$work/tables.md")"
# The heat maps differ from the plain views (the error view was switched on).
cmp -s "$work/images/results-compare-alpha-0.05.png" "$work/images/results-heat-map-alpha-0.05.png" && fail "the heat-map picture is the plain one"
echo "reproduce_quick_test: passed"
