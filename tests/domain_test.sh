#!/usr/bin/env bash
# Methods outside their domain as a user meets them (technique.h: DomainCase): `eval --json` and
# `compare --json` name each case (its id, the light, and whether the lab returns the defined
# limit or the method's own value), and the values are the limits where they are defined.
# Usage: domain_test.sh SHADELAB_BINARY SOURCE_DIR WORK_DIR. Prints "N passed, M failed".
set -u -f  # -f: the flags below are split, never globbed
bin=$1 src=$2 work=$3
. "$(dirname "$0")/harness.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
py() { /usr/bin/python3 -c "$@"; }

scene() {  # scene NAME TECHNIQUE LIGHT-TABLE: a config of one light
  printf '[environment]\nfile = "%s"\n[technique]\nname = "%s"\n[[lights]]\n%s\n' "$src/media/world/city.exr" "$2" "$3" > "$1.toml"
}
scene tube representative-point $'kind = "tube"\nends = [[-1.0, 2.0, 0.0], [1.0, 2.0, 0.0]]\nradius = 1000.0\nradiance = 5.0'
scene sphere representative-point $'kind = "sphere"\nposition = [0.0, 2.0, 0.0]\nradius = 3.0\nradiance = 5.0'
scene rect ltc $'kind = "rect"\nposition = [0.3, 0.0, 0.2]\nhalf_u = [0.0, 0.0, 1.0]\nhalf_v = [1.0, 0.0, 0.0]\ntwo_sided = true\nradiance = 5.0'
scene point lambert $'kind = "point"\nposition = [0.0, 0.0, 0.0]\nintensity = 5.0'
scene apart representative-point $'kind = "sphere"\nposition = [0.0, 2.0, 0.0]\nradius = 0.5\nradiance = 5.0'

# check NAME CONFIG EXTRA-FLAGS PYTHON-CONDITION (on d, the JSON, and o, its outside_domain)
check() {
  local name=$1 cfg=$2 flags=$3 cond=$4 out
  out=$("$bin" eval -c "$cfg.toml" --normal 0,1,0 --json $flags 2>/dev/null)
  py 'import json,sys; d=json.loads(sys.argv[1]); o=d["outside_domain"]; assert '"$cond" "$out" 2>/dev/null \
    && ok "$name" || bad "$name" "$out"
}
# The tube's limit: L (rho + F0 A + B) + c_amb L_A = 5 (0.5 + 0.04 A + B) + 0.015 at n.v = 1, roughness
# 0.3 (F0 A + B = 0.0396 by splitSumDfg, tests/test_domain.cpp): 2.713; it gave 689.9 before,
# growing with the radius.
check "eval --json: representative-point inside a tube light returns the limit and names it" tube "" \
  'abs(d["value"][0] - 2.713) < 3e-3 and o[0]["case"] == "inside-light" and o[0]["returns"] == "limit" and o[0]["light"] == 0 and o[0]["kind"] == "tube"'
check "eval --json: domain = method gives the method's value, marked" tube "--set params.representative-point.domain=\"method\"" \
  'd["value"][0] > 600 and o[0]["case"] == "inside-light" and o[0]["returns"] == "method"'
check "eval --json: representative-point inside a sphere light returns the limit" sphere "" \
  'abs(d["value"][0] - 2.713) < 3e-3 and o[0]["case"] == "inside-light" and o[0]["returns"] == "limit"'
check "eval --json: ltc on a two-sided rect in the shading plane returns 0 and names it" rect "--set params.ltc.ambient_radiance=[0.0,0.0,0.0]" \
  'd["value"] == [0.0, 0.0, 0.0] and o[0]["case"] == "in-light-plane" and o[0]["returns"] == "limit"'
check "eval --json: lambert at a point light: 0, marked" point "" \
  'o[0]["case"] == "at-point-light" and o[0]["returns"] == "method"'
check "eval --json: a light apart: outside_domain is empty" apart "" 'o == []'
out=$("$bin" eval -c tube.toml --normal 0,1,0 2>&1)
grep -q 'outside its domain (light 0, tube): inside-light: ' <<<"$out" && ok "eval (text) names the case" || bad "eval (text) names the case" "$out"

# compare: the pixels inside the light counted over the surface (the plane at y = -1 under a
# tube whose axis is 0.1 above it).
printf '[environment]\nfile = "%s"\n[technique]\nname = "representative-point"\n[scene]\nobject = "plane"\n[[lights]]\nkind = "tube"\nends = [[-1.0, -0.9, 0.0], [1.0, -0.9, 0.0]]\nradius = 0.4\nradiance = 2.0\n' \
  "$src/media/world/city.exr" > sunk.toml
out=$("$bin" compare -c sunk.toml --a cpu --b cpu --size 64x36 --json 2>/dev/null)
py 'import json,sys; d=json.loads(sys.argv[1]); o=d["outside_domain"]; assert len(o) == 1 and o[0]["case"] == "inside-light" and 0 < o[0]["pixels"] < d["pixels"]' "$out" \
  && ok "compare --json counts the pixels outside the domain" || bad "compare --json counts the pixels outside the domain" "$out"
out=$("$bin" compare -c sunk.toml --a cpu --b cpu --size 64x36 2>&1)
grep -qE '^  outside its domain at [0-9]+ of [0-9]+ surface pixels \(light 0, tube\): inside-light: ' <<<"$out" \
  && ok "compare (text) names the case under the figures" || bad "compare (text) names the case under the figures" "$out"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
