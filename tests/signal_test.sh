#!/usr/bin/env bash
# Outputs as one transaction: real runs killed with SIGINT, SIGTERM and every other signal that
# ends a process, at several moments, leave the output folder as it was (no staging folder, no
# .partial file, no new file); SIGKILL's staging is removed by the next run; Ctrl-C during the
# report step aborts the run; finished runs leave the whole set; concurrent runs on one output
# path each leave whole files.
# Usage: signal_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR
set -u
# An ignore inherited from the caller (a background job of a non-interactive shell) cannot be
# undone by bash, and every INT/QUIT case would pass as "finished before the signal": start
# again with both at their defaults.
[ -n "${SIGNAL_TEST_RESET:-}" ] || SIGNAL_TEST_RESET=1 exec env --default-signal=INT,QUIT bash "$0" "$@"
# Job control on: background jobs of a script otherwise start with SIGINT ignored.
set -m
bin=$1 src=$2 work=$3
. "$(dirname "$0")/harness.sh"
rm -rf "$work" && mkdir -p "$work"
cd "$work" || exit 1
env=$src/media/world/city.exr
# The reference cache (OUT/reference-cache) is not an output: a killed bench may leave the
# references it finished, each file whole (written under a unique name, then renamed).
listing() { find "$1" -mindepth 1 -not -path '*/reference-cache*' 2>/dev/null | sort; }

# kill_at NAME SIGNAL WHEN DIR CMD...: starts CMD, sends SIGNAL after WHEN seconds, or, when
# WHEN is a path pattern, as soon as a file matching it exists (a moment in the write phase);
# then DIR holds either exactly what it held before (killed) or the complete set (finished first).
kill_at() {
  local name=$1 sig=$2 when=$3 dir=$4 full=$5; shift 5
  local before; before=$(listing "$dir")
  "$@" >/dev/null 2>&1 &
  local pid=$!
  if [[ $when =~ ^[0-9.]+$ ]]; then sleep "$when"
  else
    for _ in $(seq 3000); do
      [ -n "$(find . -path "$when" -print -quit 2>/dev/null)" ] && break
      kill -0 $pid 2>/dev/null || break
      sleep 0.01
    done
  fi
  if [ "${to_group:-0}" = 1 ]; then kill -"$sig" -- -$pid 2>/dev/null  # as a terminal's Ctrl-C: the whole job
  else kill -"$sig" $pid 2>/dev/null; fi
  wait $pid; local rc=$?
  last_rc=$rc
  local after; after=$(listing "$dir")
  local stray; stray=$(find . -name '.shadelab-staging-*' -o -name '*.partial*' 2>/dev/null)
  if [ -n "$stray" ]; then bad "$name: temporaries left" "$stray"; return; fi
  if [ $rc -eq 0 ]; then
    ok "$name (finished before the signal)"; return
  fi
  local new; new=$(comm -13 <(echo "$before") <(echo "$after") | grep -c .)
  if [ "$before" = "$after" ]; then ok "$name (killed, exit $rc, folder as it was)"
  elif [ "$new" -eq "$full" ]; then ok "$name (killed, exit $rc, during the moves: the whole set of $full)"
  else bad "$name: killed (exit $rc) and $new of $full files are new" "$(diff <(echo "$before") <(echo "$after"))"; fi
}

