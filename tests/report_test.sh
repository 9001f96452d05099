#!/usr/bin/env bash
# shadelab bench and advise as a user runs them: files, charts, report, and an advisor whose
# choice is on the Pareto front and meets its budget when measured again.
# Usage: report_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
bin=$1 src=$2 work=$3
. "$(dirname "$0")/harness.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

env=$src/media/world/studio.exr
# Budgets the advisor meets on all three shipped maps (display RMSE, 8-bit code values, 96x54).
# Mirrors against the converged reference: a supersampled filter reaches 2-5 code values, the
# trilinear floor is 9-18 (studio the highest; one parameter varies at a time, so studio reaches
# 6-10 with the filter at the default size): 10 needs the filter the chart points to.
REFLECTION_BUDGET=10
GLOSSY_BUDGET=2
# At the advisor's size below (96x54): its bench on studio reads these references from rep's cache.
if out=$("$bin" bench --env "$env" -t cube-mirror -t equirect-mirror -t octahedral-ea-mirror --size 96x54 --frames 2 -o rep 2>&1); then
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
    assert all(math.isfinite(r[k]) for k in ("rel_rmse", "max_rel", "p99_rel", "max_abs_over_peak", "display_rmse",
                                             "display_max", "frame_rel_rmse", "ref_rel_rmse", "ref_display_rmse",
                                             "precompute_ms", "cpu_ms")), r
    assert r["frame_ms_osmesa"] > 0 and r["frame_ms_egl"] > 0, r
    assert r["twin_verdict"] == "PASS", r  # the GL frame it timed is its twin's (the one rule)
    assert 0 < r["pixels"] < 96 * 54 and r["reference_quality"] == 1 and r["exact"] or r["ref_pixels"] > 0, r  # over the object's pixels
    assert r["rel_near_reference"] == (r["rel_rmse"] < 3 * r["ref_rel_rmse"]), r
cube = sorted((int(r["value"]), r["rel_rmse"]) for r in rows if r["technique"] == "cube-mirror" and r["param"] == "size")
assert cube[0][1] > cube[-1][1], cube  # a coarser cube is worse
PY
grep -q "reference's own error" rep/index.html && grep -q "mirror reflection: which map and what size" rep/index.html \
  && ok "report names each chart's question and the references' own error" || bad "report questions and reference errors"
# The interactive report: plotly.js in the folder (offline), each chart's data, every case's images.
[ -s rep/plotly.js ] && [ -s rep/charts/reflection-studio.js ] && grep -q "src='plotly.js'" rep/index.html \
  && ok "report carries plotly.js and each chart's data file" || bad "report plotly.js and chart data"
/usr/bin/python3 - rep <<'PY' && ok "bench writes every case's images, listed in case_images" || bad "case images"
import json, os, sys
d = json.load(open(os.path.join(sys.argv[1], "bench.json")))
seen = {(i["technique"], i["env"], i["param"], i["value"]) for i in d["case_images"]}
assert seen == {(r["technique"], r["env"], r["param"], r["value"]) for r in d["rows"]}, "a case without images"
for i in d["case_images"]:
    for k in ("render", "reference", "error"):
        assert os.path.getsize(os.path.join(sys.argv[1], i[k])) > 0, i[k]
PY
# The first screen's cheapest mirror within 10 codes is the advisor's choice for that budget.
adv=$("$bin" advise --env "$env" --max-error 10 --metric display_rmse --kind reflection --results rep/bench.json --json 2>/dev/null)
/usr/bin/python3 - rep/index.html "$adv" <<'PY' && ok "report's first screen: the cheapest mirror within 10 codes is advise's choice" || bad "report answer against advise" "$adv"
import html, json, re, sys
page = open(sys.argv[1]).read()
cell = re.search(r"<td data-pick='(cheapest[a-z-]*)' data-chart='reflection-studio' data-case='([^']*)'", page)
assert cell, "no answer for reflection-studio"
adv = json.loads(sys.argv[2]) if sys.argv[2].strip() else {"by_time": []}
if cell.group(1) == "cheapest-none":
    assert not adv["by_time"], "the report finds none, advise finds one"
else:
    c = adv["by_time"][0]
    assert json.loads(html.unescape(cell.group(2))) == [c["technique"], c["param"], c["value"]], (cell.group(2), c)
