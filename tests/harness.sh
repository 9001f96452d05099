# Sourced by the shell tests (cli, lessons, report, signals, view) before they change folder:
# one tally and one "ok/FAIL" line format, so a failure reads the same in every test's log.
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok   - $1"; }
bad() { failed=$((failed + 1)); echo "FAIL - $1"; [ -n "${2:-}" ] && sed 's/^/       /' <<<"$2"; }
