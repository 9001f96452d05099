#!/usr/bin/env bash
# The classroom app (`shadelab view`) under Xvfb + Mesa: its technique view matches the offscreen
# render of the same config, one technique per family; a broken config or shader edit is reported
# (file:line) while the app keeps running, and the fixed file is taken back.
# Usage: view_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
self=$(readlink -f "$0")
mode=main
[ "${1:-}" = live ] && { mode=live; shift; }
bin=$1 src=$2 work=$3
if [ $mode = main ]; then rm -rf "$work" && mkdir -p "$work"; fi
. "$(dirname "$0")/harness.sh"
cd "$work" || exit 1
xvfb() { xvfb-run -a -s "-screen 0 1600x900x24" "$@"; }

# Named tolerance kViewTolerance: the window's 8-bit pixels against `render`'s PNG. Both run the
# same llvmpipe shader; the display transform is GLSL (glsl/common/display.glsl) in the window
# and C++ in render, so exp2/pow differ by ulps and a value near a rounding boundary may land one
# 8-bit step away (measured: 1 pixel of 57600 off by 1/255). Allowed: 0.1% of pixels over 2/255,
# none over 8/255. A display 0.1 EV too bright must fail (checked below).
tol=(-fail 0.008 -failpercent 0.1 -hardfail 0.032)
size=320x180
viewX=428 viewY=28  # where the technique view sits in the window (panel 420 + gap 8; gap + label 20)
matches() { tail -1 <<<"$(idiff "${tol[@]}" "$1" "$2" 2>&1)" | grep -qE '^(PASS|WARNING)'; }
# The registry's names in its order, from `list --json` (the text is for people and changes).
listed() { "$bin" list --json | /usr/bin/python3 -c "import json, sys; [print(t['name'], t['family']) for t in json.load(sys.stdin)]"; }
first=$(listed | awk 'NR == 1 { print $1 }')
second=$(listed | awk 'NR == 2 { print $1 }')
if [ $mode = main ]; then
  "$bin" render -t "$first" --size $size -o "off-first.png" >/dev/null 2>&1
  "$bin" render -t "$second" --size $size -o "off-second.png" >/dev/null 2>&1
fi

