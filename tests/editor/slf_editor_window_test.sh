#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# slf-editor in a window (GLFW, ImGui's GLFW and OpenGL3 backends) under Xvfb: it opens the
# scene, draws frames while the first encode runs in the background, closes by itself
# (--quit-after) with exit 0, and saves its state; then SIGTERM closes a second run the normal
# way; started with no scene, it opens one dropped on its window through XDND (xdnd_drop);
# xdotool's drag, wheel and key reach the panel through the backends.
# usage: slf_editor_window_test.sh <slf-editor> <scene.gltf> <work dir> <xdnd_drop>
set -euo pipefail
editor=$1 scene=$2 work=$3 xdnd_drop=$4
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
# A drop: started with no scene, the editor shows its open screen; xdnd_drop drops the scene on
# the window through XDND as a file manager would (GLFW's drop callback), and the editor opens
# it and starts its first encode. --quit-after counts from the window's start, the open screen
# included, so it only ends a run whose drop or encode never came; once the encode's folder is
# there, SIGTERM closes the window (a second or two, not the whole --quit-after). A panel (an
# open scene) writes --window-stats, naming its scene.
cat >"$work/drop.sh" <<'DROP'
#!/usr/bin/env bash
# usage: drop.sh <editor> <xdnd_drop> <scene> <config> <run dir>
set -euo pipefail
editor=$1 drop=$2 scene=$3 config=$4 dir=$5
cd "$dir"
"$editor" --config "$config" --work w --size 64x48 --reference-spp 4 --quit-after 30 \
  --window-stats stats.json >run.txt 2>&1 &
pid=$!
rc=0
"$drop" slf-editor "$scene" >drop.txt 2>&1 || rc=$?
if [ "$rc" -eq 0 ]; then
  for _ in $(seq 100); do ls -d w/000001-* >/dev/null 2>&1 && break; sleep 0.2; done
fi
kill -TERM "$pid" 2>/dev/null || true
wait "$pid" || exit $?
exit "$rc"
DROP
chmod +x "$work/drop.sh"
mkdir -p "$work/drop"
rc=0
xvfb-run -a -s "-screen 0 1920x1080x24" "$work/drop.sh" "$editor" "$xdnd_drop" "$scene" "$work/cook.json" "$work/drop" || rc=$?
[ "$rc" -eq 0 ] || fail "drop run: exit $rc: $(cat "$work/drop/drop.txt" "$work/drop/run.txt" 2>/dev/null)"
[ -f "$work/drop/stats.json" ] || fail "drop run: no scene was opened (no --window-stats): $(cat "$work/drop/drop.txt" "$work/drop/run.txt")"
grep -qF "\"scene\": \"$(realpath -s "$scene")\"" "$work/drop/stats.json" \
  || fail "drop run: not the dropped scene: $(grep '"scene"' "$work/drop/stats.json")"
ls -d "$work"/drop/w/000001-* >/dev/null 2>&1 || fail "drop run: the dropped scene was not encoded: $(cat "$work/drop/run.txt")"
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
echo "slf_editor_window_test: passed: $(grep -o 'closed after [0-9]* frames' "$work/out.txt"); a dropped scene opened; drag, wheel and F reached the panel"
