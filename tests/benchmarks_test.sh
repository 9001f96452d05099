#!/usr/bin/env bash
# Every `shadelab bench <name>` at its smallest, writing the one schema of report/bench_doc.h,
# and the sweep's bench.json in the same schema; the checker proves it catches a stray key.
# Usage: benchmarks_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
bin=$1 src=$2 work=$3
. "$(dirname "$0")/harness.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

# The schema, checked from outside the C++ that writes it.
cat > check.py <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
for k in ("schema", "benchmark", "question", "settings", "machine", "fields", "rows"):
    assert k in d, "no top-level " + k
assert d["schema"] == "shadelab-bench/1", d["schema"]
assert d["benchmark"] == sys.argv[2], d["benchmark"]
assert d["rows"], "no rows"
for i, r in enumerate(d["rows"]):
    assert "table" in r, "rows[%d] has no table" % i
    for k, v in r.items():
        assert k in d["fields"], "rows[%d].%s is not in fields" % (i, k)
        assert not isinstance(v, float) or math.isfinite(v), "rows[%d].%s = %r" % (i, k, v)
used = {k for r in d["rows"] for k in r}
assert used == set(d["fields"]), "fields lists keys no row uses: %s" % (set(d["fields"]) - used)
PY
run() {  # name, then the flags
  local name=$1; shift
  if out=$("$bin" bench "$name" "$@" --json "$name.json" 2>&1) && /usr/bin/python3 check.py "$name.json" "$name" 2>check.err; then
    ok "bench $name: $(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['rows']))" "$name.json") rows in the schema"
  else
    bad "bench $name" "$out$(cat check.err 2>/dev/null)"
  fi
}
run frame --width 32 --height 18 --frames 1 --cpu-frames 1 --warmup 0 --backends osmesa
run lights --width 32 --height 18 --frames 1 --cpu-frames 1 --objects sphere
run irradiance --normals 64 --runs 1 --threads 2 --envs studio -t sh-irradiance,irradiance-cube,constant-ambient
run sh --runs 1 --orders 1,3
run glossy --size 16 --levels 3 --samples 8 --runs 1
# Its chain lookups follow --size and --samples (work, not time): min(4096, 6 size^2, 32 samples)
# directions, and an accurate chain over the seed's exponents (4 e_1 = 16 here), not 1024 down.
/usr/bin/python3 - glossy.json <<'PY' && ok "bench glossy: lookups at 256 directions, accurate lobes from e = 16" || bad "bench glossy: lookups follow --size and --samples"
import json, sys
rows = json.load(open(sys.argv[1]))["rows"]
look = [r for r in rows if r["table"] == "lookups"]
acc = [r for r in rows if r["table"] == "chains" and r["chain"] == "accurate"]
assert look and all(r["pixels"] == 256 for r in look), {r["pixels"] for r in look}
assert len(acc) == 3 and all(r["top_exponent"] == 16 for r in acc), acc
PY
run split-sum --envs studio --roughness 0.5 --nv 1,0.2 --directions 2 --size 8 --levels 3 --samples 4
run references --width 32 --height 18 --runs 1 -t sh-irradiance,glossy-cube,lambert
run startup --runs 1 --no-memory
run memory --size 64x64 --all-size 32x16 --backends cpu --quick -e "$src/media/world/studio.exr"
if out=$("$bin" bench -t lambert --size 32x18 --frames 1 --backends osmesa --no-report -o sweep 2>&1) &&
   /usr/bin/python3 check.py sweep/bench.json sweep 2>check.err; then
  ok "bench (the sweep): bench.json in the same schema"
else
  bad "bench (the sweep)" "$out$(cat check.err 2>/dev/null)"
fi

# The checker catches a key outside fields, and a figure that is not finite.
/usr/bin/python3 - sh.json <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["rows"][0]["rel_rmse_vs_reference"] = 0.1
json.dump(d, open("stray.json", "w"))
PY
/usr/bin/python3 check.py stray.json sh 2>/dev/null && bad "the checker catches a stray key" || ok "the checker catches a stray key"
# A failed benchmark writes nothing.
if "$bin" bench sh --runs 1 --orders 99 --json none.json >/dev/null 2>err.txt; then bad "bench sh --orders 99 fails"
else [ ! -e none.json ] && grep -q "out of range" err.txt && ok "a refused run names the flag and writes nothing" ||
       bad "a refused run names the flag and writes nothing" "$(cat err.txt)"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
