#!/usr/bin/env bash
# The classroom app stops a slow reference at once, on a busy machine (CPU burners, one a core,
# run throughout): a scripted end (--seconds), SIGTERM and SIGINT end the run with its screenshot
# and exit 0, and key Q ends it, while the reference is far from done (at 640x360 it needs many
# minutes); switching the technique and editing a parameter in the config cancel it (the edit's run
# then ends by SIGTERM while the edited reference renders: one app start for both). A cancelled reference's threads
# finish only the pixels they are in, at most one a thread (the "stopped" event's pixels_after):
# counted, not timed. The times (signal or deadline to exit, the first estimate) are printed.
# What the app did is read from its --progress-json log (one JSON object a line), not from the
# lines it prints for people.
# Usage: view_stop_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
self=$(readlink -f "$0")
mode=main
[ "${1:-}" = live ] && { mode=live; shift; }
bin=$1 src=$2 work=$3
if [ $mode = main ]; then rm -rf "$work" && mkdir -p "$work"; fi
. "$(dirname "$0")/harness.sh"
cd "$work" || exit 1

# One of the slowest references of the lessons (with 27, 29, 34 and 35: in pass 6 of 8 after 20 s
# at 640x360): ggx-split-sum's, tens of ms a pixel.
lesson=28-split-sum-grazing
size=640x360
threads=${OMP_NUM_THREADS:-$(nproc)}
# Named bound kGuardS: a run that has not ended this long after its stop is killed and fails.
# The stop takes well under a second; the reference it must not wait for takes many minutes.
guard=30
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# event LOG NAME [KEY=JSON...] FIELD: FIELD of the first event NAME in the --progress-json LOG
# whose KEYs hold those JSON values (true, 3, "x"); empty when there is none.
event() {
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
log, name, *rest = sys.argv[1:]
field = rest.pop()
want = dict(kv.split("=", 1) for kv in rest)
for line in open(log):
    e = json.loads(line)
    if e.get("event") == name and all(json.dumps(e.get(k)) == v for k, v in want.items()):
        print(json.dumps(e.get(field)) if isinstance(e.get(field), bool) else e.get(field, ""))
        break
PY
}
# has LOG NAME: the log holds an event NAME (polled every 10 ms: grep, the app writes no spaces).
has() { grep -q "\"event\":\"$2\"" "$1" 2>/dev/null; }

# run_until NAME STOP S LOG END CMD...: starts CMD (stdout and stderr to LOG, its events to
# LOG.events), which has --seconds S (its scripted end, S seconds after its first frame). STOP:
# "seconds" (that end), "int" or "quit" (SIGINT or key Q once the first estimate is shown and a
# second has passed), "key" (presses N once the first estimate is shown; ends with SIGTERM once
# the cancelled reference's stop is logged) or "edit" (rewrites edit.toml then; once the cancelled
# reference's stop is logged and the edited one's first estimate shown, a second later it sends END:
# term or int; "-" for the others). Sets rc, stop_ms (the deadline, the signal or the key to the
# exit) and first_ms (the first estimate's time, from the events); a run still alive kGuardS after
# that moment is killed (rc 137).
run_until() {
  local stop=$2 s=$3 log=$4 end=${5^^}; shift 5
  local ev=$log.events
  rm -f "$ev"
  "$@" --progress-json "$ev" >"$log" 2>&1 &
  local pid=$! t_run= t_stop= t_first= t_next= sent=
  while kill -0 $pid 2>/dev/null; do
    local t; t=$(now_ms)
    if [ -z "$t_run" ] && has "$ev" running; then
      local ms; ms=$(event "$ev" running ms)
      t_run=$((t - ${ms%.*}))
      t_stop=$((t_run + s * 1000))
    fi
    [ -z "$t_first" ] && has "$ev" first && t_first=$t
    if [ -n "$t_first" ] && [ -z "$sent" ]; then
      case $stop in
        int) if [ $((t - t_first)) -ge 1000 ]; then kill -INT $pid; t_stop=$(now_ms); sent=1; fi ;;
        quit) if [ $((t - t_first)) -ge 1000 ]; then
                xdotool key --window "$(xdotool search --name 'shadelab view' | head -1)" q; t_stop=$(now_ms); sent=1
              fi ;;
        edit) sed -i 's/^roughness = 0.6/roughness = 0.5/' edit.toml; t_stop=$(now_ms); sent=1 ;;
        key) xdotool key --window "$(xdotool search --name 'shadelab view' | head -1)" n; t_stop=$(now_ms); sent=1 ;;
      esac
    elif [ "$sent" = 1 ]; then
      # The cancelled reference's stop, then the next reference's first estimate (a second event "first").
      case $stop in
        key) grep -q '"event":"stopped","at_end":false,"stopped":true' "$ev" && { kill -TERM $pid; sent=done; } ;;
        edit) if [ -z "$t_next" ]; then
                grep -q '"event":"stopped","at_end":false,"stopped":true' "$ev" &&
                  [ "$(grep -c '"event":"first"' "$ev")" -ge 2 ] && t_next=$t
              elif [ $((t - t_next)) -ge 1000 ]; then kill -"$end" $pid; t_stop=$(now_ms); sent=done; fi ;;
      esac
    fi
    if [ -n "$t_stop" ] && [ $((t - t_stop)) -gt $((guard * 1000)) ]; then kill -KILL $pid; break; fi
    sleep 0.01
  done
  wait $pid; rc=$?
  stop_ms=$(( $(now_ms) - ${t_stop:-$(now_ms)} ))
  first_ms=$(event "$log.events" first ms)
}