# --- hot reload: break the config and a shader while the app runs, then fix them ------------
# Runs inside one xvfb-run (this script with "live" first), so that it knows the app's pid.
live_reload() {
  cd "$work" || exit 1
  sed "s|^file = .*|file = \"$src/media/world/city.exr\"|" "$src/config/default.toml" > live.toml
  cp live.toml good.toml
  mkdir -p glsl && cp -r "$src/glsl/." glsl/
  cp glsl/reflection/equirect_mirror.glsl good.glsl
  # What the app did from its --progress-json events (live.events); its errors from stderr, where a
  # person reads them.
  SHADELAB_GLSL_DIR=$PWD/glsl "$bin" view -c live.toml --size $size --seconds 300 --screenshot live.png \
    --progress-json live.events >live.out 2>live.err &
  local pid=$!
  wait_for() {  # wait_for FILE PATTERN: up to 30 s
    for _ in $(seq 300); do grep -qE "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1
  }
  alive() { kill -0 $pid 2>/dev/null; }
  wait_for live.events '"event":"running"' && ok "app running" || bad "app running" "$(cat live.out live.err)"
  local line; line=$(grep -n '^fov_y' live.toml | cut -d: -f1)
  sed -i 's/^fov_y = .*/fov_y = "wide"/' live.toml
  if wait_for live.err "config error.*live.toml:$line:[0-9]+: camera.fov_y must be a number"; then ok "broken config edit reported with file:line"
  else bad "broken config edit reported with file:line" "$(cat live.err)"; fi
  alive && ok "app alive after a broken config" || bad "app alive after a broken config" "$(cat live.err)"
  sed 's/^object = .*/object = "torus"/' good.toml > live.toml
  wait_for live.events '"event":"config reloaded"' && ok "fixed config reloaded" || bad "fixed config reloaded" "$(cat live.out)"
  sed -i 's/^vec3 shade(Surface s)/vec3 broken() { return nothing_here; }\nvec3 shade(Surface s)/' glsl/reflection/equirect_mirror.glsl
  if wait_for live.err 'shader error.*equirect_mirror.glsl:[0-9]+:[0-9]+: error'; then ok "broken shader edit reported with file:line"
  else bad "broken shader edit reported with file:line" "$(cat live.err)"; fi
  alive && ok "app alive after a broken shader" || bad "app alive after a broken shader"
  cp good.glsl glsl/reflection/equirect_mirror.glsl
  wait_for live.events '"event":"shaders recompiled","technique":"equirect-mirror"' && ok "fixed shader recompiled" || bad "fixed shader recompiled" "$(cat live.out)"
  # Real input through X (xdotool): key N, a left drag and the wheel orbit and zoom, key C resets.
  local win; win=$(xdotool search --name "shadelab view" | head -1)
  xdotool mousemove --window "$win" 900 150 key --window "$win" n
  wait_for live.events "\"event\":\"technique\",\"technique\":\"$second\"" && ok "X key N: the next technique" || bad "X key N: the next technique" "$(cat live.out)"
  xdotool mousedown 1; for _ in 1 2 3 4 5 6; do xdotool mousemove_relative 10 4; sleep 0.05; done; xdotool mouseup 1
  xdotool click 5; sleep 0.5; xdotool key --window "$win" s
  wait_for live.events '"event":"screenshot","file":"shadelab-view-1.png"' || bad "X key S: a screenshot"
  xdotool key --window "$win" c; sleep 0.5; xdotool key --window "$win" s
  wait_for live.events '"event":"screenshot","file":"shadelab-view-2.png"' || bad "X key S: a second screenshot"
  "$bin" render -c live.toml -t "$second" --size $size -o off-live.png >/dev/null 2>&1
  local crop="--cut ${size}+$viewX+$viewY"
  oiiotool shadelab-view-1.png $crop -o dragged.png && oiiotool shadelab-view-2.png $crop -o reset.png
  [ -s dragged.png ] && ! matches off-live.png dragged.png && ok "X drag and wheel: the camera moved" \
    || bad "X drag and wheel: the camera moved"
  matches off-live.png reset.png && ok "X key C: the config's camera again" || bad "X key C: the config's camera again"
  kill -TERM $pid
  wait $pid; local rc=$?
  [ $rc -eq 0 ] && [ -s live.png ] && ok "SIGTERM: a clean end (exit 0) with its screenshot" \
    || bad "SIGTERM: a clean end (exit $rc)" "$(cat live.out live.err)"
  echo "$passed passed, $failed failed"
}
if [ $mode = live ]; then live_reload; [ "$failed" -eq 0 ]; exit; fi


# --- the technique view against the offscreen render, one technique per family (its first in the registry) -
firsts=$(listed | awk '!seen[$2]++ { print $1 }')
[ -n "$firsts" ] && ok "one technique per family: $(echo $firsts)" || bad "no techniques listed"
for t in $firsts; do
  "$bin" render -t "$t" --size $size -o "off-$t.png" >/dev/null 2>&1 || bad "render $t"
  out=$(xvfb "$bin" view -t "$t" --size $size --frames 4 --screenshot "view-$t.png" --region technique 2>&1)
  rc=$?
  if [ $rc -eq 0 ] && [ -s "view-$t.png" ]; then ok "view $t: 4 frames and a technique screenshot"
  else bad "view $t (exit $rc)" "$out"; fi
  d=$(idiff "${tol[@]}" "off-$t.png" "view-$t.png" 2>&1)
  if grep -qE '^(PASS|WARNING)' <<<"$(tail -1 <<<"$d")"; then ok "view $t matches render $t (kViewTolerance)"
  else bad "view $t matches render $t (kViewTolerance)" "$d"; fi
  # The tolerance can fail: the same view with the display 0.1 EV brighter.
  rm -f "bright-$t.png"
  xvfb "$bin" view -t "$t" --size $size --set output.exposure=-0.9 --frames 2 --screenshot "bright-$t.png" \
    --region technique >/dev/null 2>&1
  d=$(idiff "${tol[@]}" "off-$t.png" "bright-$t.png" 2>&1)
  if [ -s "bright-$t.png" ] && grep -q '^FAILURE' <<<"$(tail -1 <<<"$d")"; then ok "kViewTolerance fails a view 0.1 EV too bright ($t)"
  else bad "kViewTolerance fails a view 0.1 EV too bright ($t)" "$d"; fi
