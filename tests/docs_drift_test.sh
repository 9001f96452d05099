#!/bin/bash
# The generated documents match what the code prints: docs/techniques.md is `shadelab list
# --markdown` (the registry and the light kinds), docs/limits.md `shadelab list --limits
# --markdown` (src/core/limits.h), docs/config-keys.md `shadelab list --config-keys --markdown`
# (src/config/config_keys.cpp), docs/cli.md every subcommand's --help, docs/usage.md's exit-code
# table `shadelab list --exit-codes --markdown` (src/core/exit_codes.h). A row, parameter,
# range, limit or flag changed in the code and not in the file fails here, with the command
# that regenerates it. Usage: docs_drift_test.sh SHADELAB SOURCE_DIR
set -u
bin=$1 src=$2 rc=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" list --markdown > "$tmp/techniques.md" || { echo "FAIL: shadelab list --markdown exited $?"; exit 1; }
if ! diff -u "$src/docs/techniques.md" "$tmp/techniques.md" > "$tmp/d1"; then
  head -40 "$tmp/d1"
  echo "FAIL: docs/techniques.md differs from the registry: build/shadelab list --markdown > docs/techniques.md"
  rc=1
fi
"$bin" list --limits --markdown > "$tmp/limits.md" || { echo "FAIL: shadelab list --limits --markdown exited $?"; exit 1; }
if ! diff -u "$src/docs/limits.md" "$tmp/limits.md" > "$tmp/d3"; then
  head -40 "$tmp/d3"
  echo "FAIL: docs/limits.md differs from src/core/limits.h: build/shadelab list --limits --markdown > docs/limits.md"
  rc=1
fi
"$bin" list --config-keys --markdown > "$tmp/config-keys.md" || { echo "FAIL: shadelab list --config-keys --markdown exited $?"; exit 1; }
if ! diff -u "$src/docs/config-keys.md" "$tmp/config-keys.md" > "$tmp/d5"; then
  head -40 "$tmp/d5"
  echo "FAIL: docs/config-keys.md differs from src/config/config_keys.cpp: build/shadelab list --config-keys --markdown > docs/config-keys.md"
  rc=1
fi
bash "$src/scripts/cli_doc.sh" "$bin" > "$tmp/cli.md" || { echo "FAIL: scripts/cli_doc.sh exited $?"; exit 1; }
if ! diff -u "$src/docs/cli.md" "$tmp/cli.md" > "$tmp/d2"; then
  head -40 "$tmp/d2"
  echo "FAIL: docs/cli.md differs from the flags: bash scripts/cli_doc.sh build/shadelab > docs/cli.md"
  rc=1
fi
# docs/usage.md's exit-code table is `list --exit-codes --markdown` (src/core/exit_codes.h).
exit_table() { awk '/^## /{on = ($0 == "## Errors and exit codes")} on && /^\|/' "$1"; }
"$bin" list --exit-codes --markdown > "$tmp/exit-codes.md" || { echo "FAIL: shadelab list --exit-codes --markdown exited $?"; exit 1; }
exit_table "$src/docs/usage.md" > "$tmp/usage-exit-codes.md"
if ! diff -u "$tmp/usage-exit-codes.md" "$tmp/exit-codes.md" > "$tmp/d4"; then
  head -40 "$tmp/d4"
  echo "FAIL: the exit-code table in docs/usage.md (Errors and exit codes) differs from src/core/exit_codes.h: put build/shadelab list --exit-codes --markdown there"
  rc=1
fi
# The check can fail: a changed line is caught.
sed '0,/^| `/s/^| `/| `x/' "$src/docs/techniques.md" > "$tmp/broken.md"
if diff -q "$tmp/broken.md" "$tmp/techniques.md" > /dev/null; then echo "FAIL: a changed row went unseen"; rc=1; fi
sed 's/ 64 MiB / 65 MiB /' "$src/docs/limits.md" > "$tmp/broken-limits.md"
if diff -q "$tmp/broken-limits.md" "$tmp/limits.md" > /dev/null; then echo "FAIL: a changed limit went unseen"; rc=1; fi
sed 's/| \[1, 170\] degrees |/| [1, 171] degrees |/' "$src/docs/config-keys.md" > "$tmp/broken-keys.md"
if diff -q "$tmp/broken-keys.md" "$tmp/config-keys.md" > /dev/null; then echo "FAIL: a changed config key range went unseen"; rc=1; fi
sed 's/^| 70 |/| 71 |/' "$src/docs/usage.md" > "$tmp/broken-usage.md"
exit_table "$tmp/broken-usage.md" | diff -q - "$tmp/exit-codes.md" > /dev/null && { echo "FAIL: a changed exit code went unseen"; rc=1; }
[ $rc = 0 ] && echo "PASS: docs/techniques.md, docs/limits.md, docs/config-keys.md, docs/cli.md and usage.md's exit codes are what the code prints"
exit $rc
