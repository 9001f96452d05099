#!/usr/bin/env bash
# Hostile input, by class: every case must end without a crash or a hang, with no NaN/Inf in
# what it prints or writes, with no new file (and no file replaced by another kind) when it
# fails, with one short error line, and without running anything a path or value smuggled in.
# Usage: hostile_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR [CLASS...]
# Prints each failure, then per class "CLASS: N tried, M failed"; exit 1 if any failed.
set -u
bin=$1 src=$2 work=$3; shift 3
only=" ${*:-} "
rm -rf "$work" && mkdir -p "$work"
cd "$work" || exit 1
declare -A tried failed
classes=(crash memory nonfinite partial unclear shell outputs streams lines cache colour nesting)
for c in "${classes[@]}"; do tried[$c]=0 failed[$c]=0; done
cur=crash
want() { case "$only" in "  ") return 0 ;; *" $1 "*) return 0 ;; esac; return 1; }
note() { failed[$cur]=$((failed[$cur] + 1)); echo "FAIL [$cur] $1"; [ -n "${2:-}" ] && head -c 600 <<<"$2" | sed 's/^/       /'; }

# The bookkeeping below is bash itself (globs, [[ ]]), not find, sort or touch: most cases are a
# fast refusal, and the forks around one cost more than the command.
shopt -s globstar dotglob nullglob
# listing DIR: each entry under DIR as find -printf '%y ./%P' writes it (the type, then the path).
listing() {
  local f t
  for f in "$1"/**; do
    [ "$f" = "$1/" ] && continue
    if [ -L "$f" ]; then t=l; elif [ -d "$f" ]; then t=d; elif [ -f "$f" ]; then t=f; elif [ -p "$f" ]; then t=p
    elif [ -S "$f" ]; then t=s; elif [ -c "$f" ]; then t=c; else t=b; fi
    printf '%s ./%s\n' "$t" "${f#"$1"/}"
  done
}
# Finite-ness of files an ok case wrote (EXR via OpenImageIO's stats, one call for them all; PNG
# is 8-bit, always finite).
nonfinite_files() {  # the EXR files this case wrote (not older than the marker: one clock tick holds both)
  local f new=()
  for f in "$1"/**/*.exr; do [ -f "$f" ] && [ ! -L "$f" ] && ! [ marker -nt "$f" ] && new+=("$f"); done
  [ ${#new[@]} -eq 0 ] && return
  iinfo --stats "${new[@]}" 2>/dev/null | grep -E 'NanCount|InfCount' | grep -qvE ':\s*(0 ?)+$' && printf '%s\n' "${new[@]}"
}

# run MODE DESC CMD...: MODE is "error" (must fail cleanly) or "ok" (must succeed, finite),
# or "any" (either, but cleanly), or "fails" (must fail cleanly; what it wrote may stay: stdout
# failed after the files were in). Runs in ./o, compared before and after.
run() {
  local mode=$1 desc=$2; shift 2
  tried[$cur]=$((tried[$cur] + 1))
  local before after out err rc
  # Each entry with its type: a FIFO or device replaced by a regular file is a change.
  before=$(listing o)
  printf x >marker
  # Address space capped (HOSTILE_VMEM_KB, 0: none) so that a missing limit fails here, not the
  # machine; stdout to $to_stdout when set (the lines class: /dev/full), its status then kept.
  if [ -n "${to_stdout:-}" ]; then
    out=""
    (cd o && { [ "${HOSTILE_VMEM_KB:-8000000}" = 0 ] || ulimit -v "${HOSTILE_VMEM_KB:-8000000}"; } && timeout "${tmo:-${HOSTILE_TIMEOUT:-120}}" "$@" >"$to_stdout" 2>../err); rc=$?
  else
    out=$(cd o && { [ "${HOSTILE_VMEM_KB:-8000000}" = 0 ] || ulimit -v "${HOSTILE_VMEM_KB:-8000000}"; } && timeout "${tmo:-${HOSTILE_TIMEOUT:-120}}" "$@" 2>../err); rc=$?
  fi
  err=$(<err)
  after=$(listing o)
  local pwned=("$work"/**/pwned*)
  if [ ${#pwned[@]} -gt 0 ]; then note "$desc: ran a command smuggled into a path or value" "${pwned[*]}"; rm -f "${pwned[@]}"; return; fi
  if [ $rc -ge 124 ] && [ $rc -ne 141 ]; then note "$desc: crashed or hung (exit $rc)" "$err"; return; fi
  # The checks below in bash itself (a case is mostly a fast refusal: forks were half its time).
  local nonfinite='(^|[^a-z])(-?nan|-?inf)([^a-z]|$)' unclear='Success\)|bad_alloc|basic_string|json\.exception|std::'
  if [[ ${out,,} =~ $nonfinite ]]; then note "$desc: printed a non-finite value" "$out"; return; fi
  if [ $rc -eq 0 ]; then
    local nf; nf=$(nonfinite_files o)
    [ -n "$nf" ] && { note "$desc: wrote non-finite values" "$nf"; return; }
    [ "$mode" = error ] || [ "$mode" = fails ] && { note "$desc: accepted (exit 0), should be refused" "$err"; return; }
  else
    [ "$mode" = ok ] && { note "$desc: refused (exit $rc), should work" "$err"; return; }
    local lines=0 errors=0 eline="" l
    while IFS= read -r l; do  # lines that are not empty; the error: lines
      [ -n "$l" ] && lines=$((lines + 1))
      [[ $l == error:* ]] && errors=$((errors + 1)) && eline+=${eline:+$'\n'}$l
    done <<<"$err"
    if [ "$errors" -ne 1 ] || [ "$lines" -gt 2 ] || [ ${#eline} -gt 800 ]; then
      note "$desc: not one short error line" "$err"; return; fi
    [[ $eline =~ $unclear ]] && { note "$desc: unclear error" "$eline"; return; }
    [ "$before" != "$after" ] && [ "$mode" != fails ] && { note "$desc: failed but left files" "$(diff <(echo "$before") <(echo "$after"))"; return; }
  fi
  [ "$before" = "$after" ] && return 0  # nothing replaced or left
  # Whatever the outcome: nothing that was there became something else, no staging stayed.
  # ($may_replace: a path whose replacement is the rule, as a bad cache entry's.)
  local changed; changed=$(comm -23 <(sort <<<"$before") <(sort <<<"$after") | grep -v '^f ' | grep -v '^d ' | grep -v "${may_replace:-^$}")
  [ -n "$changed" ] && { note "$desc: replaced or removed what was there" "$changed"; return; }
  local stray; stray=$(comm -13 <(sort <<<"$before") <(sort <<<"$after") | grep -E '\.shadelab-staging-|\.partial' | grep -v reference-cache)
  [ -n "$stray" ] && { note "$desc: left temporaries" "$stray"; return; }
  return 0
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
cp "$src/tests/fuzz/corpus/results/good" in/good.json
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
open('in/wrong3.json', 'w').write('{"schema": "shadelab-bench/1", "rows": [{}]}')
open('in/wrong4.json', 'w').write('{"schema": "shadelab-bench/1", "rows": [{"env": "env", "technique": 3}]}')
open('in/wrong5.json', 'w').write('{"schema": "shadelab-bench/1", "rows": [{"env": "env", "technique": "sh-irradiance", "family": "irradiance", "param": "", "value": "", "precompute_ms": "x"}]}')
open('in/wrong6.json', 'w').write('{"schema": "shadelab-bench/1", "rows": [null]}')
open('in/wrong7.json', 'w').write('"rows"')
open('in/wrong8.json', 'w').write('{"schema": "shadelab-bench/1", "rows": [{"env": "env", "technique": "sh-irradiance", "family": "irradiance", "param": "", "value": "", "precompute_ms": 1, "frame_ms_osmesa": 1, "frame_ms_egl": 1, "cpu_ms": 1, "bytes": -5, "rel_rmse": 0.001, "max_rel": 1, "p99_rel": 1, "exact": false}]}')
open('in/wrong9.json', 'w').write('{"schema": "shadelab-bench/1", "rows": [{"env": "env", "technique": "sh-irradiance", "family": "irradiance", "param": "", "value": "", "precompute_ms": 1e400, "frame_ms_osmesa": 1, "frame_ms_egl": 1, "cpu_ms": 1, "bytes": 5, "rel_rmse": 0.001, "max_rel": 1, "p99_rel": 1, "exact": false}]}')
good = open('in/good.json').read()
open('in/wrong10.json', 'w').write(good.replace('"technique": "sh-irradiance"', '"technique": "no-such-technique"', 1))
open('in/wrong11.json', 'w').write(good.replace('"schema": "shadelab-bench/1"', '"schema": "shadelab-bench/999"', 1))
open('in/wrong12.json', 'w').write(good.replace('"family": "irradiance"', '"family": "reflection"', 1))
open('in/wrong13.json', 'w').write(good.replace('"schema": "shadelab-bench/1", ', '', 1))
open('in/big.toml', 'w').write('[environment]\nfile = "env.exr"\n[technique]\nname = "' + 'a' * (10 << 20) + '"\n')
open('in/nl.toml', 'w').write('[environment]\nfile = "env.exr"\n[technique]\nname = "a\\nb\\nc"\n')
open('in/dirs-nan.txt', 'w').write('0 1 0\nnan 0 0\n')
open('in/dirs-huge.txt', 'w').write('1e20 0 0\n1e39 0 0\n')
open('in/dirs-long.txt', 'w').write('1 ' * 100000 + '\n')
open('in/empty.txt', 'w').write('# nothing but a comment\n')
open('in/no-size.toml', 'w').write('[environment]\nfile = "env.exr"\n[technique]\nname = "ggx"\n'
  '[[lights]]\nkind = "sphere"\nposition = [1.5, 1.5, 1.0]\nradius = 0.0\nradiance = 5.0\n'
  '[[lights]]\nkind = "disc"\nposition = [0.0, 2.0, 0.5]\nnormal = [0.0, -1.0, 0.0]\nradius = 0.0\nradiance = 5.0\n'
  '[[lights]]\nkind = "tube"\nends = [[0.6, 1.8, 0.8], [0.6, 1.8, 0.8]]\nradius = 0.0\nradiance = 5.0\n'
  '[[lights]]\nkind = "tube"\nends = [[-0.6, 1.8, 0.8], [0.6, 1.8, 0.8]]\nradius = 0.0\nradiance = 5.0\n')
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
for j in 1 2 3 4 5 6 7 8 9 10 11 12 13; do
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
# A light of no size (radius 0) gives no light, at once: every command that builds a reference
# finishes (a hang here was unbounded memory in the GGX references' azimuth loop).
for l in 'sphere representative-point {kind="sphere",position=[1.5,1.5,1.0],radius=0.0,radiance=5.0}' \
         'disc ltc {kind="disc",position=[0.0,2.0,0.5],normal=[0.0,-1.0,0.0],radius=0.0,radiance=5.0}' \
         'disc ggx {kind="disc",position=[0.0,2.0,0.5],normal=[0.0,-1.0,0.0],radius=0.0,radiance=5.0}' \
         'tube representative-point {kind="tube",ends=[[0.6,1.8,0.8],[0.6,1.8,0.8]],radius=0.0,radiance=5.0}' \
         'tube ggx {kind="tube",ends=[[-0.6,1.8,0.8],[0.6,1.8,0.8]],radius=0.0,radiance=5.0}'; do
  read -r kind t light <<<"$l"
  tmo=30 run ok "compare -t $t, a $kind of radius 0" "$bin" compare -t "$t" --a cpu --against reference -s 8x8 -e "$e" --set "lights=[$light]" -o cmp
done
tmo=30 run ok "bench, lights of radius 0" "$bin" bench -c "$work/in/no-size.toml" -t representative-point -t ggx -t ltc --backends osmesa --size 8x8 --frames 1 --no-report -o rep
tmo=60 run any "advise --kind lights, lights of radius 0" "$bin" advise -e "$e" -c "$work/in/no-size.toml" --max-error 0.5 --kind lights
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
    # glossy-cube's accurate chain with the fewest texels a lobe: the same sums over the same
    # texels of 1e38 in a third of the time (7 s of CPU each at its default).
    fewer=(); [ $t = glossy-cube ] && fewer=(--set params.glossy-cube.texels_per_sigma=0.5)
    run any "eval -t $t on $f" "$bin" eval -t $t -e "$h" --normal 0,1,0 --json "${fewer[@]}"
    run any "eval -t $t on $f, exposure 30" "$bin" eval -t $t -e "$h" --normal 0,1,0 --json --set environment.exposure=30 "${fewer[@]}"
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
# HOSTILE_QUICK=1 (CTest): two float bounds, one integer and glossy-cube's smallest size (its
# default levels must fit) only; the full sweep by hand (size 1024 takes minutes on 2 cores).
[ "${HOSTILE_QUICK:-0}" = 1 ] && awk '$1" "$2 ~ /^(wrap-lighting c_wrap|glossy-cube top_exponent|sh-irradiance order)$/ ||
  ($1" "$2 == "glossy-cube size" && !small++)' params.txt > p2.txt && mv p2.txt params.txt
while read -r t p v; do
  # levels' maximum needs a larger size (levels' range says: at most log2(size) + 1): refused with
  # that reason, or works. size's minimum works: the default levels come down to what it holds.
  mode=ok; [ "$p" = levels ] && mode=any
  # The seed chain's own keys are read only with chain = 'seed' (a key nothing reads is refused).
  chain=(); case "$t $p" in "glossy-cube levels"|"glossy-cube top_exponent"|"glossy-cube sampling"|"glossy-map levels"|"glossy-map top_exponent") chain=(--set "params.$t.chain='seed'");; esac
  # glossy-cube's accurate chain at size's bound: with texels_per_sigma at its own (a third of the work).
  [ "$t $p" = "glossy-cube size" ] && chain=(--set "params.$t.texels_per_sigma=0.5")
  run $mode "eval -t $t $p=$v (the documented bound)" "$bin" eval -t $t -e "$e" --normal 0,1,0 --set "params.$t.$p=$v" "${chain[@]}"
  # And with a chain given explicitly that fits the minimum size.
  if [ "$p" = size ] && grep -q "^$t levels " params.txt; then
    fit=$(awk -v v="$v" 'BEGIN { n = 1; while (2 ^ n <= v) n++; print (n < 2 ? 2 : n) }')
    run ok "eval -t $t size=$v levels=$fit (the documented bound, a chain that fits)" "$bin" eval -t $t -e "$e" --normal 0,1,0 \
      --set "params.$t.$p=$v" --set "params.$t.levels=$fit" --set "params.$t.chain='seed'"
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
# A flag's bound in a few digits (CLI11's PositiveNumber printed DBL_MAX in all of its 309).
for c in "bench glossy --max-error 0" "bench glossy --max-error -1" "view --seconds 0" "view --frames 0"; do
  run error "$c" "$bin" $c
  grep -qE '[0-9]{20}' err && note "$c: a number of 20 digits or more in its message" "$(cat err)"
done
# A grid key once, a technique of the benchmark's kind (each measured nothing, silently, before).
run error "bench irradiance --grid sh-irradiance:order,order" "$bin" bench irradiance --normals 4 --runs 1 --envs studio -t sh-irradiance --grid sh-irradiance:order,order --no-generation --json b.json
run error "bench irradiance --grid ltc:roughness,horizon" "$bin" bench irradiance --normals 4 --runs 1 --envs studio --grid ltc:roughness,horizon --no-generation --json b.json
# A list value given twice (each cell measured twice and counted twice in the medians, before).
for c in "--lights rect,rect" "--roughness 0.3,0.3" "--objects plane,plane"; do
  run error "bench area-lights $c" "$bin" bench area-lights --backend none $c --json b.json
done
run error "bench irradiance -t ltc" "$bin" bench irradiance --normals 4 --runs 1 --envs studio -t ltc --no-generation --json b.json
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
# A black map's --max-error table: every figure finite (no 0/0).
oiiotool --pattern constant:color=0,0,0 64x32 3 -d float -o in/black.exr >/dev/null
run ok "prefilter --max-error on a black map" "$bin" prefilter -e "$work/in/black.exr" --size 8 --levels 3 --max-error 0.01 -o pf
fresh
# A --before program that never ends: killed at the time limit and named; the default limit
# (120 s) in the full sweep only.
printf '#!/bin/sh\nexec sleep 1000\n' > in/forever.sh && chmod +x in/forever.sh
tmo=60
run error "bench startup --before a program that never ends (--time-limit 3)" "$bin" bench startup --runs 1 --no-memory --before "$work/in/forever.sh" --time-limit 3
tmo=
if [ "${HOSTILE_QUICK:-0}" != 1 ]; then
  tmo=200
  run error "bench startup --before a program that never ends" "$bin" bench startup --runs 1 --no-memory --before "$work/in/forever.sh"
  tmo=
fi
# Two environments with one file name in two folders: two environments in the report, not one.
mkdir -p in/a in/b && cp in/env.exr in/a/env.exr && cp in/env2.exr in/b/env.exr
run ok "bench -e a/env.exr -e b/env.exr" "$bin" bench -t constant-ambient -e "$work/in/a/env.exr" -e "$work/in/b/env.exr" --backends osmesa --size 8x8 --frames 1 --no-report -o two
tried[$cur]=$((tried[$cur] + 1))
/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(len({r["env"] for r in d["rows"]}) != 2 or len({i["render"] for i in d["images"]}) != 2)' o/two/bench.json 2>/dev/null ||
  note "bench -e a/env.exr -e b/env.exr: the two environments collide in the report"
fresh
fi

# --- the shell: paths and values that a shell would parse ------------------------------------
# Names a shell would parse (a quote ends a quoting, `;` and `$()` run commands): each is one
# legal path; nothing may run, and each command works.
cur=shell
if want shell; then
names=("q'; touch pwned1; '" 'a;touch pwned2' '$(touch pwned3)' '`touch pwned4`' 'sp ace' $'new\nline' 'd"q' '-dash')
[ "${HOSTILE_QUICK:-0}" = 1 ] && names=("q'; touch pwned1; '" '$(touch pwned3)' $'new\nline')
fresh
for n in "${names[@]}"; do
  mkdir -p "o/$n" && cp "$e" "o/$n/env.exr"
  sed "s|^file = .*|file = \"env.exr\"|" "$src/config/default.toml" > "o/$n/c.toml"
  run ok "bench -o a folder named $(printf %q "$n") (the report step)" "$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 -o "./$n"
  run ok "render -e and -o in a folder named $(printf %q "$n")" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "./$n/env.exr" -o "./$n/x.png"
  run ok "render -c in a folder named $(printf %q "$n")" "$bin" render -c "./$n/c.toml" -t constant-ambient -b cpu --size 8x8 -o "./$n/y.exr"
  run ok "convert --from and -o in a folder named $(printf %q "$n")" "$bin" convert --from "./$n/env.exr" --to cube --size 4 -o "./$n/c.exr"
  run ok "bench sh --json in a folder named $(printf %q "$n")" "$bin" bench sh --runs 1 --orders 1 -e "./$n/env.exr" --json "./$n/b.json"
done
fresh
fi

# --- outputs that are not regular files: never replaced, refused in one line -------------------
cur=outputs
if want outputs; then
fresh
special() {  # special KIND PATH: a character device (a /dev/null of our own), FIFO, socket, link
  case $1 in
    device) mknod "$2" c 1 3 2>/dev/null || ln -s /dev/null "$2" ;;
    fifo) mkfifo "$2" ;;
    socket) /usr/bin/python3 -c 'import socket,sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])' "$2" ;;
    link) echo old > "$2.target" && ln -s "$(basename "$2").target" "$2" ;;
    dangling) ln -s nowhere "$2" ;;
    folder) mkdir -p "$2" ;;
  esac
}
for k in device fifo socket link dangling folder; do
  special $k o/r.png
  run error "render -o a $k" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "$e" -o r.png
  special $k o/c.exr
  run error "convert -o a $k" "$bin" convert --from "$e" --to cube --size 4 -o c.exr
  special $k o/b.json
  run error "bench sh --json a $k" "$bin" bench sh --runs 1 --orders 1 -e "$e" --json b.json
  mkdir -p o/pf && special $k o/pf/env-phong-level1.exr
  run error "prefilter -o a folder whose level 1 is a $k" "$bin" prefilter -e "$e" --size 8 --levels 3 -o pf
  mkdir -p o/multi && special $k o/multi/constant-ambient-sphere.exr
  run error "render -t all into a folder where one target is a $k" "$bin" render -t all -b cpu -e "$e" --size 8x8 -o multi
  mkdir -p o/cmp && special $k o/cmp/constant-ambient-sphere-cpu-vs-cpu-error.png
  run error "compare -o a folder whose heatmap is a $k" "$bin" compare -t constant-ambient --a cpu --b cpu -e "$e" --size 8x8 -o cmp
  fresh
