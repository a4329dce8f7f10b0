#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# slf-editor in a window (GLFW, ImGui's GLFW and OpenGL3 backends) under Xvfb: it opens the
# scene, draws frames while the first encode runs in the background, closes by itself
# (--quit-after) with exit 0, and saves its state; then SIGTERM closes a second run the normal
# way. usage: slf_editor_window_test.sh <slf-editor> <scene.gltf> <work dir>
set -euo pipefail
editor=$1 scene=$2 work=$3
fail() { echo "slf_editor_window_test: FAILED: $*" >&2; exit 1; }
command -v xvfb-run >/dev/null || fail "xvfb-run is missing (scripts/install-deps installs xvfb)"
rm -rf "$work"
mkdir -p "$work"
cat >"$work/cook.json" <<'JSON'
{ "clusters": 2, "exemplars": 4, "sparsity": [4, 2, 2], "angular": "8x4", "resolution": 8, "spp": 8, "lod_levels": 2 }
JSON
rc=0
xvfb-run -a -s "-screen 0 1920x1080x24" "$editor" "$scene" --config "$work/cook.json" --work "$work/w" --size 64x48 \
  --reference-spp 4 --quit-after 8 >"$work/out.txt" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || fail "exit $rc: $(cat "$work/out.txt")"
grep -q "closed after [1-9][0-9]* frames" "$work/out.txt" || fail "no frames drawn: $(cat "$work/out.txt")"
[ -f "$work/w/editor-state.json" ] || fail "the state was not saved"
ls -d "$work"/w/000001-* >/dev/null 2>&1 || fail "the first encode did not run"
grep -q '"clusters": 2' "$work/w/editor-state.json" || fail "the saved state is not the settings: $(cat "$work/w/editor-state.json")"
# SIGTERM: the window closes the normal way and saves the state.
rm -f "$work/w/editor-state.json"
xvfb-run -a -s "-screen 0 1920x1080x24" timeout -s TERM 6 "$editor" "$scene" --work "$work/w" --size 64x48 \
  --reference-spp 4 >"$work/term.txt" 2>&1 || rc=$?
grep -q "closed after" "$work/term.txt" || fail "SIGTERM did not close the window the normal way: $(cat "$work/term.txt")"
[ -f "$work/w/editor-state.json" ] || fail "SIGTERM: the state was not saved"
echo "slf_editor_window_test: passed: $(grep -o 'closed after [0-9]* frames' "$work/out.txt")"