# render -t all into a folder: killed early (precompute), mid (rendering) and late (writing).
ntech=$("$bin" list --json | /usr/bin/python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
mkdir -p r && echo old > r/keep.txt
moments=(0.3 '*/.shadelab-staging-*' '*/.shadelab-staging-*/*.png' '*/.shadelab-staging-*/*-torus.*')
signals=(INT TERM TERM INT)
for i in 0 1 2 3; do
  d=${moments[$i]}
  for s in ${signals[$i]}; do
    kill_at "render -t all, SIG$s at $d" $s "$d" r $((2 * ntech)) "$bin" render -t all -b cpu --object torus --size 160x90 -o r
    rm -f r/*.png r/*.exr
  done
done
# Every other signal that ends a process, while the files are written.
for s in HUP QUIT ALRM USR1 USR2 PIPE XCPU VTALRM PROF RTMIN+3; do
  kill_at "render -t all, SIG$s while writing" $s '*/.shadelab-staging-*/*.png' r $((2 * ntech)) "$bin" render -t all -b cpu --object torus --size 160x90 -o r
  rm -f r/*.png r/*.exr
done
# SIGKILL cannot be caught: its staging stays until the next run that writes beside it.
"$bin" render -t all -b cpu --object torus --size 160x90 -o r >/dev/null 2>&1 &
pid=$!
for _ in $(seq 3000); do [ -n "$(find r -path '*/.shadelab-staging-*/*.png' -print -quit)" ] && break; sleep 0.01; done
kill -KILL $pid; wait $pid 2>/dev/null
left=$(find r -maxdepth 1 -name '.shadelab-staging-*')
"$bin" render -t constant-ambient -b cpu --size 16x16 -o r >/dev/null 2>&1
if [ -n "$left" ] && [ -z "$(find r -maxdepth 1 -name '.shadelab-staging-*')" ]; then ok "SIGKILL's staging is removed by the next run"
else bad "SIGKILL's staging is removed by the next run" "left by SIGKILL: $left; after the next run: $(find r -maxdepth 1 -name '.shadelab-staging-*')"; fi
rm -f r/*.png r/*.exr
# A file over `ulimit -f` (SIGXFSZ ignored: a failed write): one error line naming the target,
# the folder as it was.
before=$(listing r)
err=$(bash -c 'ulimit -f 64; exec "$@"' sh "$bin" render -t all -b cpu --size 256x144 -o r 2>&1 >/dev/null); rc=$?
if [ $rc -ne 0 ] && [ "$(grep -c '^error:' <<<"$err")" -eq 1 ] && [ "$(grep -vc '^warning:' <<<"$err")" -eq 1 ] &&
   grep -q '^error: r/' <<<"$err" && ! grep -q 'shadelab-staging\|partial' <<<"$err" && [ "$before" = "$(listing r)" ] && [ -z "$(find r -name '.shadelab-staging-*')" ]; then
  ok "render over ulimit -f: one line (exit $rc), the folder as it was"; else bad "render over ulimit -f" "exit $rc: $err"; fi
"$bin" render -t all -b cpu --size 64x36 -o r >/dev/null 2>&1 && [ "$(ls r | grep -c png)" -eq "$(ls r | grep -c exr)" ] \
  && [ "$(ls r | grep -c png)" -gt 10 ] && ok "render -t all completes the whole set" || bad "render -t all completes the whole set"

# convert and prefilter, killed while they work.
mkdir -p c p
for d in 0.3 '*/.shadelab-staging-*'; do
  kill_at "convert, SIGTERM at $d" TERM "$d" c 1 "$bin" convert --from "$env" --to cube --size 1024 -o c/city.exr
  kill_at "prefilter, SIGINT at $d" INT "$d" p 8 "$bin" prefilter -e "$env" --size 256 --levels 8 -o p
  kill_at "prefilter, SIGTERM at $d" TERM "$d" p 8 "$bin" prefilter -e "$env" --size 256 --levels 8 -o p
  rm -rf c/* p/*
done

# bench into a folder holding an older report: killed at several moments, the report is
# either the old one or the new one, never a mix (bench.json's size is every image's size).
studio=$src/media/world/studio.exr
bench=("$bin" bench -t constant-ambient -t sh-irradiance -e "$studio" --backends osmesa --frames 1 -o b)
"${bench[@]}" --size 16x16 >/dev/null 2>&1 || bad "bench writes a report"
consistent() {
  local sz; sz=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["settings"]["size"])' b/bench.json 2>/dev/null) || return 1
  [ -s b/index.html ] || return 1
  # Renders and references are WxH (an -error.png has a scale bar below: its width only).
  local f; for f in b/img/*.png; do
    case $f in *-error.png) iinfo "$f" | grep -qE ":  *${sz%x*} x" || return 1 ;; *) iinfo "$f" | grep -qE "${sz/x/ x +}" || return 1 ;; esac
  done
}
sizes=(48x27 40x24 32x18 56x32)
k=0
for d in '*/.shadelab-staging-*/img/*.png' '*/.shadelab-staging-*/bench.csv' '*/.shadelab-staging-*/charts'; do
  kill_at "bench, SIGTERM at $d" TERM "$d" b 0 "${bench[@]}" --size ${sizes[$k]}
  consistent && ok "bench report is one run's after SIGTERM at $d" || bad "bench report is one run's after SIGTERM at $d" "$(ls -R b | head)"
  k=$((k + 1))
done
# Ctrl-C during the report step, sent to bench alone and to its whole job as a terminal does:
# the run aborts, the old report stays, no child lingers.
for g in 0 1; do
  old=$(cat b/bench.json | md5sum)
  to_group=$g kill_at "bench, SIGINT during the report step (to the $([ $g = 1 ] && echo job || echo process))" INT \
    '*/.shadelab-staging-*/charts' b 0 "${bench[@]}" --size 24x16
  # The charts take seconds: a run that still ends 0 after the signal ignored it.
  if [ "$last_rc" != 0 ] && [ "$(cat b/bench.json | md5sum)" = "$old" ]; then ok "the old report is kept after Ctrl-C in the report step"
  else bad "Ctrl-C in the report step committed the run (exit $last_rc)"; fi
  sleep 0.5
  pgrep -f "report.py b/.shadelab-staging" >/dev/null && bad "the report step's python outlived Ctrl-C" "$(pgrep -af report.py)"
done

# Concurrent runs on one output path: every file is whole (reads back) and no temporaries stay.
for i in 1 2 3 4; do "$bin" render -t equirect-mirror -b cpu --size 256x144 -o same >/dev/null 2>&1 & done
wait
stray=$(find same -name '.*' 2>/dev/null)
if [ -z "$stray" ] && iinfo -v same/equirect-mirror-sphere.exr >/dev/null 2>&1 && iinfo same/equirect-mirror-sphere.png >/dev/null 2>&1; then
  ok "4 concurrent renders to one folder: whole files, no temporaries"; else bad "4 concurrent renders to one folder" "$stray"; fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