done

# --- keys (scripted with --keys, one a frame, through the same actions as the keyboard) -------
for k in n d dc; do
  xvfb "$bin" view -t "$first" --size $size --keys $k --frames 4 --screenshot "keys-$k.png" --region technique >/dev/null 2>&1
done
matches off-second.png keys-n.png && ok "key n: the next technique ($second)" || bad "key n: the next technique ($second)"
[ -s keys-d.png ] && ! matches off-first.png keys-d.png && ok "key d: the camera orbits" || bad "key d: the camera orbits"
matches off-first.png keys-dc.png && ok "key c: the config's camera again" || bad "key c: the config's camera again"

# --- the whole window: panel and split view --------------------------------------------------
out=$(xvfb "$bin" view --size $size --frames 3 --screenshot window.png 2>&1)
if [ $? -eq 0 ] && iinfo window.png 2>/dev/null | grep -qE ' x '; then ok "window screenshot"
else bad "window screenshot" "$out"; fi
grep -qE 'technique render median [0-9.]+ ms' <<<"$out" && ok "frame time reported" || bad "frame time reported" "$out"

# --- refused before a window opens: one line, exit 1 ------------------------------------------
"$bin" view --help | grep -q -- '--screenshot' && ok "view --help" || bad "view --help"
err=$(xvfb "$bin" view --screenshot x.png 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q 'give --frames N or --seconds S' <<<"$err" && [ ! -e x.png ] && ok "--screenshot without a scripted end: refused" \
  || bad "--screenshot without a scripted end (exit $rc)" "$err"
printf '[environment]\nfile = "%s/media/world/city.exr"\n[technique]\nname = "equirect-mirror"\n[camera]\nfov_y = "wide"\n' "$src" > type.toml
err=$(xvfb "$bin" view -c type.toml --frames 1 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && grep -q 'type.toml:6:9: camera.fov_y must be a number' <<<"$err" && ok "broken config at start: file:line, exit 1" \
  || bad "broken config at start (exit $rc)" "$err"
err=$(env -u DISPLAY "$bin" view --frames 1 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q 'xvfb-run' <<<"$err" && ok "no display: one clear line, exit 1" || bad "no display (exit $rc)" "$err"
# A window larger than the screen: X's own error was 6 lines and an exit; now one line of ours.
err=$(xvfb "$bin" view --window 4000x3000 --frames 1 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] && [ "$(grep -c '^error:' <<<"$err")" -eq 1 ] && [ "$(grep -vc '^warning:' <<<"$err")" -eq 1 ] \
  && grep -q -- '--window 4000x3000 is larger than the screen (1600x900)' <<<"$err" \
  && ok "a window larger than the screen: one line, exit 1" || bad "a window larger than the screen (exit $rc)" "$err"

# --- hot reload (live_reload above), inside one xvfb-run ----------------------------------------
out=$(xvfb bash "$self" live "$bin" "$src" "$work" 2>&1)
echo "$out" | grep -v 'passed, .* failed'
passed=$((passed + $(grep -c '^ok   -' <<<"$out"))) failed=$((failed + $(grep -c '^FAIL -' <<<"$out")))
grep -qE '^[0-9]+ passed, 0 failed' <<<"$out" || bad "the live part ran to its end" "$out"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
