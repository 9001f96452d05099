#!/usr/bin/env bash
# Every lesson (config/lessons/*.toml) renders offscreen, and the app opens each one under Xvfb
# (`view --lesson NAME`) and steps through all of them with the lesson keys; the caption is in
# the config and shown in the panel. An A|B run and the light keys run too.
# Usage: lessons_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
bin=$1 src=$2 work=$3
. "$(dirname "$0")/harness.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
xvfb() { xvfb-run -a -s "-screen 0 1600x900x24" "$@"; }
size=160x90

lessons=$(ls "$src"/config/lessons/*.toml)
n=$(wc -l <<<"$lessons")
[ "$n" -ge 17 ] && ok "$n lessons" || bad "at least 17 lessons, found $n"
for f in $lessons; do
  name=$(basename "$f" .toml)
  grep -q '^caption = ' "$f" && grep -q '^title = ' "$f" || bad "$name: [lesson] title and caption"
  out=$("$bin" render -c "$f" --size $size -o "$name.png" 2>&1)
  rc=$?
  [ $rc -eq 0 ] && [ -s "$name.png" ] && ok "render $name" || bad "render $name (exit $rc)" "$out"
done

# Lessons by name in the app (three: each app start costs seconds), then all of them through ]
# (one key a frame: every lesson is loaded and its technique drawn in the window).
for f in $(sed -n '1p;16p;$p' <<<"$lessons"); do
  name=$(basename "$f" .toml)
  out=$(xvfb "$bin" view --lesson "$name" --size 64x36 --frames 3 --screenshot "view-$name.png" --region technique 2>&1)
  rc=$?
  [ $rc -eq 0 ] && [ -s "view-$name.png" ] && ok "view --lesson $name" || bad "view --lesson $name (exit $rc)" "$out"
done
# The lessons stepped to, from the app's --progress-json log ("lesson" events), one a line.
keys=$(printf ']%.0s' $(seq "$n"))
out=$(xvfb "$bin" view --lesson 01 --size $size --keys "$keys[[" --frames $((n + 4)) --screenshot steps.png --progress-json steps.events 2>&1)
rc=$?
/usr/bin/python3 -c 'import json, sys
for line in open(sys.argv[1]):
    e = json.loads(line)
    if e["event"] == "lesson": print(e["config"])' steps.events > steps.txt 2>/dev/null
steps=$(grep -c . steps.txt)
[ $rc -eq 0 ] && [ "$steps" -eq $((n + 2)) ] && ok "] and [ step through every lesson ($steps steps, round the list)" \
  || bad "] and [ step through every lesson (exit $rc, $steps steps)" "$out"
[[ $(sed -n "${n}p" steps.txt) == */01-radiometry.toml ]] \
  && ok "] after the last lesson: the first again" || bad "] after the last lesson: the first again" "$(cat steps.txt)"
err=$("$bin" view --lesson nope --frames 1 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q 'no such lesson (known: 01-radiometry' <<<"$err" && ok "--lesson nope: refused, naming the lessons" \
  || bad "--lesson nope (exit $rc)" "$err"

# A|B: two techniques side by side (B's CPU twin), the difference in the error view.
out=$(xvfb "$bin" view --a hemisphere-sine --b hemisphere-exact --size $size --frames 3 --screenshot ab.png 2>&1)
[ $? -eq 0 ] && [ -s ab.png ] && ok "view --a hemisphere-sine --b hemisphere-exact" || bad "view --a --b" "$out"
err=$(xvfb "$bin" view --a hemisphere-sine --b nope --frames 1 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "unknown technique 'nope'" <<<"$err" && ok "--b nope: refused" || bad "--b nope (exit $rc)" "$err"

# The light keys move the selected light along its arc: the lit picture changes.
"$bin" render -c "$src/config/lessons/04-sphere-light.toml" --size $size -o arc0.png >/dev/null 2>&1
xvfb "$bin" view --lesson 04 --size $size --keys "........" --frames 10 --screenshot arc8.png --region technique >/dev/null 2>&1
xvfb "$bin" view --lesson 04 --size $size --frames 2 --screenshot arc-none.png --region technique >/dev/null 2>&1
d0=$(idiff -fail 0.008 -failpercent 0.1 -hardfail 0.032 arc0.png arc-none.png 2>&1 | tail -1)
d8=$(idiff -fail 0.008 -failpercent 0.1 -hardfail 0.032 arc0.png arc8.png 2>&1 | tail -1)
grep -qE '^(PASS|WARNING)' <<<"$d0" && grep -q '^FAILURE' <<<"$d8" && ok "key . moves the light along its arc" \
  || bad "key . moves the light along its arc" "$d0 / $d8"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
