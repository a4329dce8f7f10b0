#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# slf-editor in a window (GLFW, ImGui's GLFW and OpenGL3 backends) under Xvfb: it opens the
# scene, draws frames while the first encode runs in the background, closes by itself
# (--quit-after) with exit 0, and saves its state; then SIGTERM closes a second run the normal
# way; xdotool's drag, wheel and key reach the panel through the backends. usage: slf_editor_window_test.sh <slf-editor> <scene.gltf> <work dir>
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
# The window's input through GLFW and ImGui's GLFW backend, driven by xdotool: a drag on the
# first view orbits the camera (and does not move the window), the wheel zooms, F flips view 1.
# The same run without input is the baseline; --window-stats writes the camera and the view
# settings as the window closes. A fresh folder each, so no imgui.ini moves the windows.
command -v xdotool >/dev/null || fail "xdotool is missing (scripts/install-deps installs it)"
cat >"$work/drive.sh" <<'DRIVE'
#!/usr/bin/env bash
# usage: drive.sh <editor> <scene> <config> <run dir> <0: no input | 1: input>
set -euo pipefail
editor=$1 scene=$2 config=$3 dir=$4 input=$5
cd "$dir"
"$editor" "$scene" --config "$config" --work w --size 64x48 --reference-spp 4 --quit-after 14 \
  --window-stats stats.json >run.txt 2>&1 &
pid=$!
if [ "$input" = 1 ]; then
  xdotool search --sync --name '^slf-editor$' >/dev/null
  sleep 2 # the first frames: the panel's windows are laid out
  # The first view's image is at about (404, 35)-(468, 83) (the Views window at 396, 8). Each
  # event waits for a frame, so ImGui sees the press, the moves and the release apart.
  # Generous waits: a frame may take a few hundred ms on llvmpipe while tests run beside it.
  xdotool mousemove 430 60; sleep 0.5
  xdotool mousedown 1; sleep 0.5
  for x in 450 480 510 540; do xdotool mousemove "$x" 60; sleep 0.3; done
  xdotool mouseup 1; sleep 0.5
  xdotool mousemove 430 60; sleep 0.5
  xdotool click 4; sleep 0.5 # wheel up: zoom in
  xdotool keydown f; sleep 0.5; xdotool keyup f; sleep 0.5 # held over frames: ImGui 1.86 polls key state
fi
wait "$pid"
DRIVE
chmod +x "$work/drive.sh"
for run in still driven; do
  mkdir -p "$work/$run"
  input=0; [ "$run" = driven ] && input=1
  xvfb-run -a -s "-screen 0 1920x1080x24" "$work/drive.sh" "$editor" "$scene" "$work/cook.json" "$work/$run" "$input" \
    || fail "$run run: exit $?: $(cat "$work/$run/run.txt")"
  [ -f "$work/$run/stats.json" ] || fail "$run run: no --window-stats written: $(cat "$work/$run/run.txt")"
done
# The numbers, with the base system's grep and awk (no python on a fresh machine).
value() { grep -o "\"$2\": [-0-9.eE+a-z]*" "$1" | head -1 | awk '{print $2}'; }
yaw0=$(value "$work/still/stats.json" yaw) yaw1=$(value "$work/driven/stats.json" yaw)
d0=$(value "$work/still/stats.json" distance) d1=$(value "$work/driven/stats.json" distance)
f0=$(value "$work/still/stats.json" flipped) f1=$(value "$work/driven/stats.json" flipped)
echo "slf_editor_window_test: yaw $yaw0 -> $yaw1, distance $d0 -> $d1, flipped $f0 -> $f1"
# 110 px of drag at 0.005 rad/px turns the orbit by -0.55 rad; one wheel step zooms by 0.9.
awk -v a="$yaw0" -v b="$yaw1" 'BEGIN { d = b - a + 0.55; exit !(d < 0.05 && d > -0.05) }' || fail "the drag did not orbit the camera"
awk -v a="$d0" -v b="$d1" 'BEGIN { r = b / a - 0.9; exit !(r < 0.001 && r > -0.001) }' || fail "the wheel did not zoom"
[ "$f0" = false ] && [ "$f1" = true ] || fail "F did not flip view 1"
echo "slf_editor_window_test: passed: $(grep -o 'closed after [0-9]* frames' "$work/out.txt"); drag, wheel and F reached the panel"
