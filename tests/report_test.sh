#!/usr/bin/env bash
# shadelab bench and advise as a user runs them: files, charts, report, and an advisor whose
# choice is on the Pareto front and meets its budget when measured again.
# Usage: report_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok   - $1"; }
bad() { failed=$((failed + 1)); echo "FAIL - $1"; [ -n "${2:-}" ] && sed 's/^/       /' <<<"$2"; }

env=$src/media/world/studio.exr
if out=$("$bin" bench --env "$env" -t cube-mirror -t equirect-mirror -t octahedral-ea-mirror --size 160x90 --frames 2 -o rep 2>&1); then
  ok "bench runs"
else
  bad "bench runs" "$out"
fi
for f in rep/bench.json rep/bench.csv rep/index.html rep/charts/reflection-studio-time.png rep/charts/reflection-studio-time.svg \
         rep/charts/reflection-studio-memory.png rep/img/cube-mirror-studio.png rep/img/cube-mirror-studio-error.png; do
  [ -s "$f" ] && ok "bench wrote $f" || bad "bench wrote $f"
done
/usr/bin/python3 - rep/bench.json <<'PY' && ok "bench.json: every case measured, errors finite, sizes swept" || bad "bench.json content"
import json, math, sys
d = json.load(open(sys.argv[1]))
rows = d["rows"]
assert len([r for r in rows if r["technique"] == "cube-mirror"]) == 9, len(rows)  # defaults (256) + 5 other sizes + 3 other filters
for r in rows:
    assert all(math.isfinite(r[k]) for k in ("rel_rmse", "max_rel", "p99_rel", "precompute_ms", "cpu_ms")), r
    assert r["frame_ms_osmesa"] > 0 and r["frame_ms_egl"] > 0, r
cube = sorted((int(r["value"]), r["rel_rmse"]) for r in rows if r["technique"] == "cube-mirror" and r["param"] == "size")
assert cube[0][1] > cube[-1][1], cube  # a coarser cube is worse
PY
grep -q "<table id='t'>" rep/index.html && grep -q "sortBy" rep/index.html && ok "report has the sortable table" || bad "report table"

# Advisor: the cheapest measured case within the budget, on the Pareto front, and within the
# budget when measured again.
adv=$("$bin" advise --env "$env" --max-error 0.5 --kind reflection --results rep/bench.json --json 2>&1)
/usr/bin/python3 - "$adv" rep/bench.json <<'PY' && ok "advise: choice within budget and on the Pareto front" || bad "advise choice" "$adv"
import json, sys
a = json.loads(sys.argv[1]); rows = json.load(open(sys.argv[2]))["rows"]
c = a["by_time"][0]
assert c["rank"] == "choice" and c["rel_rmse"] <= 0.5
cost = lambda r: r["precompute_ms"] + (r["frame_ms_osmesa"] if r["frame_ms_osmesa"] >= 0 else r["cpu_ms"])
refl = [r for r in rows if r["family"] == "reflection" and r["env"] == c["env"]]
dominated = any(cost(o) < cost(c) and o["rel_rmse"] < c["rel_rmse"] for o in refl)
assert not dominated, "the choice is dominated"
print(c["technique"], c["param"], c["value"], file=open("choice.txt", "w"))
PY
read -r tech param value < choice.txt
set_arg=()
[ -n "${param:-}" ] && [ "$param" != "" ] && set_arg=(--set "params.$tech.$param=$value")
re=$("$bin" compare -t "$tech" "${set_arg[@]}" --env "$env" --size 160x90 --a osmesa --against reference --fail-rel-rmse 0.5 --json 2>/dev/null)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["rel_rmse"] <= 0.5, d["rel_rmse"]' "$re" \
  && ok "advise: the choice meets the budget when re-measured" || bad "advise re-measure" "$re"
"$bin" advise --env "$env" --max-error 1e-9 --kind reflection --results rep/bench.json >/dev/null 2>&1
[ $? -eq 1 ] && ok "advise exits 1 when nothing meets the budget" || bad "advise exits 1 when nothing meets the budget"
err=$("$bin" advise --env "$env" --max-error 0.1 --results nowhere.json 2>&1 >/dev/null)
grep -q "nowhere.json: cannot open" <<<"$err" && ok "advise names a missing results file" || bad "advise missing file" "$err"
err=$("$bin" bench --env nowhere.exr -o rep2 2>&1 >/dev/null)
grep -q "nowhere.exr: no such file" <<<"$err" && [ ! -e rep2/bench.json ] && ok "bench refuses a missing env, writes nothing" || bad "bench missing env" "$err"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
