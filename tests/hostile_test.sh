#!/usr/bin/env bash
# Hostile input, by class (issue 12): every case must end without a crash, with no NaN/Inf in
# what it prints or writes, with no new file when it fails, and with one short error line.
# Usage: hostile_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR [CLASS...]
# Prints each failure, then per class "CLASS: N tried, M failed"; exit 1 if any failed.
set -u
bin=$1 src=$2 work=$3; shift 3
only=" ${*:-} "
rm -rf "$work" && mkdir -p "$work"
cd "$work" || exit 1
declare -A tried failed
classes=(crash memory nonfinite partial unclear)
for c in "${classes[@]}"; do tried[$c]=0 failed[$c]=0; done
cur=crash
want() { case "$only" in "  ") return 0 ;; *" $1 "*) return 0 ;; esac; return 1; }
note() { failed[$cur]=$((failed[$cur] + 1)); echo "FAIL [$cur] $1"; [ -n "${2:-}" ] && head -c 600 <<<"$2" | sed 's/^/       /'; }

# Finite-ness of files an ok case wrote (EXR via oiiotool's stats; PNG is 8-bit, always finite).
nonfinite_files() {  # the EXR files this case wrote (newer than the marker)
  local f
  for f in $(find "$1" -type f -name '*.exr' -newer marker 2>/dev/null); do
    oiiotool "$f" --printstats 2>/dev/null | grep -E 'NanCount|InfCount' | grep -qvE ':\s*(0 ?)+$' && echo "$f"
  done
}

