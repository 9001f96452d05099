#!/bin/bash
# Every technique's frame as a manifest of hashes, for a change meant to alter no image:
#   scripts/frames_hash.sh before.txt            # on the code before the change
#   scripts/frames_hash.sh after.txt && diff before.txt after.txt   # empty: bit-identical
# Renders the default config with `render -t all` on osmesa (GL) and cpu (the C++ twins), at a
# small size, for each object, and writes one line per frame: "<sha1>  <backend>/<file>".
# The hash is of the EXR's decoded float pixels (OpenImageIO's `iinfo --hash`), not of the file:
# the frame's bits (PNG, 8-bit after the tone map, would hide a low-order change), whatever the
# file's compression or header. Hashes depend on the machine, the compiler and Mesa: compare
# two manifests made here, never against a committed one. One OpenMP thread: a precompute that
# sums per-thread partials (sh::project) adds them in the order the threads finish, so two runs
# with several threads may differ in the last bit.
# Options (before OUT): --bin PATH (default build/shadelab), --size WxH (default 96x54),
# --objects "sphere torus plane" (default sphere torus plane).
set -euo pipefail
export OMP_NUM_THREADS=1
here=$(cd "$(dirname "$0")/.." && pwd)
bin="$here/build/shadelab" size=96x54 objects="sphere torus plane"
while [ $# -gt 1 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --objects) objects=$2; shift 2 ;;
    *) echo "frames_hash.sh: unknown option $1 (--bin, --size, --objects, then OUT)" >&2; exit 2 ;;
  esac
done
[ $# -eq 1 ] || { echo "usage: scripts/frames_hash.sh [--bin PATH] [--size WxH] [--objects LIST] OUT.txt" >&2; exit 2; }
out=$1
[ -x "$bin" ] || { echo "frames_hash.sh: $bin is not an executable (build first, or --bin)" >&2; exit 2; }
command -v iinfo > /dev/null || { echo "frames_hash.sh: iinfo is missing (openimageio-tools: scripts/setup.sh)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for backend in osmesa cpu; do
  for object in $objects; do
    dir="$work/$backend/$object"
    mkdir -p "$dir"
    "$bin" render -c "$here/config/default.toml" -t all --backend "$backend" --size "$size" --object "$object" \
      --set 'output.formats=["exr"]' -o "$dir" > "$work/log" 2>&1 || { cat "$work/log" >&2; echo "frames_hash.sh: render failed ($backend, $object)" >&2; exit 1; }
  done
done
n=$(find "$work" -name '*.exr' | wc -l)
[ "$n" -gt 0 ] || { echo "frames_hash.sh: no frames written" >&2; exit 1; }
# iinfo prints "    SHA-1: <hex>" after each file's line; a file it cannot read ends the script.
(cd "$work" && find . -name '*.exr' | sort | sed 's|^\./||' | while read -r f; do
  h=$(iinfo --hash "$f" | sed -n 's/^ *SHA-1: *//p')
  [ -n "$h" ] || { echo "frames_hash.sh: iinfo could not hash $f" >&2; exit 1; }
  echo "$h  $f"
done) > "$out"
echo "frames_hash.sh: $n frames ($size; $objects; osmesa and cpu) -> $out"