# stopped_after LOG AT_END: the pixels finished after the stop of a reference whose threads
# stopped in a pass, at its run's end (true) or at a cancel (false); empty: no such stop.
stopped_after() {
  local n; n=$(event "$1.events" stopped at_end="$2" stopped=true pixels_after)
  [ -n "$n" ] && [ "$(event "$1.events" stopped at_end="$2" stopped=true pass)" -ge 1 ] && echo "$n"
}
# stop_text LOG AT_END: "stopped in pass k/n, N ms" of that stop, for the report.
stop_text() {
  echo "stopped in pass $(event "$1.events" stopped at_end="$2" pass)/$(event "$1.events" stopped at_end="$2" passes), $(event "$1.events" stopped at_end="$2" ms) ms"
}

live_checks() {
  # A CPU burner a core, as other users' jobs: the stop must not depend on a free CPU.
  local burners=()
  for _ in $(seq "$(nproc)"); do bash -c 'while :; do :; done' & burners+=($!); done
  trap 'kill "${burners[@]}" 2>/dev/null' EXIT

  # The scripted end: --seconds (12: the first frame alone takes seconds on a loaded machine).
  run_until "seconds" seconds 12 seconds.log - "$bin" view --lesson $lesson --size $size --seconds 12 --screenshot seconds.png
  local n; n=$(stopped_after seconds.log true)
  if [ $rc -eq 0 ] && [ -s seconds.png ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "--seconds 12: exit 0 with its screenshot, $stop_ms ms after the deadline; the reference $(stop_text seconds.log true) after it, $n pixels finished after it (first estimate after ${first_ms:-?} ms)"
  else bad "--seconds 12 (exit $rc, $stop_ms ms after the deadline, $n pixels after the end)" "$(tail -5 seconds.log)"; fi

  # SIGINT while the reference renders, with a screenshot to write; key Q. (SIGTERM: after the edit below.)
  run_until "int" int 300 int.log - "$bin" view --lesson $lesson --size $size --seconds 300 --screenshot int.png
  n=$(stopped_after int.log true)
  if [ $rc -eq 0 ] && [ -s int.png ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "SIGINT: exit 0 with its screenshot, $stop_ms ms after the signal; the reference $(stop_text int.log true) after it, $n pixels finished after it"
  else bad "SIGINT (exit $rc, $stop_ms ms after the signal, $n pixels after the end)" "$(tail -5 int.log)"; fi
  run_until "quit" quit 300 quit.log - "$bin" view --lesson $lesson --size $size --seconds 300
  n=$(stopped_after quit.log true)
  if [ $rc -eq 0 ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "key Q: exit 0, $stop_ms ms after the key; the reference $(stop_text quit.log true), $n pixels finished after it"
  else bad "key Q (exit $rc, $stop_ms ms after the key, $n pixels after the end)" "$(tail -5 quit.log)"; fi

  # Switching the technique: key N through X once the first estimate is shown (the next one,
  # dfg-table, converges within a second: the run ends with SIGTERM once the cancel is logged).
  run_until "switch" key 120 switch.log - "$bin" view --lesson $lesson --size $size --seconds 120
  n=$(stopped_after switch.log false)
  if [ $rc -eq 0 ] && has switch.log.events technique && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "key n: the running reference is cancelled, $n pixels finished after it ($(stop_text switch.log false) after its cancel)"
  else bad "key n cancels the running reference (exit $rc, $n pixels after it)" "$(tail -5 switch.log)"; fi

  # Editing a parameter in the config (hot reload), then SIGTERM while the edited reference renders,
  # with a screenshot to write: one app start for both.
  sed "s|^file = .*|file = \"$src/media/world/sunrise.exr\"|" "$src/config/lessons/$lesson.toml" > edit.toml
  run_until "edit" edit 120 edit.log term "$bin" view -c edit.toml --size $size --seconds 120 --screenshot edit.png
  n=$(stopped_after edit.log false)
  if [ $rc -eq 0 ] && has edit.log.events "config reloaded" && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "a parameter edited: the running reference is cancelled, $n pixels finished after it ($(stop_text edit.log false) after its cancel)"
  else bad "a parameter edited cancels the running reference (exit $rc, $n pixels after it)" "$(tail -5 edit.log)"; fi
  n=$(stopped_after edit.log true)
  if [ $rc -eq 0 ] && [ -s edit.png ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "SIGTERM after the edit: exit 0 with its screenshot, $stop_ms ms after the signal; the reference $(stop_text edit.log true) after it, $n pixels finished after it"
  else bad "SIGTERM after the edit (exit $rc, $stop_ms ms after the signal, $n pixels after the end)" "$(tail -5 edit.log)"; fi

  local b; for b in "${burners[@]}"; do kill "$b"; done
  wait "${burners[@]}" 2>/dev/null
  echo "$passed passed, $failed failed"
}
if [ $mode = live ]; then live_checks; [ "$failed" -eq 0 ]; exit; fi

# Inside one xvfb-run: the runs above share its server.
out=$(xvfb-run -a -s "-screen 0 1600x900x24" bash "$self" live "$bin" "$src" "$work" 2>&1)
echo "$out" | grep -v 'passed, .* failed'
passed=$((passed + $(grep -c '^ok   -' <<<"$out"))) failed=$((failed + $(grep -c '^FAIL -' <<<"$out")))
grep -qE '^[0-9]+ passed, 0 failed' <<<"$out" || bad "the checks ran to their end" "$out"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
