#!/usr/bin/env bash
# The classroom app stops a slow reference at once, on a busy machine (CPU burners, one a core,
# run throughout): a scripted end (--seconds), SIGTERM and SIGINT end the run with its screenshot
# and exit 0, and key Q ends it, while the reference is far from done (at 640x360 it needs many
# minutes); switching the technique and editing a parameter in the config cancel it. A cancelled reference's threads
# finish only the pixels they are in, at most one a thread (`... (N pixels finished after it)`):
# counted, not timed. The times (signal or deadline to exit, the first estimate) are printed.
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

# run_until NAME STOP S LOG CMD...: starts CMD (stdout and stderr to LOG), which has --seconds S
# (its scripted end, S seconds after its first frame). STOP: "seconds" (that end), "term", "int"
# or "quit" (SIGTERM, SIGINT or key Q once the first estimate is shown and a second has passed),
# "edit" (rewrites edit.toml once the first estimate is shown) or "key" (presses N then); those
# two end with SIGTERM once the cancelled reference's stop is logged. Sets rc, stop_ms (the
# deadline, the signal, the key or the edit to the exit) and first_ms (the first estimate's time,
# from the log); a run still alive kGuardS after that moment is killed (rc 137).
run_until() {
  local stop=$2 s=$3 log=$4; shift 4
  "$@" >"$log" 2>&1 &
  local pid=$! t_run= t_stop= t_first= sent=
  while kill -0 $pid 2>/dev/null; do
    local t; t=$(now_ms)
    if [ -z "$t_run" ] && grep -q '^view: running' "$log"; then
      t_run=$((t - $(sed -n 's/^view: running (first frame after \([0-9]*\) ms)/\1/p' "$log")))
      t_stop=$((t_run + s * 1000))
    fi
    [ -z "$t_first" ] && grep -q '^view: reference pass ' "$log" && t_first=$t
    if [ -n "$t_first" ] && [ -z "$sent" ]; then
      case $stop in
        term | int) if [ $((t - t_first)) -ge 1000 ]; then kill -"${stop^^}" $pid; t_stop=$(now_ms); sent=1; fi ;;
        quit) if [ $((t - t_first)) -ge 1000 ]; then
                xdotool key --window "$(xdotool search --name 'shadelab view' | head -1)" q; t_stop=$(now_ms); sent=1
              fi ;;
        edit) sed -i 's/^roughness = 0.6/roughness = 0.5/' edit.toml; t_stop=$(now_ms); sent=1 ;;
        key) xdotool key --window "$(xdotool search --name 'shadelab view' | head -1)" n; t_stop=$(now_ms); sent=1 ;;
      esac
    elif [ -n "$sent" ] && [ "$sent" != done ]; then
      case $stop in
        edit | key) grep -q '^view: a cancelled reference stopped' "$log" && { kill -TERM $pid; sent=done; } ;;
      esac
    fi
    if [ -n "$t_stop" ] && [ $((t - t_stop)) -gt $((guard * 1000)) ]; then kill -KILL $pid; break; fi
    sleep 0.01
  done
  wait $pid; rc=$?
  stop_ms=$(( $(now_ms) - ${t_stop:-$(now_ms)} ))
  first_ms=$(sed -n 's/^view: reference pass [0-9]*\/[0-9]* of [^ ]* after \([0-9]*\) ms.*/\1/p' "$log" | head -1)
}

# stopped_after LOG WHAT: the pixels finished after the cancel, from the line "view: WHAT ..." (empty: none).
stopped_after() { sed -n "s/^view: $2 .*(\([0-9]*\) pixels finished after it)$/\1/p" "$1" | head -1; }

live_checks() {
  # A CPU burner a core, as other users' jobs: the stop must not depend on a free CPU.
  local burners=()
  for _ in $(seq "$(nproc)"); do bash -c 'while :; do :; done' & burners+=($!); done
  trap 'kill "${burners[@]}" 2>/dev/null' EXIT

  # The scripted end: --seconds (12: the first frame alone takes seconds on a loaded machine).
  run_until "seconds" seconds 12 seconds.log "$bin" view --lesson $lesson --size $size --seconds 12 --screenshot seconds.png
  local n; n=$(stopped_after seconds.log 'the reference stopped in pass')
  if [ $rc -eq 0 ] && [ -s seconds.png ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "--seconds 12: exit 0 with its screenshot, $stop_ms ms after the deadline; the reference $(grep -o 'stopped in pass [0-9/]*, [0-9]* ms' seconds.log) after it, $n pixels finished after it (first estimate after ${first_ms:-?} ms)"
  else bad "--seconds 12 (exit $rc, $stop_ms ms after the deadline, $n pixels after the end)" "$(tail -5 seconds.log)"; fi

  # SIGTERM and SIGINT while the reference renders, with a screenshot to write; key Q.
  local sig
  for sig in term int; do
    run_until "$sig" $sig 300 $sig.log "$bin" view --lesson $lesson --size $size --seconds 300 --screenshot $sig.png
    n=$(stopped_after $sig.log 'the reference stopped in pass')
    if [ $rc -eq 0 ] && [ -s $sig.png ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
      ok "SIG${sig^^}: exit 0 with its screenshot, $stop_ms ms after the signal; the reference $(grep -o 'stopped in pass [0-9/]*, [0-9]* ms' $sig.log) after it, $n pixels finished after it"
    else bad "SIG${sig^^} (exit $rc, $stop_ms ms after the signal, $n pixels after the end)" "$(tail -5 $sig.log)"; fi
  done
  run_until "quit" quit 300 quit.log "$bin" view --lesson $lesson --size $size --seconds 300
  n=$(stopped_after quit.log 'the reference stopped in pass')
  if [ $rc -eq 0 ] && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "key Q: exit 0, $stop_ms ms after the key; the reference $(grep -o 'stopped in pass [0-9/]*' quit.log), $n pixels finished after it"
  else bad "key Q (exit $rc, $stop_ms ms after the key, $n pixels after the end)" "$(tail -5 quit.log)"; fi

  # Switching the technique: key N through X once the first estimate is shown.
  run_until "switch" key 120 switch.log "$bin" view --lesson $lesson --size $size --seconds 120
  n=$(stopped_after switch.log 'a cancelled reference stopped')
  if [ $rc -eq 0 ] && grep -q '^view: technique ' switch.log && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "key n: the running reference is cancelled, $n pixels finished after it ($(grep -o 'stopped [^,]*, [0-9]* ms after its cancel' switch.log | head -1))"
  else bad "key n cancels the running reference (exit $rc, $n pixels after it)" "$(tail -5 switch.log)"; fi

  # Editing a parameter in the config (hot reload).
  sed "s|^file = .*|file = \"$src/media/world/sunrise.exr\"|" "$src/config/lessons/$lesson.toml" > edit.toml
  run_until "edit" edit 120 edit.log "$bin" view -c edit.toml --size $size --seconds 120
  n=$(stopped_after edit.log 'a cancelled reference stopped')
  if [ $rc -eq 0 ] && grep -q '^view: config reloaded' edit.log && [ -n "$n" ] && [ "$n" -le "$threads" ]; then
    ok "a parameter edited: the running reference is cancelled, $n pixels finished after it ($(grep -o 'stopped [^,]*, [0-9]* ms after its cancel' edit.log | head -1))"
  else bad "a parameter edited cancels the running reference (exit $rc, $n pixels after it)" "$(tail -5 edit.log)"; fi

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
