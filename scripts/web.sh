#!/usr/bin/env bash
# The classroom app in a browser tab (docs/app.md, "The web page"): builds the page with emscripten into
# build-web/site and serves it on localhost. Needs `bash scripts/setup.sh --web` (as root) once.
#   bash scripts/web.sh [--build-only] [PORT]
set -euo pipefail
cd "$(dirname "$0")/.."
serve=1
[ "${1:-}" = "--build-only" ] && { serve=0; shift; }
port=${1:-8000}
if ! command -v emcc >/dev/null || [ ! -f /opt/shadelab-web/imgui-1.86/imgui.cpp ]; then
  echo "web: emscripten or Dear ImGui's sources are missing; run: sudo bash scripts/setup.sh --web" >&2
  exit 1
fi
# emcc runs its tools with node; the node first on PATH may not see Debian's node modules.
export NODE_PATH=/usr/share/nodejs
# The native half first: shadelab-web-tool packs the shipped maps as half floats.
[ -f build/CMakeCache.txt ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
nice -n 5 cmake --build build -j2 --target shadelab-web-tool >/dev/null
[ -f build-web/CMakeCache.txt ] || emcmake cmake -S . -B build-web -DSHADELAB_WEB=ON -DCMAKE_BUILD_TYPE=Release \
  -DSHADELAB_WEB_TOOL="$PWD/build/shadelab-web-tool" >/dev/null
nice -n 5 cmake --build build-web -j2 --target web
du -ch build-web/site/* | sed 's/^/web: /'
[ "$serve" -eq 1 ] || exit 0
echo "web: serving build-web/site; open http://localhost:$port/ (e.g. http://localhost:$port/?technique=lambert)"
exec /usr/bin/python3 -m http.server "$port" --bind 127.0.0.1 --directory build-web/site
