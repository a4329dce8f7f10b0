#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Concurrent and killed cooks (CTest cooker.cook_faults; docs/reliability.md):
#
#   cook_faults_test.sh <slf-cook> <slf-info> <content scene.gltf> <work dir> [rounds] [kills]
#
# 1. Concurrency, `rounds` times: four slf-cook processes at once sharing one --cache, two on
#    scene A (into different folders) and two on scene B (a variant with another light
#    intensity). All succeed; every output validates; outputs of the same scene are
#    byte-identical, and identical to a cook with no cache at all.
# 2. SIGKILL, `kills` times, at a random moment of a cook that would replace a finished asset
#    (new light intensity, shared cache): the folder always holds either the previous outputs
#    or the new ones, complete and valid, never a mix or a torn file.
# 3. Corrupted cache entries (truncated, a flipped byte, emptied): a cook detects each as a miss,
#    rebuilds it, succeeds, and writes the bytes a cache-free cook writes.
# 4. A full disk, simulated by a file-size limit (ulimit -f): exit 3 naming the file, the
#    previous asset unchanged, no temporary left.
# Prints the counts it ran (for the docs' figures). Needs bash, cmp, sha256sum, sed, od.
set -euo pipefail
cook=$1 info=$2 scene=$3 work=$4 rounds=${5:-3} kills=${6:-12}
rm -rf "$work"
mkdir -p "$work"
fail() { echo "cook_faults_test: FAILED: $*" >&2; exit 1; }

# Small settings: about a second per cook on two cores.
opts=(--method ceob --resolution 8 --angular 8x4 --clusters 4 --exemplars 4 --sparsity 8,4,4 --spp 8
      --lod-levels 2 --threads 1 --quiet)
src=$(dirname "$scene")
stem=$(basename "$scene" .gltf)
mkdir -p "$work/scenes"
cp "$src/$stem.bin" "$work/scenes/"
variant() { # variant <name> <light intensity>: the scene with its first light's intensity set
  sed "0,/\"intensity\": *[0-9.]*/s//\"intensity\": $2/" "$scene" >"$work/scenes/$1.gltf"
  cmp -s "$scene" "$work/scenes/$1.gltf" && [ "$2" != "0.6" ] && fail "no intensity to vary in $scene"
  true
}
variant a 0.6
variant b 0.9
variant c 1.3

valid() { "$info" "$1" --validate >/dev/null || fail "$1 does not validate"; }

# References: every scene cooked alone, with no cache.
for s in a b c; do
  "$cook" "$work/scenes/$s.gltf" -o "$work/ref_$s" "${opts[@]}" >/dev/null 2>&1 || fail "reference cook of $s"
  valid "$work/ref_$s/$s.slf"
done