# run MODE DESC CMD...: MODE is "error" (must fail cleanly) or "ok" (must succeed, finite),
# or "any" (either, but cleanly). Runs in ./o, compared before and after.
run() {
  local mode=$1 desc=$2; shift 2
  tried[$cur]=$((tried[$cur] + 1))
  local before after out err rc
  before=$(cd o && find . -mindepth 1 | sort)
  touch marker; sleep 0.01
  # Address space capped (HOSTILE_VMEM_KB, 0: none) so that a missing limit fails here, not the machine.
  out=$(cd o && { [ "${HOSTILE_VMEM_KB:-8000000}" = 0 ] || ulimit -v "${HOSTILE_VMEM_KB:-8000000}"; } && timeout "${HOSTILE_TIMEOUT:-120}" "$@" 2>../err); rc=$?
  err=$(cat err)
  after=$(cd o && find . -mindepth 1 | sort)
  if [ $rc -ge 124 ]; then note "$desc: crashed or hung (exit $rc)" "$err"; return; fi
  if grep -qiE '(^|[^a-z])(-?nan|-?inf)([^a-z]|$)' <<<"$out"; then note "$desc: printed a non-finite value" "$out"; return; fi
  if [ $rc -eq 0 ]; then
    local nf; nf=$(nonfinite_files o)
    [ -n "$nf" ] && { note "$desc: wrote non-finite values" "$nf"; return; }
    [ "$mode" = error ] && { note "$desc: accepted (exit 0), should be refused" "$err"; return; }
  else
    [ "$mode" = ok ] && { note "$desc: refused (exit $rc), should work" "$err"; return; }
    local lines; lines=$(grep -c . <<<"$err")
    local eline; eline=$(grep '^error:' <<<"$err")
    if [ "$(grep -c '^error:' <<<"$err")" -ne 1 ] || [ "$lines" -gt 2 ] || [ ${#eline} -gt 800 ]; then
      note "$desc: not one short error line" "$err"; return; fi
    grep -qE 'Success\)|bad_alloc|basic_string|json\.exception|std::' <<<"$eline" && { note "$desc: unclear error" "$eline"; return; }
    [ "$before" != "$after" ] && { note "$desc: failed but left files" "$(diff <(echo "$before") <(echo "$after"))"; return; }
  fi
}
fresh() { rm -rf o && mkdir o; }
fresh

# --- inputs -----------------------------------------------------------------------------------
mkdir -p in
oiiotool --pattern constant:color=0.4,0.5,0.6 64x32 3 -d float -o in/env.exr >/dev/null
oiiotool --pattern constant:color=1e38,1e38,1e38 64x32 3 -d float -o in/huge.exr >/dev/null
oiiotool --pattern constant:color=3e38,1,1 64x32 3 -d float -o in/huge2.exr >/dev/null
oiiotool --pattern constant:color=0.5,0.5,0.5 2x1 3 -d float -o in/tiny.exr >/dev/null
oiiotool --pattern constant:color=0.5,0.5,0.5 4x2 3 -d float -o in/small.exr >/dev/null
oiiotool --pattern constant:color=0.5,0.5,0.5 64x64 3 -d float -o in/square.exr >/dev/null
/usr/bin/python3 - <<'EOF'
import struct, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
def png(w, h, name):
    ihdr = struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)
    open(name, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + chunk(b'IDAT', zlib.compress(b'\0' * 8)) + chunk(b'IEND', b''))
png(40000, 20000, 'in/bomb.png'); png(65535, 32767, 'in/bomb2.png'); png(20000, 10000, 'in/bomb3.png')
open('in/bomb.hdr', 'wb').write(b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 30000 +X 60000\n' + b'\0' * 16)
open('in/trunc.exr', 'wb').write(open('in/env.exr', 'rb').read()[:300])
open('in/wrong1.json', 'w').write('[]')
open('in/wrong2.json', 'w').write('{"rows": 5}')
open('in/wrong3.json', 'w').write('{"rows": [{}]}')
open('in/wrong4.json', 'w').write('{"rows": [{"env": "env", "technique": 3}]}')
open('in/wrong5.json', 'w').write('{"rows": [{"env": "env", "technique": "a", "family": "irradiance", "param": "", "value": "", "precompute_ms": "x"}]}')
open('in/wrong6.json', 'w').write('{"rows": [null]}')
open('in/wrong7.json', 'w').write('"rows"')
open('in/wrong8.json', 'w').write('{"rows": [{"env": "env", "technique": "a", "family": "irradiance", "param": "", "value": "", "precompute_ms": 1, "frame_ms_osmesa": 1, "frame_ms_egl": 1, "cpu_ms": 1, "bytes": -5, "rel_rmse": 0.001, "max_rel": 1, "p99_rel": 1, "exact": false}]}')
open('in/wrong9.json', 'w').write('{"rows": [{"env": "env", "technique": "a", "family": "irradiance", "param": "", "value": "", "precompute_ms": 1e400, "frame_ms_osmesa": 1, "frame_ms_egl": 1, "cpu_ms": 1, "bytes": 5, "rel_rmse": 0.001, "max_rel": 1, "p99_rel": 1, "exact": false}]}')
open('in/big.toml', 'w').write('[environment]\nfile = "env.exr"\n[technique]\nname = "' + 'a' * (10 << 20) + '"\n')
open('in/nl.toml', 'w').write('[environment]\nfile = "env.exr"\n[technique]\nname = "a\\nb\\nc"\n')
open('in/dirs-nan.txt', 'w').write('0 1 0\nnan 0 0\n')
open('in/dirs-huge.txt', 'w').write('1e20 0 0\n1e39 0 0\n')
open('in/dirs-long.txt', 'w').write('1 ' * 100000 + '\n')
EOF
cp in/env.exr in/env2.exr
e=$work/in/env.exr
base=(--size 16x16 -e "$e")

# --- crashes: non-finite or huge vectors, counts, wrong-shaped files ---------------------------
cur=crash
if want crash; then
for t in equirect-mirror spheremap-mirror cube-mirror octahedral-mirror lambert hemisphere-exact; do
  for v in '[nan,0.0,3.0]' '[1e20,1e20,1e20]' '[inf,0.0,0.0]' '[-1e30,0.0,0.0]' '[0.0,0.0,1e39]'; do
    run error "render -t $t camera.position=$v" "$bin" render -t $t -b cpu "${base[@]}" --set "camera.position=$v" -o x.png
    run error "render -t $t camera.target=$v" "$bin" render -t $t -b cpu "${base[@]}" --set "camera.target=$v" -o x.png
  done
  run error "render -t $t scene.sphere.center=nan" "$bin" render -t $t -b cpu "${base[@]}" --set 'scene.sphere.center=[nan,0.0,0.0]' -o x.png
  run error "render -t $t scene.torus.center=1e20" "$bin" render -t $t -b cpu "${base[@]}" --object torus --set 'scene.torus.center=[1e20,0.0,0.0]' -o x.png
done
for v in 1e20,0,0 nan,0,0 inf,0,0 0,0,0 1e39,0,0 1e-40,0,0 'a,b,c' 1,2; do
  run any "convert --to spheremap --view $v" "$bin" convert --from "$e" --to spheremap --size 8 --view "$v" -o s.exr
  run any "eval --normal $v" "$bin" eval -t lambert-directional -e "$e" --normal "$v"
  run any "eval --view $v" "$bin" eval -t equirect-mirror -e "$e" --normal 0,1,0 --view "$v"
done
run error "compare camera.position=nan" "$bin" compare -t equirect-mirror --a cpu --b cpu "${base[@]}" --set 'camera.position=[nan,0.0,3.0]'
run error "compare camera.position=1e20" "$bin" compare -t spheremap-mirror --a cpu --b cpu "${base[@]}" --set 'camera.position=[1e20,1e20,1e20]'
for n in 0 -3 -2147483648 2147483648 99999999999; do
  run error "bench --frames $n" "$bin" bench --frames "$n" -t lambert-directional -e "$e" --backends osmesa --size 8x8 --no-report -o rep
done
for j in 1 2 3 4 5 6 7 8 9; do
  run error "advise --results wrong$j.json" "$bin" advise -e "$e" --max-error 0.1 --results "$work/in/wrong$j.json"
done
for f in dirs-nan dirs-huge dirs-long; do
  run error "eval --dirs $f" "$bin" eval -t lambert-directional -e "$e" --dirs "$work/in/$f.txt"
done
for l in '[nan,1.0,1.0]' '[1e20,0.0,0.0]'; do
  run error "lights position=$l" "$bin" render -t lambert -b cpu "${base[@]}" --set "lights=[{kind='point',position=$l,intensity=1.0}]" -o x.png
  # A huge direction is a direction (normalised in double); a NaN one is refused.
  m=any; [[ $l == *nan* ]] && m=error
  run $m "lights direction=$l" "$bin" render -t lambert -b cpu "${base[@]}" --set "lights=[{kind='directional',direction=$l,irradiance=1.0}]" -o x.png
done
run any "direction param 1e20" "$bin" eval -t lambert-directional -e "$e" --normal 0,1,0 --set 'params.lambert-directional.light_direction=[1e20,1e20,0.0]'
fi

# --- unbounded memory or time ------------------------------------------------------------------
cur=memory
if want memory; then
for f in bomb bomb2 bomb3; do
  run error "render -e $f.png (declared huge)" "$bin" render -t constant-ambient -b cpu --size 16x16 -e "$work/in/$f.png" -o x.png
  run error "convert --from $f.png" "$bin" convert --from "$work/in/$f.png" --to cube --size 8 -o c.exr
  run error "sh -e $f.png" "$bin" sh -e "$work/in/$f.png"
done
run error "render -e bomb.hdr" "$bin" render -t constant-ambient -b cpu --size 16x16 -e "$work/in/bomb.hdr" -o x.png
for n in 100000 2147483647 5000 -5; do
  run error "maps --size $n" "$bin" maps --size "$n"
  run error "convert --size $n" "$bin" convert --from "$e" --to cube --size "$n" -o c.exr
done
run error "convert --to cube --size 4000 (6:1, over the output limit)" "$bin" convert --from "$e" --to cube --size 4000 -o c.exr
run error "render --size 100000x100000" "$bin" render -t constant-ambient -b cpu -e "$e" --size 100000x100000 -o x.png
run error "render output.width=4294967304" "$bin" render -t constant-ambient -b cpu -e "$e" --set output.width=4294967304 -o x.png
run error "prefilter --size 1048576" "$bin" prefilter -e "$e" --size 1048576 -o pf
run error "prefilter --levels 34" "$bin" prefilter -e "$e" --size 16 --levels 34 -o pf
run error "prefilter --check 2147483647" "$bin" prefilter -e "$e" --size 16 --levels 2 --check 2147483647 -o pf
run error "config of 10 MB (one 10 MB value)" "$bin" render -c "$work/in/big.toml" -o x.png
fi

# --- NaN/Inf out with exit 0 -------------------------------------------------------------------
cur=nonfinite
if want nonfinite; then
for f in huge huge2; do
  h=$work/in/$f.exr
  run any "sh $f" "$bin" sh -e "$h"
  run any "sh $f --json" "$bin" sh -e "$h" --json
  run any "sh $f --glsl" "$bin" sh -e "$h" --glsl --order 4
  for t in sh-irradiance irradiance-map hemisphere-exact hemisphere-sine ambient-cube constant-ambient ambient-reflectance \
           lambert-directional equirect-mirror glossy-cube; do
    run any "eval -t $t on $f" "$bin" eval -t $t -e "$h" --normal 0,1,0 --json
    run any "eval -t $t on $f, exposure 30" "$bin" eval -t $t -e "$h" --normal 0,1,0 --json --set environment.exposure=30
  done
  run any "render -t sh-irradiance $f" "$bin" render -t sh-irradiance -b cpu -e "$h" --size 16x16 -o x.exr
  run any "convert $f" "$bin" convert --from "$h" --to octahedral --size 8 -o c.exr
done
for t in hemisphere-exact hemisphere-sine ambient-cube irradiance-map sh-irradiance constant-ambient lambert-directional; do
  run any "eval -t $t on a 2x1 environment" "$bin" eval -t $t -e "$work/in/tiny.exr" --normal 0,1,0 --json
  run any "eval -t $t on a 4x2 environment" "$bin" eval -t $t -e "$work/in/small.exr" --normal 0,1,0 --json
done
for r in nan inf -inf 1e30 1e400; do
  run error "sh --rotation $r" "$bin" sh -e "$e" --rotation "$r"
done
for n in 0 -1; do run error "maps --size $n" "$bin" maps --size $n; done
run any "maps --size 1" "$bin" maps --size 1 --json
run any "maps --size 1 --env" "$bin" maps --size 1 --env "$e" --json
fi

# --- partial or mixed output -------------------------------------------------------------------
cur=partial
if want partial; then
fresh; mkdir -p o/multi/lambert-directional-sphere.exr
run error "render -t all into a folder where one target is a folder" "$bin" render -t all -b cpu -e "$e" --size 8x8 -o multi
fresh; mkdir -p o/pf/env-phong-level2.exr
run error "prefilter where level 2 is a folder" "$bin" prefilter -e "$e" --size 16 --levels 4 -o pf
fresh
run error "prefilter --levels 34 writes nothing" "$bin" prefilter -e "$e" --size 16 --levels 34 -o pf
run error "render -e missing writes nothing" "$bin" render -t all -b cpu -e nothere.exr --size 8x8 -o multi
run error "convert from truncated writes nothing" "$bin" convert --from "$work/in/trunc.exr" --to cube --size 8 -o c.exr
fresh; touch o/afile
run error "render into a path under a file" "$bin" render -t lambert-directional -b cpu -e "$e" --size 8x8 -o afile/x
fresh
fi

# --- unclear or wrongly accepted input ---------------------------------------------------------
cur=unclear
if want unclear; then
# Every Float/Int parameter at its documented minimum and maximum is accepted.
"$bin" list --json | /usr/bin/python3 -c '
import json, sys
for t in json.load(sys.stdin):
    for p in t["parameters"]:
        if p["type"] in ("float", "int") and "min" in p:
            for v in (p["min"], p["max"]):
                s = repr(float(v)) if p["type"] == "float" else str(int(v))
                print(t["name"], p["name"], s)' > params.txt
# HOSTILE_QUICK=1 (CTest): the issue's two examples and one integer only; the full sweep by hand.
[ "${HOSTILE_QUICK:-0}" = 1 ] && grep -E '^(wrap-lighting c_wrap|glossy-cube top_exponent|sh-irradiance order) ' params.txt > p2.txt && mv p2.txt params.txt
while read -r t p v; do
  # levels' maximum needs a larger size, and size's minimum fewer levels than the default (levels'
  # range says: at most log2(size) + 1): either is refused with that reason, or works.
  mode=ok; [ "$p" = levels ] && mode=any
  [ "$p" = size ] && grep -q "^$t levels " params.txt && mode=any
  run $mode "eval -t $t $p=$v (the documented bound)" "$bin" eval -t $t -e "$e" --normal 0,1,0 --set "params.$t.$p=$v"
  # A chain's smallest face holds as many levels as it has (levels' range says so): the minimum
  # size is refused with that reason at the default depth, and works with a chain that fits.
  if [ "$p" = size ] && grep -q "^$t levels " params.txt; then
    fit=$(awk -v v="$v" 'BEGIN { n = 1; while (2 ^ n <= v) n++; print (n < 2 ? 2 : n) }')
    run ok "eval -t $t size=$v levels=$fit (the documented bound, a chain that fits)" "$bin" eval -t $t -e "$e" --normal 0,1,0 \
      --set "params.$t.$p=$v" --set "params.$t.levels=$fit"
  fi
done < params.txt
run ok "prefilter --top-exponent 0.01" "$bin" prefilter -e "$e" --size 8 --levels 2 --top-exponent 0.01 -o pf
for v in 4294967299 -4294967295 9223372036854775807; do
  run error "params.sh-irradiance.order=$v (64-bit)" "$bin" eval -t sh-irradiance -e "$e" --normal 0,1,0 --set "params.sh-irradiance.order=$v"
  run error "output.height=$v" "$bin" render -t constant-ambient -b cpu -e "$e" --set "output.height=$v" -o x.png
done
run error "render -t ''" "$bin" render -t '' -b cpu -e "$e" --size 8x8 -o x.png
run error "render -e ''" "$bin" render -t constant-ambient -b cpu -e '' --size 8x8 -o x.png
run error "render -b ''" "$bin" render -t constant-ambient -b '' -e "$e" --size 8x8 -o x.png
run error "render --object ''" "$bin" render -t constant-ambient --object '' -e "$e" --size 8x8 -o x.png
run error "render --size ''" "$bin" render -t constant-ambient -b cpu -e "$e" --size '' -o x.png
run error "render -o ''" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 -o ''
run error "compare -t ''" "$bin" compare -t '' --a cpu --b cpu -e "$e" --size 8x8
run error "eval -e ''" "$bin" eval -t constant-ambient -e '' --normal 0,1,0
run error "bench -e ''" "$bin" bench -e '' --size 8x8 --no-report -o rep
# The benchmarks (`bench <name>`): bad files, counts and names refused in one line, no JSON left.
for f in "$work/in/trunc.exr" "$work/in/square.exr" "$work/in/missing.exr"; do
  run error "bench sh -e $(basename "$f")" "$bin" bench sh --runs 1 --orders 1 -e "$f" --json b.json
  run error "bench glossy -e $(basename "$f")" "$bin" bench glossy --size 16 --levels 2 --samples 4 --runs 1 -e "$f" --json b.json
  run error "bench frame -e $(basename "$f")" "$bin" bench frame --width 8 --height 8 --frames 1 --backends osmesa -e "$f" --json b.json
done
run error "bench frame --width 0" "$bin" bench frame --width 0 --json b.json
run error "bench frame --backends nope" "$bin" bench frame --width 8 --height 8 --frames 1 --backends nope -e "$e" --json b.json
run error "bench lights --objects cube" "$bin" bench lights --width 8 --height 8 --frames 1 --objects cube --json b.json
run error "bench lights --backend ''" "$bin" bench lights --width 8 --height 8 --frames 1 --backend '' --json b.json
run error "bench irradiance --envs nosuch" "$bin" bench irradiance --normals 4 --runs 1 --envs nosuch --json b.json
run error "bench irradiance -t nosuch" "$bin" bench irradiance --normals 4 --runs 1 -t nosuch --json b.json
run error "bench irradiance --grid sh-irradiance:order" "$bin" bench irradiance --normals 4 --runs 1 --envs studio -t sh-irradiance --grid sh-irradiance:order --no-generation --json b.json
run error "bench irradiance --grid nosuch:order,window" "$bin" bench irradiance --normals 4 --runs 1 --envs studio --grid nosuch:order,window --json b.json
run error "bench irradiance --grid sh-irradiance:order,nope" "$bin" bench irradiance --normals 4 --runs 1 --envs studio -t sh-irradiance --grid sh-irradiance:order,nope --no-generation --json b.json
run error "bench sh --orders 0" "$bin" bench sh --runs 1 --orders 0 -e "$e" --json b.json
run error "bench startup --runs 0" "$bin" bench startup --runs 0 --json b.json
run error "bench sh --json ''" "$bin" bench sh --runs 1 --orders 1 -e "$e" --json ''
run error "bench sh --json into a file" "$bin" bench sh --runs 1 --orders 1 -e "$e" --json "$work/in/env.exr/b.json"
for v in nan inf -1 -inf; do
  run error "compare --fail-rel-rmse $v" "$bin" compare -t constant-ambient --a cpu --b cpu -e "$e" --size 8x8 --fail-rel-rmse $v
  run error "compare --warn-rel-rmse $v" "$bin" compare -t constant-ambient --a cpu --b cpu -e "$e" --size 8x8 --warn-rel-rmse $v
  run error "compare --fail-outliers $v" "$bin" compare -t constant-ambient --a cpu --b cpu -e "$e" --size 8x8 --fail-outliers $v
  run error "advise --max-error $v" "$bin" advise -e "$e" --max-error $v --results "$work/in/wrong8.json"
  run error "prefilter --top-exponent $v" "$bin" prefilter -e "$e" --size 8 --levels 2 --top-exponent $v -o pf
done
mkdir -p o/dir.png o/dir.exr
run error "render -o a folder named .png" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 -o dir.png
run error "convert -o a folder named .exr" "$bin" convert --from "$e" --to cube --size 8 -o dir.exr
fresh
run error "--set with newlines" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 --set $'camera.fov_y=\n\n5' -o x.png
run error "config with newlines in a value" "$bin" render -c "$work/in/nl.toml" -o x.png
run error "a 100 kB --set value" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 --set "technique.name='$(head -c 100000 /dev/zero | tr '\0' a)'" -o x.png
run error "a 100 kB -t" "$bin" render -t "$(head -c 100000 /dev/zero | tr '\0' b)" -b cpu -e "$e" --size 8x8 -o x.png
run error "environment.rotation=nan" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 --set environment.rotation=nan -o x.png
run error "camera.fov_y=nan" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 --set camera.fov_y=nan -o x.png
run error "output.exposure=inf" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 --set output.exposure=inf -o x.png
run error "float param nan" "$bin" eval -t wrap-lighting -e "$e" --normal 0,1,0 --set params.wrap-lighting.c_wrap=nan
run error "convert square without --from-map" "$bin" convert --from "$work/in/square.exr" --to cube --size 8 -o c.exr
fi

total_t=0 total_f=0
for c in "${classes[@]}"; do
  echo "$c: ${tried[$c]} tried, ${failed[$c]} failed"
  total_t=$((total_t + tried[$c])); total_f=$((total_f + failed[$c]))
done
echo "all: $total_t tried, $total_f failed"
[ $total_f -eq 0 ]