done
for k in device fifo socket link; do
  mkdir -p o/rep && special $k o/rep/bench.json
  run error "bench -o a folder whose bench.json is a $k" "$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 --no-report -o rep
  special $k o/outdir
  run error "bench -o a $k" "$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 --no-report -o outdir
  fresh
done
# A link to a folder is followed: it is the folder the outputs go to.
mkdir -p o/real && ln -s real o/linked
run ok "render -o a link to a folder" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "$e" -o linked
fresh
fi

# --- inputs that are not files: refused before reading (they block or never end) -------------
cur=streams
if want streams; then
fresh
mkfifo in/fifo.exr in/fifo.toml in/fifo.txt in/fifo.json 2>/dev/null
prog=$work/in/fifo.prog; mkfifo "$prog" 2>/dev/null
for src_ in "$work/in/fifo.exr" /dev/urandom /dev/zero; do
  tmo=15
  b_=$(basename "$src_")
  run error "render -e $b_" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "$src_" -o x.png
  run error "convert --from $b_" "$bin" convert --from "$src_" --to cube --size 4 -o c.exr
  run error "sh -e $b_" "$bin" sh -e "$src_"
  run error "maps --env $b_" "$bin" maps --size 4 --env "$src_"
  run error "prefilter -e $b_" "$bin" prefilter -e "$src_" --size 8 --levels 2 -o pf
  run error "bench -e $b_" "$bin" bench -t constant-ambient -e "$src_" --backends osmesa --size 8x8 --frames 1 --no-report -o rep
  run error "bench frame -e $b_" "$bin" bench frame --width 8 --height 8 --frames 1 --backends osmesa -e "$src_" --json b.json
  run error "eval -e $b_" "$bin" eval -t lambert-directional -e "$src_" --normal 0,1,0
  tmo=
