#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/, clang-14 with ASan + UBSan) and runs each for a
# bounded time: `bash scripts/fuzz.sh` (60 s each), `FUZZ_SECONDS=600 bash scripts/fuzz.sh config`
# by hand. Fails on any crash, leak, sanitizer report or non-finite output (the harnesses abort
# on those). The corpus in tests/fuzz/corpus/<harness>/ seeds a working copy under build-fuzz/;
# FUZZ_MERGE=1 merges what was found back into the repository's corpus (kept small).
# Needs clang-14 and libFuzzer's runtime (libclang-rt-14-dev, which -fsanitize=fuzzer links;
# Debian's libfuzzer-14-dev holds the same library): installed here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${FUZZ_SECONDS:-60}
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(config dirs results image cache)
# The optional fuzzing packages (not in scripts/setup.sh's list: the Quick start needs none of them).
missing=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || { echo "fuzz: missing ${missing[*]}; run as root or apt-get install them" >&2; exit 1; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
nice -n 5 cmake --build build-fuzz -j2 --target $(printf 'fuzz_%s ' "${harnesses[@]}") >/dev/null
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for h in "${harnesses[@]}"; do
  work=build-fuzz/corpus/$h art=build-fuzz/artifacts/$h
  mkdir -p "$work" "$art"
  cp -n tests/fuzz/corpus/$h/* "$work"/ 2>/dev/null || true
  dict=(); [ -f tests/fuzz/$h.dict ] && dict=(-dict=tests/fuzz/$h.dict)
  log=build-fuzz/$h.log
  # -close_fd_mask=2: the harness's own stderr (sanitise warnings) is muted; libFuzzer's and
  # the sanitizers' reports still print.
  if build-fuzz/fuzz_$h "$work" "${dict[@]}" -max_total_time="$secs" -rss_limit_mb=4096 -malloc_limit_mb=2048 \
       -timeout=20 -max_len=65536 -close_fd_mask=2 -artifact_prefix="$art/" -print_final_stats=1 >"$log" 2>&1; then
    echo "fuzz $h: ok  $(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$log" | tail -1 | sed -E 's/ +/ /g')"
    grep -E '^stat::number_of_executed_units|^stat::average_exec_per_sec' "$log" | sed 's/^/    /'
  else
    status=1
    echo "fuzz $h: FAILED (see $log; inputs in $art/)"
    grep -E 'ERROR|SUMMARY|fuzz_|runtime error' "$log" | head -5 | sed 's/^/    /'
  fi
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    mkdir -p "build-fuzz/merged/$h"
    build-fuzz/fuzz_$h -merge=1 -close_fd_mask=2 "build-fuzz/merged/$h" "tests/fuzz/corpus/$h" "$work" >/dev/null 2>&1
    rm -rf "tests/fuzz/corpus/$h" && cp -r "build-fuzz/merged/$h" "tests/fuzz/corpus/$h" && rm -rf "build-fuzz/merged/$h"
  fi
done
exit $status