PY
ls rep/reference-cache/*.ref >/dev/null 2>&1 && ok "bench keeps its converged references" || bad "bench reference cache"
# A second run reads every reference from the cache, and measures the same.
if "$bin" bench --env "$env" -t cube-mirror --size 96x54 --frames 1 --backends osmesa --no-report -o rep-again --cache rep/reference-cache --json >again.json 2>/dev/null; then
  /usr/bin/python3 - again.json rep/bench.json <<'PY' && ok "a second bench reads its references from the cache, same figures" || bad "bench cache reuse"
import json, sys
again = json.load(open(sys.argv[1]))
assert again and all(r["reference_cached"] and r["reference_ms"] == 0 for r in again), again
PY
else
  bad "bench runs again"
fi
grep -q "<table id='t'>" rep/index.html && grep -q "sortBy" rep/index.html && ok "report has the sortable table" || bad "report table"

# One config -> job path: bench's figure is compare --against reference's on the same config,
# with the config's lights; `lights = []` (no lights) included, where lambert is exactly its reference.
printf 'lights = []\n[environment]\nfile = "%s"\n[technique]\nname = "lambert"\n' "$env" > nolights.toml
for cfg in nolights.toml "$src/config/default.toml"; do
  name=$(basename "$cfg" .toml)
  "$bin" bench -c "$cfg" --env "$env" -t lambert -t phong --size 96x54 --frames 1 --backends osmesa --no-report -o "same-$name" >/dev/null 2>&1
  for t in lambert phong; do
    cmp=$("$bin" compare -c "$cfg" --env "$env" -t $t --size 96x54 --a osmesa --against reference --fail-rel-rmse 1 --fail-p99-rel 10 --json 2>/dev/null)
    /usr/bin/python3 - "$cmp" "same-$name/bench.json" $t $name <<'PY' && ok "bench = compare --against reference ($t, $name)" || bad "bench = compare ($t, $name)" "$cmp"
import json, sys
c = json.loads(sys.argv[1]); t, name = sys.argv[3], sys.argv[4]
b = next(r for r in json.load(open(sys.argv[2]))["rows"] if r["technique"] == t and not r["param"])
for k in ("rel_rmse", "p99_rel", "display_rmse", "pixels"):
    assert abs(b[k] - c[k]) <= 1e-6 * max(abs(c[k]), 1e-9), (k, b[k], c[k])
if name == "nolights" and t == "lambert":
    assert b["rel_rmse"] < 1e-5, b["rel_rmse"]  # no lights: ambient only, exactly the reference's
PY
  done
done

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
re=$("$bin" compare -t "$tech" "${set_arg[@]}" --env "$env" --size 96x54 --a osmesa --against reference --fail-rel-rmse 0.5 --json 2>/dev/null)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["rel_rmse"] <= 0.5, d["rel_rmse"]' "$re" \
  && ok "advise: the choice meets the budget when re-measured" || bad "advise re-measure" "$re"
"$bin" advise --env "$env" --max-error 1e-9 --kind reflection --results rep/bench.json >/dev/null 2>&1
[ $? -eq 1 ] && ok "advise exits 1 when nothing meets the budget" || bad "advise exits 1 when nothing meets the budget"
err=$("$bin" advise --env "$env" --max-error 0.1 --results nowhere.json 2>&1 >/dev/null)
grep -q "nowhere.json: no such file" <<<"$err" && ok "advise names a missing results file" || bad "advise missing file" "$err"
err=$("$bin" bench --env nowhere.exr -o rep2 2>&1 >/dev/null)
grep -q "nowhere.exr: no such file" <<<"$err" && [ ! -e rep2/bench.json ] && ok "bench refuses a missing env, writes nothing" || bad "bench missing env" "$err"

# The advisor for mirror and glossy reflection on every shipped environment: its choice, measured
# again by compare against the same reference, stays within the budget (the figure plus the
# reference's own error, as advise counts it).
for name in city sunrise studio; do
  e=$src/media/world/$name.exr
  cache=adv-cache; [ $name = studio ] && cache=rep/reference-cache  # the mirrors' references of the first bench
  "$bin" bench --env "$e" -t cube-mirror -t octahedral-ea-mirror -t equirect-mirror -t glossy-cube -t glossy-map \
    --size 96x54 --frames 1 --backends osmesa --no-report -o "adv-$name" --cache $cache >/dev/null 2>&1 || bad "bench on $name"
  for kb in "reflection $REFLECTION_BUDGET" "glossy $GLOSSY_BUDGET"; do
    read -r kind budget <<<"$kb"
    adv=$("$bin" advise --env "$e" --max-error "$budget" --metric display_rmse --kind "$kind" --results "adv-$name/bench.json" --json 2>&1)
    /usr/bin/python3 - "$adv" <<'PY' >choice.txt || { bad "advise --kind $kind on $name" "$adv"; continue; }
import json, sys
c = json.loads(sys.argv[1])["by_time"][0]
print(c["technique"], c["param"] or "-", c["value"] or "-", c["ref_display_rmse"])
PY
    read -r tech param value referr < choice.txt
    set_arg=()
    [ "$param" != "-" ] && set_arg=(--set "params.$tech.$param=$value")
    re=$("$bin" compare -t "$tech" "${set_arg[@]}" --env "$e" --size 96x54 --a osmesa --against reference --fail-rel-rmse 10 --fail-p99-rel 1e9 --fail-outliers 1 --json 2>/dev/null)
    /usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["display_rmse"] + float(sys.argv[3]) <= float(sys.argv[2]), d["display_rmse"]' \
      "$re" "$budget" "$referr" && ok "advise --kind $kind on $name: $tech ${param/-/defaults} ${value/-/} within $budget code values when re-measured" \
      || bad "advise --kind $kind on $name: re-measured" "$re"
  done
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