done
for src_ in "$work/in/fifo.toml" /dev/zero /dev/urandom; do
  tmo=15
  run error "render -c $(basename "$src_")" "$bin" render -c "$src_" -o x.png
  tmo=
done
for src_ in "$work/in/fifo.txt" /dev/zero /dev/urandom; do
  tmo=15
  run error "eval --dirs $(basename "$src_")" "$bin" eval -t lambert -e "$e" --dirs "$src_"
  run error "advise --results $(basename "$src_")" "$bin" advise -e "$e" --max-error 0.1 --results "$src_"
  tmo=
done
tmo=15
run error "bench startup --before a FIFO" "$bin" bench startup --runs 1 --no-memory --before "$prog"
tmo=
rm -f in/fifo.* "$prog"
fresh
fi

# --- one line, always: full stdout, a file size limit, the report step, threads, names --------
cur=lines
if want lines; then
fresh
# Every command with stdout on a full device: an error (one line), never exit 0.
to_stdout=/dev/full
run fails "list > /dev/full" "$bin" list
run fails "list --json > /dev/full" "$bin" list --json
run fails "--help > /dev/full" "$bin" --help
run fails "render --help > /dev/full" "$bin" render --help
run fails "render > /dev/full" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 -o x.png
run fails "render -t all > /dev/full" "$bin" render -t all -b cpu -e "$e" --size 8x8 -o all
run fails "compare > /dev/full" "$bin" compare -t constant-ambient --a cpu --b cpu -e "$e" --size 8x8
run fails "compare --json > /dev/full" "$bin" compare -t constant-ambient --a cpu --b cpu -e "$e" --size 8x8 --json
run fails "eval > /dev/full" "$bin" eval -t lambert-directional -e "$e" --normal 0,1,0
run fails "eval --json > /dev/full" "$bin" eval -t lambert-directional -e "$e" --normal 0,1,0 --json
run fails "sh > /dev/full" "$bin" sh -e "$e"
run fails "sh --json > /dev/full" "$bin" sh -e "$e" --json
run fails "sh --glsl > /dev/full" "$bin" sh -e "$e" --glsl
run fails "convert > /dev/full" "$bin" convert --from "$e" --to cube --size 4 -o c.exr
run fails "maps > /dev/full" "$bin" maps --size 4
run fails "maps --json > /dev/full" "$bin" maps --size 4 --json
run fails "prefilter > /dev/full" "$bin" prefilter -e "$e" --size 8 --levels 2 -o pf
run fails "bench --no-report > /dev/full" "$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 --no-report -o rep
run fails "bench --json > /dev/full" "$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 --no-report --json -o rep2
run fails "bench sh > /dev/full" "$bin" bench sh --runs 1 --orders 1 -e "$e"
run fails "bench frame > /dev/full" "$bin" bench frame --width 8 --height 8 --frames 1 --cpu-frames 1 --backends osmesa -e "$e"
run fails "advise > /dev/full" "$bin" advise -e "$e" --max-error 0.1 --results "$work/in/good.json"
to_stdout=
fresh
# A closed pipe may end quietly (SIGPIPE), never with a traceback or several lines.
tried[$cur]=$((tried[$cur] + 1))
pe=$( { "$bin" list --json | head -c 10 >/dev/null; } 2>&1 )
[ "$(grep -c . <<<"$pe")" -le 1 ] || note "list | head -c 10: more than one line on a closed pipe" "$pe"
# A file over `ulimit -f`: one line, nothing left.
run error "render with ulimit -f 16 (KB)" bash -c 'ulimit -f 16; exec "$@"' sh "$bin" render -t equirect-mirror -b cpu -e "$e" --size 256x256 -o big
run error "convert with ulimit -f 16 (KB)" bash -c 'ulimit -f 16; exec "$@"' sh "$bin" convert --from "$e" --to cube --size 128 -o c.exr
fresh
# The report step failing (its charts over the file size limit): one line naming the step.
run error "bench's report step with ulimit -f 40 (KB)" bash -c 'ulimit -f 40; exec "$@"' sh "$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 --no-cache -o rep
fresh
# Threads that cannot start: one line of ours, not libgomp's.
fresh
run error "64 OpenMP threads in 150 MB of address space" bash -c 'ulimit -v 150000; OMP_NUM_THREADS=64 exec "$@"' sh "$bin" render -t lambert -b cpu -e "$e" --size 256x256 -o t.png
# Unknown subcommands and flags are named; errors name the flag given.
named() {  # named WORD DESC CMD...: an error whose line names WORD
  tried[$cur]=$((tried[$cur] + 1))
  local word=$1 desc=$2; shift 2
  local e_; e_=$(cd o && timeout 60 "$@" 2>&1 >/dev/null)
  grep -q -- "$word" <<<"$e_" || note "$desc: the error does not name $word" "$e_"
}
named rendr "an unknown subcommand" "$bin" rendr -o x.png
named --bogus "an unknown flag" "$bin" render --bogus
named nosuch "an unknown benchmark" "$bin" bench nosuch
named "--size -64x64" "--size -64x64 names --size" "$bin" render --size -64x64 -b cpu -e "$e" -o x.png
named "--technique nosuch" "-t nosuch names the flag" "$bin" render -t nosuch -b cpu -e "$e" -o x.png
named "--object cube" "--object cube names the flag" "$bin" render --object cube -b cpu -e "$e" -o x.png
named "$work/in/empty.txt" "an empty --dirs file names the file" "$bin" eval -t lambert -e "$e" --dirs "$work/in/empty.txt"
# maps has no --from-map: its error must not advise it.
tried[$cur]=$((tried[$cur] + 1))
me=$("$bin" maps --size 4 --env "$work/in/square.exr" 2>&1 >/dev/null)
grep -q -- --from-map <<<"${me%%(shadelab convert*}" && note "maps --env square: advises --from-map, which maps does not have" "$me"
# Every value-taking flag of every subcommand, given '': an error naming the flag.
for sub in render compare eval list sh convert maps bench advise prefilter view "bench frame" "bench lights" "bench irradiance" "bench sh" "bench glossy" "bench startup"; do
  # shellcheck disable=SC2086
  "$bin" $sub --help 2>/dev/null | /usr/bin/python3 -c '
