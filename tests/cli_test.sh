#!/usr/bin/env bash
# The command line as a user meets it: what is written, what is refused, exit codes, messages.
# Usage: cli_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u
bin=$1 src=$2 work=$3
. "$(dirname "$0")/harness.sh"
rm -rf "$work" && mkdir -p "$work"
cd "$work" || exit 1

# expect_fail NAME EXPECTED_CODE GREP_PATTERN CMD...: exits with the code, stderr's error line
# matches, and the error is one line.
expect_fail() {
  local name=$1 code=$2 pat=$3; shift 3
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  local lines; lines=$(grep -c '^error:' <<<"$err")
  if [ "$rc" -eq "$code" ] && grep -qE "$pat" <<<"$err" && [ "$lines" -eq 1 ]; then ok "$name"
  else bad "$name (exit $rc, want $code; want one error line matching /$pat/)" "$err"; fi
}
expect_ok() {
  local name=$1; shift
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -eq 0 ]; then ok "$name"; else bad "$name (exit $rc)" "$out"; fi
}
no_files() {  # no_files NAME DIR: nothing was written there
  if [ -z "$(find "$2" -type f 2>/dev/null)" ]; then ok "$1"; else bad "$1" "$(find "$2" -type f)"; fi
}

cfg=$src/config/default.toml

# --- the main job on every backend: a PNG and an EXR that read back ------------------------
for b in osmesa egl egl-gl cpu; do
  expect_ok "render default config with --backend $b" "$bin" render --config "$cfg" --backend $b --size 160x90 -o "out-$b"
  for f in out-$b/equirect-mirror-sphere.png out-$b/equirect-mirror-sphere.exr; do
    if [ -s "$f" ] && iinfo "$f" 2>/dev/null | grep -qE '160 x +90'; then ok "$b wrote $f"; else bad "$b wrote $f"; fi
  done