# ---- 1. concurrency ----
concurrent=0
for r in $(seq 1 "$rounds"); do
  cache="$work/cache_$r"
  pids=()
  for job in a:1 a:2 b:1 b:2; do
    s=${job%:*} k=${job#*:}
    "$cook" "$work/scenes/$s.gltf" -o "$work/round$r/${s}_$k" --cache "$cache" "${opts[@]}" \
      >"$work/round$r.$s$k.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || fail "round $r: a concurrent cook failed: $(cat "$work"/round$r.*.log)"; done
  concurrent=$((concurrent + 4))
  for job in a_1 a_2 b_1 b_2; do
    s=${job%_*}
    valid "$work/round$r/$job/$s.slf"
    cmp -s "$work/round$r/$job/$s.slf" "$work/ref_$s/$s.slf" || fail "round $r: $job differs from the cache-free cook"
    cmp -s "$work/round$r/$job/$s.gltf" "$work/ref_$s/$s.gltf" || fail "round $r: $job's glTF differs"
  done
  # The shared cache is whole: a fifth cook loads everything from it and still matches.
  "$cook" "$work/scenes/a.gltf" -o "$work/round$r/again" --cache "$cache" --report "$work/round$r/again.json" "${opts[@]}" >/dev/null
  grep -q '"bake_cache_hit": *true' "$work/round$r/again.json" || fail "round $r: the cache did not serve the bake"
  cmp -s "$work/round$r/again/a.slf" "$work/ref_a/a.slf" || fail "round $r: the cached re-cook differs"
  concurrent=$((concurrent + 1))
done

# ---- 2. SIGKILL while replacing an asset ----
out="$work/killed"
cache="$work/cache_kill"
"$cook" "$work/scenes/a.gltf" -o "$out" --cache "$cache" "${opts[@]}" >/dev/null
mkdir -p "$work/scenes/kill"
cp "$src/$stem.bin" "$work/scenes/kill/"
# Each victim cooks a new variant (another light intensity) under a's name into the same
# folder, so it really bakes and encodes (no cache hit) and which version the folder holds is
# visible. Kills land uniformly over the length of such a cook.
start=$(date +%s%N)
cp "$work/scenes/b.gltf" "$work/scenes/kill/a.gltf"
"$cook" "$work/scenes/kill/a.gltf" -o "$work/timing" "${opts[@]}" >/dev/null
span_ms=$(( ($(date +%s%N) - start) / 1000000 ))
finished=0 interrupted=0
for i in $(seq 1 "$kills"); do
  v=k$i
  variant "$v" "$(printf '0.%02d' $((40 + i)))"
  cp "$work/scenes/$v.gltf" "$work/scenes/kill/a.gltf"
  before_slf=$(sha256sum <"$out/a.slf") before_gltf=$(sha256sum <"$out/a.gltf")
  "$cook" "$work/scenes/kill/a.gltf" -o "$out" --cache "$cache" "${opts[@]}" >/dev/null 2>&1 &
  pid=$!
  delay_ms=$(( (RANDOM * 32768 + RANDOM) % (span_ms + 1) ))
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null && finished=$((finished + 1)) || interrupted=$((interrupted + 1))
  valid "$out/a.slf"
  after_slf=$(sha256sum <"$out/a.slf") after_gltf=$(sha256sum <"$out/a.gltf")
  if [ "$after_slf" != "$before_slf" ]; then
    "$cook" "$work/scenes/$v.gltf" -o "$work/ref_$v" "${opts[@]}" >/dev/null 2>&1 || fail "reference cook of $v"
    new_slf=$(sha256sum <"$work/ref_$v/$v.slf")
    [ "$after_slf" = "$new_slf" ] || fail "kill $i after ${delay_ms} ms: a.slf is neither the previous asset nor the new one"
  fi
  # The glTF is written after the .slf (docs/cook.md): it may lag by one version, never lead.
  [ "$after_gltf" = "$before_gltf" ] || [ "$after_slf" != "$before_slf" ] ||
    fail "kill $i: the glTF changed while the asset did not"
done
# After every kill, the cache and the folder still give a correct cook.
cp "$work/scenes/c.gltf" "$work/scenes/kill/a.gltf"
"$cook" "$work/scenes/kill/a.gltf" -o "$out" --cache "$cache" "${opts[@]}" >/dev/null || fail "the cook after the kills failed"
cmp -s "$out/a.slf" "$work/ref_c/c.slf" || fail "the cook after the kills differs from a clean cook"

# ---- 3. corrupted cache entries ----
corrupted=0
for damage in truncate flip empty; do
  for entry in "$cache"/*.rawslf "$cache"/*.enc.slf "$cache"/*.clusters; do
    [ -f "$entry" ] || continue
    size=$(stat -c %s "$entry")
    case $damage in
      truncate) truncate -s $((size / 2)) "$entry" ;;
      flip) printf '\xff' | dd of="$entry" bs=1 seek=$((size / 3)) conv=notrunc status=none ;;
      empty) : >"$entry" ;;
    esac
    corrupted=$((corrupted + 1))
  done
  "$cook" "$work/scenes/kill/a.gltf" -o "$out" --cache "$cache" --report "$work/$damage.json" "${opts[@]}" >/dev/null ||
    fail "cook over $damage cache entries failed"
  grep -q '"bake_cache_hit": *false' "$work/$damage.json" || fail "a $damage bake entry was used"
  cmp -s "$out/a.slf" "$work/ref_c/c.slf" || fail "the cook over $damage cache entries differs from a clean cook"
done

temps=$(find "$out" "$cache" -name '*.tmp-*' | wc -l)
# ---- 4. a full disk: the file-size limit stops the write part-way, as a full disk would ----
full_before=$(sha256sum <"$out/a.slf")
# Killed cooks above may have left temporaries in $out; only new ones count against the full-disk cook.
temps_before=$(find "$out" -name '*.tmp-*' | sort)
cp "$work/scenes/b.gltf" "$work/scenes/kill/a.gltf"
rc=0
(ulimit -f 2; exec "$cook" "$work/scenes/kill/a.gltf" -o "$out" "${opts[@]}") >/dev/null 2>"$work/full.err" || rc=$?
[ "$rc" -eq 3 ] || fail "a cook past the file-size limit exited $rc, expected 3 (I/O): $(cat "$work/full.err")"
grep -q "a.slf.*File too large" "$work/full.err" || fail "the full-disk message does not name the file: $(cat "$work/full.err")"
[ "$(sha256sum <"$out/a.slf")" = "$full_before" ] || fail "a cook past the file-size limit changed the previous asset"
temps_after=$(find "$out" -name '*.tmp-*' | sort)
[ "$temps_after" = "$temps_before" ] ||
  fail "a cook past the file-size limit left a temporary behind: $(comm -13 <(echo "$temps_before") <(echo "$temps_after"))"

echo "cook_faults_test: passed: $concurrent concurrent cooks in $rounds rounds, $kills kills ($interrupted interrupted, $finished finished first; cook ${span_ms} ms), $corrupted corrupted cache entries; $temps temporaries left by killed cooks (never read)"