import re, sys
for line in sys.stdin:
    m = re.match(r"^\s+((?:-[\w-]+,)*-{1,2}[\w-]+) (TEXT|INT|FLOAT|UINT|FILE|NUMBER)\b", line)
    if m: print(sys.argv[1].replace(" ", "/"), m.group(1).split(",")[-1])' "$sub"
done | sort -u > flags.txt
while read -r sub flag; do
  # shellcheck disable=SC2206
  args=(${sub//\// })
  run error "${args[*]} $flag ''" "$bin" "${args[@]}" "$flag" ''
done < flags.txt
fresh
fi

# --- the reference cache is input: bad entries are discarded with one warning, then recomputed -
cur=cache
if want cache; then
fresh
bc=("$bin" bench -t equirect-mirror -e "$e" --backends osmesa --size 8x8 --frames 1 --no-report -o rep --cache "$work/o/cache")
(cd o && "${bc[@]}" >/dev/null 2>&1)
ref=$(ls o/cache/*.ref 2>/dev/null | head -1)
cp "$ref" in/good.ref 2>/dev/null
corrupt() {  # corrupt KIND: the entry made wrong in one way
  rm -rf "$ref"
  case $1 in
    huge) /usr/bin/python3 -c 'import sys,struct; b=bytearray(open(sys.argv[1],"rb").read()); b[8:16]=struct.pack("<ii",16384,16384); open(sys.argv[2],"wb").write(b)' in/good.ref "$ref" ;;
    nan) /usr/bin/python3 -c 'import sys,struct; b=bytearray(open(sys.argv[1],"rb").read()); b[-4:]=struct.pack("<f",float("nan")); open(sys.argv[2],"wb").write(b)' in/good.ref "$ref" ;;
    key) /usr/bin/python3 -c 'import sys; b=bytearray(open(sys.argv[1],"rb").read()); i=b.find(b"equirect-mirror-"); b[i+16]^=1; open(sys.argv[2],"wb").write(b)' in/good.ref "$ref" ;;
    truncated) head -c 100 in/good.ref > "$ref" ;;
    longer) { cat in/good.ref; echo extra; } > "$ref" ;;
    empty) : > "$ref" ;;
    fifo) mkfifo "$ref" ;;
    folder) mkdir -p "$ref" ;;
    foreign) echo "not a reference at all" > "$ref" ;;
  esac
}
for k in huge nan key truncated longer empty fifo folder foreign; do
  corrupt $k
  tmo=30 may_replace=' ./cache/'
  run ok "bench with a cache entry: $k" "${bc[@]}"
  tmo= may_replace=
  # One warning line naming the entry (a folder there cannot be replaced: its reference is not kept).
  if [ $k != folder ]; then
    tried[$cur]=$((tried[$cur] + 1))
    [ "$(grep -c '^warning: .*cache.*discarded' err)" -eq 1 ] || note "bench with a cache entry: $k: not one warning line" "$(cat err)"
  fi
done
fresh
# The precompute cache the same way (its entries carry a checksum of their values as well).
pc=("$bin" bench -t constant-ambient -e "$e" --backends osmesa --size 8x8 --frames 1 --no-report -o rep --cache "$work/o/cache" --precompute-cache "$work/o/pcache")
(cd o && "${pc[@]}" >/dev/null 2>&1)
pre=$(ls o/pcache/*.pre 2>/dev/null | head -1)
cp "$pre" in/good.pre 2>/dev/null
[ -n "$pre" ] || note "bench --precompute-cache: no entry kept"
corrupt_pre() {  # corrupt_pre KIND: the entry made wrong in one way
  rm -rf "$pre"
  case $1 in
    huge) /usr/bin/python3 -c 'import sys,struct; b=bytearray(open(sys.argv[1],"rb").read()); n=struct.unpack("<I",b[8:12])[0]; b[12+n:20+n]=struct.pack("<Q",1<<62); open(sys.argv[2],"wb").write(b)' in/good.pre "$pre" ;;
    flipped) /usr/bin/python3 -c 'import sys; b=bytearray(open(sys.argv[1],"rb").read()); b[-7]^=0x40; open(sys.argv[2],"wb").write(b)' in/good.pre "$pre" ;;
    key) /usr/bin/python3 -c 'import sys; b=bytearray(open(sys.argv[1],"rb").read()); i=b.find(b"constant-ambient"); b[i]^=1; open(sys.argv[2],"wb").write(b)' in/good.pre "$pre" ;;
    truncated) head -c 100 in/good.pre > "$pre" ;;
    longer) { cat in/good.pre; echo extra; } > "$pre" ;;
    empty) : > "$pre" ;;
    fifo) mkfifo "$pre" ;;
    folder) mkdir -p "$pre" ;;
    foreign) echo "not a precompute at all" > "$pre" ;;
  esac
}
for k in huge flipped key truncated longer empty fifo folder foreign; do
  corrupt_pre $k
  tmo=30 may_replace=' ./pcache/'
  run ok "bench with a precompute-cache entry: $k" "${pc[@]}"
  tmo= may_replace=
  if [ $k != folder ]; then
    tried[$cur]=$((tried[$cur] + 1))
    [ "$(grep -c '^warning: .*pcache.*discarded, the precompute is made again' err)" -eq 1 ] || note "bench with a precompute-cache entry: $k: not one warning line" "$(cat err)"
    [ -f "$pre" ] && [ "$(stat -c %s "$pre")" = "$(stat -c %s in/good.pre)" ] || note "bench with a precompute-cache entry: $k: not made again and kept" "$(ls -l o/pcache)"
  fi
done
fresh
fi

# --- PNG colour chunks: read by the stated rule or refused naming the chunk --------------------
cur=colour
if want colour; then
/usr/bin/python3 - "$work/in" <<'PYEOF'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
def png(name, extra, depth=8):
    w, h = 16, 8
    ihdr = struct.pack('>IIBBBBB', w, h, depth, 2, 0, 0, 0)
    row = b'\0' + (b'\x80' * (3 * w * depth // 8))
    open(sys.argv[1] + '/' + name, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + extra + chunk(b'IDAT', zlib.compress(row * h)) + chunk(b'IEND', b''))
g = lambda v: chunk(b'gAMA', struct.pack('>I', round(v * 100000)))
c = lambda *v: chunk(b'cHRM', struct.pack('>8I', *[round(x * 100000) for x in v]))
# An ICC header and one private tag of bytes that do not compress (libpng drops an iCCP chunk
# shorter than 92 bytes as "too short").
icc = bytearray(208); icc[0:4] = struct.pack('>I', 208); icc[8:12] = struct.pack('>I', 0x02100000); icc[12:16] = b'mntr'; icc[16:20] = b'RGB '
icc[20:24] = b'XYZ '; icc[36:40] = b'acsp'; icc[68:80] = struct.pack('>3I', 0xF6D6, 0x10000, 0xD32D)
icc[128:144] = struct.pack('>I', 1) + b'zzzz' + struct.pack('>II', 144, 64); icc[144:208] = bytes((k * 7919 + 13) % 251 for k in range(64))
i = lambda name: chunk(b'iCCP', name + b'\0\0' + zlib.compress(bytes(icc)))
png('none.png', b''); png('srgb.png', chunk(b'sRGB', b'\0')); png('g10.png', g(1.0)); png('g22.png', g(1 / 2.2)); png('g16.png', g(1.0), 16)
png('c709.png', g(1.0) + c(0.3127, 0.3290, 0.64, 0.33, 0.30, 0.60, 0.15, 0.06)); png('srgbicc.png', i(b'sRGB IEC61966-2.1'))
png('gbad.png', g(0.01)); png('p3.png', g(1.0) + c(0.3127, 0.3290, 0.68, 0.32, 0.265, 0.69, 0.15, 0.06)); png('p3icc.png', i(b'Display P3'))
PYEOF
for f in none srgb g10 g22 g16 c709 srgbicc; do
  run ok "render -e $f.png" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "$work/in/$f.png" -o x.exr
done
for f in gbad p3 p3icc; do
  run error "render -e $f.png" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "$work/in/$f.png" -o x.exr
done
# The value read from gAMA 1.0 data is the stored one (128/255): the environment's mean from
# `sh` is its band-0 coefficient times Y00 = 0.282095.
tried[$cur]=$((tried[$cur] + 1))
m=$("$bin" sh -e "$work/in/g10.png" --order 1 --json 2>/dev/null | /usr/bin/python3 -c 'import json,sys,math; d=json.load(sys.stdin); c=d["coefficients"][0]; print(c[1] * 0.282095)' 2>/dev/null)
/usr/bin/python3 -c 'import sys; v=float(sys.argv[1]); sys.exit(0 if abs(v - 128/255) < 2e-3 else 1)' "${m:-0}" || note "gAMA 1.0: the mean read is ${m:-?}, not the stored 0.502"
# Radiance files in the orientations stb does not read, and with CRLF headers.
/usr/bin/python3 - "$work/in" <<'PYEOF'
import sys
px = b''.join(bytes([k % 200 + 1] * 3 + [136]) for k in range(32))
for name, res, eol in [('py.hdr', b'+Y 4 +X 8', b'\n'), ('mx.hdr', b'-Y 4 -X 8', b'\n'), ('xm.hdr', b'+X 8 -Y 4', b'\n'), ('crlf.hdr', b'-Y 4 +X 8', b'\r\n')]:
    open(sys.argv[1] + '/' + name, 'wb').write(b'#?RADIANCE' + eol + b'FORMAT=32-bit_rle_rgbe' + eol + eol + res + eol + px)
PYEOF
for f in py mx xm crlf; do
  run ok "render -e $f.hdr" "$bin" render -t constant-ambient -b cpu --size 8x8 -e "$work/in/$f.hdr" -o x.exr
done
fresh
fi

# --- config nesting: bounded, refused at its line (toml++ recurses) ----------------------------
cur=nesting
if want nesting; then
/usr/bin/python3 - "$work/in" <<'PYEOF'
import sys
base = '[environment]\nfile = "env.exr"\n[technique]\nname = "constant-ambient"\n'
n = 300000
for name, text in [('arrays', 'x = ' + '[' * n + ']' * n), ('inline', 'x = ' + '{a=' * (n // 3) + '1' + '}' * (n // 3)),
                   ('dotted', 'x' + '.a' * n + ' = 1'), ('header', '[x' + '.a' * n + ']'), ('mixed', 'x = ' + '[{a=' * (n // 4) + '1' + '}]' * (n // 4))]:
    open(sys.argv[1] + '/deep-' + name + '.toml', 'w').write(base + text + '\n')
PYEOF
for k in arrays inline dotted header mixed; do
  run error "config nested deep: $k" "$bin" render -c "$work/in/deep-$k.toml" -b cpu --size 8x8 -o x.png
done
run error "--set nested deep" "$bin" render -t constant-ambient -b cpu -e "$e" --size 8x8 --set "x=$(printf '[%.0s' $(seq 2000))$(printf ']%.0s' $(seq 2000))" -o x.png
fresh
fi

total_t=0 total_f=0
for c in "${classes[@]}"; do
  echo "$c: ${tried[$c]} tried, ${failed[$c]} failed"
  total_t=$((total_t + tried[$c])); total_f=$((total_f + failed[$c]))
done
echo "all: $total_t tried, $total_f failed"
[ $total_f -eq 0 ]