done
expect_ok "render all techniques on the torus into one folder" "$bin" render -t all --object torus --size 96x54 -o all
ntech=$("$bin" list --json | /usr/bin/python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
[ "$(ls all | wc -l)" -eq $((2 * ntech)) ] && ok "all: $ntech techniques x 2 formats" || bad "all: $ntech techniques x 2 formats" "$(ls all)"
expect_ok "render to a single PNG" "$bin" render -t lambert-directional --size 64x36 -o single.png
[ -s single.png ] && ok "single PNG written" || bad "single PNG written"

# --- compare: the pass/warn/fail exit codes ---------------------------------------------
for a in osmesa egl; do
  json=$("$bin" compare -t all --a $a --b cpu --size 160x90 -o heat --json 2>/dev/null)
  /usr/bin/python3 - "$json" <<'PY' && ok "compare $a vs cpu passes for every technique" || bad "compare $a vs cpu passes for every technique" "$json"
import json, sys
for r in json.loads(sys.argv[1]):
    assert r["verdict"] != "FAIL", (r["technique"], r["rel_rmse"], r["p99_rel"], r["outlier_fraction"])
PY
done
[ -s heat/equirect-mirror-sphere-osmesa-vs-cpu-error.png ] && ok "compare wrote a heatmap" || bad "compare wrote a heatmap"
json=$("$bin" compare --size 96x54 --json 2>/dev/null)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["verdict"]=="PASS" and d["rel_rmse"]<d["fail_rel_rmse"]' "$json" \
  && ok "compare --json parses, PASS" || bad "compare --json parses" "$json"
"$bin" compare --size 96x54 --fail-rel-rmse 0 >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "compare exits 2 when over the fail level" || bad "compare exits 2 when over the fail level (got $rc)"
"$bin" compare --size 96x54 --fail-rel-rmse 1 --warn-rel-rmse 0 >/dev/null 2>&1; rc=$?
[ $rc -eq 1 ] && ok "compare exits 1 when over the warn level" || bad "compare exits 1 when over the warn level (got $rc)"

# --- lights: checked like every key; the exact sphere technique matches its quadrature -------
printf '[[lights]]\nkind = "sphere"\nposition = [0, 2, 0]\nradius = -0.5\nradiance = 1\n[environment]\nfile = "%s"\n[technique]\nname = "lambert"\n' \
  "$src/media/world/city.exr" > badlight.toml
expect_fail "a negative light radius names file:line:col" 1 'badlight.toml:4:10: lights\[0\].radius = -0.5 is out of range' \
  "$bin" render --config badlight.toml -o badlight-out
no_files "nothing written for a bad light" badlight-out
expect_fail "c_wrap = -1 is refused" 1 'params.wrap-lighting.c_wrap = -1 is out of range' \
  "$bin" render -t wrap-lighting --set params.wrap-lighting.c_wrap=-1 -o badwrap-out
expect_ok "sphere-light-exact matches its reference (quadrature)" "$bin" compare -t sphere-light-exact --a cpu --against reference --size 64x36
"$bin" compare -t sphere-light-seed --a cpu --against reference --size 64x36 -o refheat >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && [ -s refheat/sphere-light-seed-sphere-cpu-vs-reference-error.png ] \
  && ok "the seed's sphere formula fails against the reference, with an error map" || bad "seed vs reference (got $rc)"

# --- eval and list ------------------------------------------------------------------------
out=$("$bin" eval -t equirect-mirror --normal 0,1,0 --json 2>/dev/null)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["technique"]=="equirect-mirror" and d["quantity"]=="radiance" and len(d["value"])==3' "$out" \
  && ok "eval --json prints technique, quantity, value" || bad "eval --json" "$out"
printf '0 1 0\n# a comment\n1 0 0\n0 0 -1\n' > dirs.txt
out=$("$bin" eval -t lambert-directional --dirs dirs.txt --json 2>/dev/null)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert len(d)==3 and all(len(x["value"])==3 for x in d)' "$out" \
  && ok "eval --dirs evaluates every line" || bad "eval --dirs" "$out"
printf '0 1 0\n1 zero 0\n' > baddirs.txt
expect_fail "eval --dirs names the bad line" 1 'baddirs.txt:2:' "$bin" eval -t lambert-directional --dirs baddirs.txt
# eval opens the environment only when the technique reads it (the registry's EnvironmentUse):
# a missing file does not matter to an analytic one, and is one clear error for one that reads it.
expect_ok "eval of an analytic technique (lambert) does not open the environment" \
  "$bin" eval -t lambert --normal 0,1,0 --env no-such-env.exr
expect_ok "eval lambert-directional with ambient_from_env=false does not open the environment" \
  "$bin" eval -t lambert-directional --set params.lambert-directional.ambient_from_env=false --normal 0,1,0 --env no-such-env.exr
expect_fail "eval lambert-directional (ambient from the environment) names the missing file" 1 'no-such-env.exr' \
  "$bin" eval -t lambert-directional --normal 0,1,0 --env no-such-env.exr
expect_fail "eval equirect-mirror names the missing file" 1 'no-such-env.exr' \
  "$bin" eval -t equirect-mirror --normal 0,1,0 --env no-such-env.exr
# sh-basis: eval prints the signed Y_l^m, not its colour (Y_1^0 = 0.488603 z_sh, z_sh = lab y).
out=$("$bin" eval -t sh-basis --set params.sh-basis.l=1 --set params.sh-basis.m=0 --normal 0,-1,0 --json 2>/dev/null)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["quantity"]=="value" and abs(d["value"][0]+0.488603)<1e-5, d' "$out" \
  && ok "eval sh-basis: the signed value of Y_1^0 (-0.488603 at -Y)" || bad "eval sh-basis" "$out"
expect_fail "environment.sh_order out of range names the key" 1 'environment.sh_order must be an integer in \[0, 64\]' \
  "$bin" render --set environment.sh_order=65 -o bad/out
out=$("$bin" list --json)
/usr/bin/python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert {t["name"] for t in d} >= {"equirect-mirror","lambert-directional"}' "$out" \
  && ok "list --json names both techniques" || bad "list --json" "$out"
# --- sh: coefficients ordered by l then m, the convention named, the spectrum per band ------
out=$("$bin" sh --env "$src/media/world/sunrise.exr" --order 4 --window hann --json 2>/dev/null)
/usr/bin/python3 -c '
import json,sys
d=json.loads(sys.argv[1]); c=d["coefficients"]; s=d["spectrum"]
assert len(c)==16 and all(len(x)==3 for x in c) and len(s)==4 and "Condon-Shortley" in d["convention"] and d["window"]=="hann"
for l in range(4):
    for ch in range(3): assert abs(s[l][ch]-sum(c[l*l+k][ch]**2 for k in range(2*l+1)))<=1e-9*(1+s[l][ch])
' "$out" && ok "sh --json: 16 coefficients, convention, spectrum = sum over m of c^2" || bad "sh --json" "$out"
out=$("$bin" sh --env "$src/media/world/city.exr" --order 3 --glsl 2>/dev/null)
grep -q 'const vec3 SH_IRRADIANCE\[9\]' <<<"$out" && grep -q 'vec3 shIrradiance(vec3 n)' <<<"$out" && ok "sh --glsl prints a snippet" || bad "sh --glsl" "$out"
# The header states the turn its coefficients carry, and its command line gives the same ones.
out=$("$bin" sh --env "$src/media/world/city.exr" --order 2 --rotate-angle 90 --rotate-axis 0,0,2 --glsl 2>/dev/null)
again=$("$bin" $(sed -n '1s|^// shadelab ||p' <<<"$out") --glsl 2>/dev/null)
if grep -q -- '--rotate-angle 90 --rotate-axis 0,0,2$' <<<"$out" && grep -q "carry the environment's turn of 90 deg about (0, 0, 1)" <<<"$out" &&
   [ "$out" = "$again" ] && ! grep -q 'carry' <<<"$("$bin" sh --env "$src/media/world/city.exr" --order 2 --glsl 2>/dev/null)"; then
  ok "sh --glsl: the header states the rotation and reproduces the coefficients"
else bad "sh --glsl: the header states the rotation" "$(head -3 <<<"$out")"; fi
expect_fail "sh: missing env names it" 1 'nowhere.exr: no such file' "$bin" sh --env nowhere.exr
expect_fail "sh: order out of range" 1 'order 0: out of range' "$bin" sh --env "$src/media/world/city.exr" --order 0
expect_fail "sh: unknown window" 1 "unknown SH window 'box'" "$bin" sh --env "$src/media/world/city.exr" --window box
for sub in render compare eval list sh; do
  "$bin" $sub --help >/dev/null 2>&1 && ok "$sub --help" || bad "$sub --help"
done

# --- maps: convert between layouts, refuse what does not fit ----------------------------------
for m in cube isocube paraboloid octahedral octahedral-ea sinusoidal spheremap cube-cross; do
  expect_ok "convert city to $m" "$bin" convert --from "$src/media/world/city.exr" --to $m --size 16 -o conv/$m.exr
done
expect_ok "convert a cube back to equirect" "$bin" convert --from conv/cube.exr --to equirect --size 32 -o conv/back.exr
iinfo conv/back.exr 2>/dev/null | grep -qE '64 x +32' && ok "equirect from cube is 64x32" || bad "equirect from cube is 64x32"
expect_ok "convert a shipped matcap (sphere map) to equirect" "$bin" convert --from "$src/media/matcap/metal_shiny.exr" --from-map spheremap --to equirect --size 64 -o conv/matcap.exr
expect_ok "sphere map made for a view" "$bin" convert --from "$src/media/world/city.exr" --to spheremap --view 1,0,0 --size 32 -o conv/side.exr
expect_fail "a square input needs --from-map" 1 'say which with --from-map' "$bin" convert --from "$src/media/matcap/metal_shiny.exr" --to cube --size 8 -o conv/x.exr
expect_fail "an equirect that is not 2:1 is refused" 1 'a equirect map must be 2:1|an? equirect map must be 2:1' "$bin" convert --from "$src/media/matcap/metal_shiny.exr" --from-map equirect --to cube --size 8 -o conv/x.exr
expect_fail "a sphere map that is not square is refused" 1 'spheremap map must be 1:1' "$bin" convert --from "$src/media/world/city.exr" --from-map spheremap --to cube --size 8 -o conv/x.exr
expect_fail "convert writes .exr only" 1 'writes linear HDR .exr' "$bin" convert --from "$src/media/world/city.exr" --to cube --size 8 -o conv/x.png
[ ! -e conv/x.exr ] && [ ! -e conv/x.png ] && ok "no output from a refused convert" || bad "no output from a refused convert"
out=$("$bin" maps --size 32 --json)
/usr/bin/python3 -c '
import json,sys,math
d={r["map"]:r for r in json.loads(sys.argv[1])}
assert abs(d["cube"]["centre_over_corner_limit"]-3*math.sqrt(3))<1e-5 and 4.5<d["cube"]["centre_over_corner"]<5.2
assert abs(d["isocube"]["max_over_min"]-1)<1e-6 and abs(d["sinusoidal"]["max_over_min"]-1)<1e-6
assert all(abs(r["total_solid_angle"]/(4*math.pi)-1)<1e-4 for r in d.values())' "$out" \
  && ok "maps --json: cube 3 sqrt 3, isocube and sinusoidal 1, every map sums to 4 pi" || bad "maps --json" "$out"

# --- prefilter: a glossy cube chain, one face list per level; refusals write nothing ----------
expect_ok "prefilter city, 6 levels from 32" "$bin" prefilter --env "$src/media/world/city.exr" --size 32 --levels 6 --lobe gauss -o pf
if iinfo pf/city-gauss-level0.exr | grep -qE '192 x +32' && iinfo pf/city-gauss-level5.exr | grep -qE '6 x +1,'; then
  ok "prefilter wrote level 0 (192x32) .. level 5 (6x1)"; else bad "prefilter level sizes" "$(ls pf)"; fi
out=$("$bin" prefilter --env "$src/media/world/city.exr" --size 64 --levels 6 --check 30 -o pf2 2>&1)
[ "$(grep -cE 'level [1-5]: rel RMSE 0\.00' <<<"$out")" -eq 5 ] && ok "prefilter --check: every level under 1% rel RMSE against brute force" || bad "prefilter --check" "$out"
expect_fail "prefilter: lat-long chains are refused" 1 'cube chains only' "$bin" prefilter --env "$src/media/world/city.exr" --map equirect -o pfbad
expect_fail "prefilter: too many levels" 1 'levels do not fit' "$bin" prefilter --env "$src/media/world/city.exr" --size 16 --levels 6 -o pfbad
# One level is no chain (level 0 is the mirror): refused for that, not as levels that do not fit.
expect_fail "prefilter: one level is refused as no chain" 1 'needs at least 2 \(level 0 is the mirror' "$bin" prefilter --env "$src/media/world/city.exr" --size 16 --levels 1 -o pfbad
expect_fail "bench glossy: one level is refused as no chain" 1 '\-\-levels: 1 levels: a glossy chain needs at least 2' "$bin" bench glossy --levels 1
expect_fail "bench glossy: levels that do not fit --size name both" 1 '\-\-levels 9 with \-\-size 8: 9 levels do not fit' "$bin" bench glossy --size 8 --levels 9
expect_fail "prefilter: size not a power of two" 1 'a power of two' "$bin" prefilter --env "$src/media/world/city.exr" --size 48 -o pfbad
expect_fail "prefilter: unknown lobe" 1 "unknown lobe 'blinn'" "$bin" prefilter --env "$src/media/world/city.exr" --lobe blinn -o pfbad
expect_fail "prefilter: missing env names it" 1 'nowhere.exr: no such file' "$bin" prefilter --env nowhere.exr -o pfbad
[ ! -e pfbad ] && ok "no output from a refused prefilter" || bad "no output from a refused prefilter" "$(find pfbad)"

# --- bad input: one clear line, exit != 0, nothing written ----------------------------------
mkdir -p bad
printf '[environment]\nfile = "%s/media/world/city.exr"\n[technique]\nname = "equirect-mirror"\n[camera]\nfov_y = "wide"\n' "$src" > bad/type.toml
expect_fail "broken config: wrong type at file:line:col" 1 'bad/type.toml:6:9: camera.fov_y must be a number' "$bin" render -c bad/type.toml -o bad/out
printf '[environment]\nfile = "%s/media/world/city.exr"\n[technique]\nname = "equirect-mirror"\n[camera]\nfov = 40\n' "$src" > bad/key.toml
expect_fail "broken config: unknown key at file:line:col" 1 "bad/key.toml:6:1: unknown key 'camera.fov'" "$bin" render -c bad/key.toml -o bad/out
expect_fail "broken config: out of range --set" 1 'out of range' "$bin" render --set output.width=0 -o bad/out
expect_fail "missing env file names it" 1 'nowhere.exr: no such file' "$bin" render --env nowhere.exr -o bad/out
head -c 4000 "$src/media/world/city.exr" > bad/truncated.exr
expect_fail "truncated EXR names it" 1 'bad/truncated.exr: ' "$bin" render --env bad/truncated.exr -o bad/out
head -c 3000 /dev/urandom > bad/corrupt.exr
expect_fail "corrupt EXR names it" 1 'bad/corrupt.exr: ' "$bin" render --env bad/corrupt.exr -o bad/out
expect_fail "sphere map as an environment: not 2:1" 1 'twice as wide as high, this one is 512x512' "$bin" render --env "$src/media/matcap/metal_shiny.exr" -o bad/out
expect_fail "unknown technique" 1 "unknown technique|technique.name = 'nope' is unknown" "$bin" render -t nope -o bad/out
expect_fail "unknown backend" 1 "render.backend = 'vulkan' is unknown" "$bin" render -b vulkan -o bad/out
expect_fail "bad --size" 1 'expected WxH' "$bin" render --size 12by4 -o bad/out
expect_fail "a seed-chain key under the accurate chain names the keys" 1 "params.glossy-cube.levels is not read with params.glossy-cube.chain = 'accurate'" "$bin" render -t glossy-cube --set params.glossy-cube.levels=5 -o bad/out
expect_fail "compare error exits 3" 3 'nowhere.exr: no such file' "$bin" compare --env nowhere.exr
# The command line's own errors exit as every other error (core/exit_codes.h), not with CLI11's
# codes (104 for a bad number, 105 for one out of range, 109 for an unknown flag, 114 for a missing value).
expect_fail "an unknown flag exits 1" 1 'not expected: --nope' "$bin" render --nope
expect_fail "a flag without its value exits 1" 1 '\-\-size' "$bin" render --size
expect_fail "a value that is not a number exits 1" 1 '\-\-order' "$bin" sh --env "$src/media/world/city.exr" --order many
expect_fail "a value out of a flag's range exits 1" 1 '\-\-levels' "$bin" bench glossy --levels 0
expect_fail "an unknown subcommand exits 1" 1 "unknown subcommand 'rendr'" "$bin" rendr
expect_fail "compare's command-line errors exit 3" 3 'not expected: --nope' "$bin" compare --nope
out=$("$bin" list --exit-codes --json)
/usr/bin/python3 -c '
import json,sys
codes=[r["code"] for r in json.loads(sys.argv[1])]
assert codes[:2]==["0","1"] and "70" in codes and "128 + N" in codes and all(not (c.isdigit() and 100<=int(c)<=127) for c in codes), codes' "$out" \
  && ok "list --exit-codes: 0, 1, 70, 128 + N, none of CLI11's 100-127" || bad "list --exit-codes" "$out"
mkdir -p bad/glsl && cp -r "$src/glsl/." bad/glsl/
sed -i 's/^vec3 shade(Surface s)/vec3 broken() { return nothing_here; }\nvec3 shade(Surface s)/' bad/glsl/reflection/equirect_mirror.glsl
SHADELAB_GLSL_DIR=$PWD/bad/glsl expect_fail "broken shader: file:line, exit != 0" 1 'equirect_mirror.glsl:[0-9]+:[0-9]+: error' "$bin" render -o bad/out
no_files "no output written after any failure" bad/out

# The precompute folder render shares with bench: an entry kept there by default, none with --no-cache.
SHADELAB_PRECOMPUTE_CACHE=$PWD/pc-kept expect_ok "render keeps its precompute in the shared folder" "$bin" render -t glossy-map --size 16x9 -o pc-kept.png
if ls pc-kept/*.pre >/dev/null 2>&1; then ok "render: a precompute entry kept"; else bad "render: no precompute entry kept" "$(ls -la pc-kept 2>&1)"; fi
SHADELAB_PRECOMPUTE_CACHE=$PWD/pc-none expect_ok "render --no-cache" "$bin" render -t glossy-map --size 16x9 --no-cache -o pc-none.png
if ls pc-none/*.pre >/dev/null 2>&1; then bad "render --no-cache kept a precompute entry" "$(ls -la pc-none)"; else ok "render --no-cache: no precompute entry"; fi
# Every command that makes precomputes takes the folder as a flag, over the variable; eval and
# compare keep none with --no-cache.
for cmd in "render -t glossy-map --size 16x9 -o pc-flag.png" "eval -t glossy-map -n 0,1,0" \
           "compare -t glossy-map --a cpu --b cpu -s 16x9"; do
  name=${cmd%% *}
  rm -rf pc-flag pc-var
  SHADELAB_PRECOMPUTE_CACHE=$PWD/pc-var expect_ok "$name --precompute-cache" "$bin" $cmd --precompute-cache pc-flag
  if ls pc-flag/*.pre >/dev/null 2>&1 && ! [ -e pc-var ]; then ok "$name --precompute-cache: the entry in the flag's folder"
  else bad "$name --precompute-cache: the entry not in the flag's folder alone" "$(ls -la pc-flag pc-var 2>&1)"; fi
  [ "$name" = render ] && continue
  rm -rf pc-var
  SHADELAB_PRECOMPUTE_CACHE=$PWD/pc-var expect_ok "$name --no-cache" "$bin" $cmd --no-cache
  if ls pc-var/*.pre >/dev/null 2>&1; then bad "$name --no-cache kept a precompute entry" "$(ls -la pc-var)"; else ok "$name --no-cache: no precompute entry"; fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
