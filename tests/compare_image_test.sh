#!/bin/bash
# compare --image: the lab's own cpu frame, written to EXR and fed back, passes against the
# reference with the figures `compare --a cpu` gives; each bad input is refused with one line,
# exit != 0 and nothing written. Usage: compare_image_test.sh SHADELAB [CONFIG]
set -u
bin=$1 rc=0
cfg=()
[ $# -gt 1 ] && cfg=(-c "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=("${cfg[@]}" -t sphere-light-exact -s 160x90)
"$bin" render "${args[@]}" -b cpu -o "$tmp/cpu.exr" > /dev/null 2>&1 || { echo "FAIL: render -b cpu exited $?"; exit 1; }
"$bin" compare "${args[@]}" --image "$tmp/cpu.exr" --json -o "$tmp/hm" > "$tmp/image.json" 2> /dev/null
[ $? = 0 ] || { echo "FAIL: compare --image on the cpu frame did not pass"; rc=1; }
"$bin" compare "${args[@]}" --a cpu --against reference --json > "$tmp/cpu.json" 2> /dev/null
/usr/bin/python3 - "$tmp/image.json" "$tmp/cpu.json" <<'PY' || rc=1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ["pixels", "rel_rmse", "p99_rel", "max_rel", "max_abs", "outlier_fraction", "display_rmse", "display_max", "verdict"]
bad = [k for k in keys if a[k] != b[k]]
if a["a"] != "image" or a["b"] != "reference" or bad:
    print("FAIL: compare --image differs from compare --a cpu in", bad or "a/b")
    sys.exit(1)
print("PASS: compare --image on the cpu frame: rel RMSE %.3g, p99 %.3g, display RMSE %.3g, as --a cpu" % (a["rel_rmse"], a["p99_rel"], a["display_rmse"]))
PY
[ -f "$tmp/hm/sphere-light-exact-sphere-image-vs-reference-error.png" ] || { echo "FAIL: no heatmap written"; rc=1; }
# Bad inputs: one line naming what is wrong, exit != 0, no output.
refuse() {  # NAME FILE EXPECTED [FLAGS...]
  local name=$1 file=$2 want=$3
  shift 3
  rm -rf "$tmp/out"
  "$bin" compare "${args[@]}" --image "$file" -o "$tmp/out" "$@" > /dev/null 2> "$tmp/err"
  local code=$?
  local lines=$(grep -vc '^warning:' "$tmp/err")
  if [ $code = 0 ] || [ "$lines" != 1 ] || ! grep -q "$want" "$tmp/err" || [ -n "$(ls -A "$tmp/out" 2> /dev/null)" ]; then
    echo "FAIL: $name: exit $code, $lines line(s): $(cat "$tmp/err")"
    rc=1
  else
    echo "PASS: $name refused: $(grep -v '^warning:' "$tmp/err")"
  fi
}
"$bin" render "${cfg[@]}" -t sphere-light-exact -s 80x45 -b cpu -o "$tmp/small.exr" > /dev/null 2>&1
refuse "a wrong size" "$tmp/small.exr" "80x45, but the config's frame is 160x90"
"$bin" render "${args[@]}" -b cpu -o "$tmp/cpu.png" > /dev/null 2>&1
refuse "an 8-bit image as linear" "$tmp/cpu.png" "integer samples"
if command -v oiiotool > /dev/null; then
  oiiotool "$tmp/cpu.exr" --fill:color=nan,nan,nan 4x4+10+10 -o "$tmp/nan.exr"
  refuse "NaN pixels" "$tmp/nan.exr" "16 pixel(s) are NaN or infinite, the first at (10, 10)"
  oiiotool "$tmp/cpu.exr" --ch R,G,B,A=1.0 -o "$tmp/alpha.exr"
  refuse "an alpha disagreeing with the object" "$tmp/alpha.exr" "its alpha disagrees with the object's mask"
else
  echo "FAIL: oiiotool (OpenImageIO's tools) is not installed: the NaN and alpha cases cannot be made"
  rc=1
fi
exit $rc
