#!/usr/bin/env bash
# Installs the Debian 12 packages shadelab needs, only those missing (idempotent; run as root).
# Each package's reason is in README.md ("Dependencies").
#   bash scripts/setup.sh --web   also the browser build's (docs/app.md, "The web page"): emscripten, headless
#                                 Chromium, and Dear ImGui's sources (Debian's imgui source package)
#   bash scripts/setup.sh --peers also three.js, the version bench/peers/package-lock.json pins, from the npm
#                                 registry into bench/peers/node_modules (bench/peers/run.py; no root needed)
#   bash scripts/setup.sh --blender also Blender (Debian 12: 3.4.1) for the Cycles peer test (docs/blender.md)
set -euo pipefail
web=0
peers=0
blender=0
for a in "$@"; do
  case "$a" in
    --web) web=1 ;;
    --peers) peers=1 ;;
    --blender) blender=1 ;;
    *) echo "setup: unknown option '$a' (known: --web, --peers, --blender)" >&2; exit 2 ;;
  esac
done
if [ "$peers" -eq 1 ]; then
  command -v npm >/dev/null || { echo "setup: --peers needs npm (apt-get install npm)" >&2; exit 1; }
  # npm ci: exactly the lock file's three.js, checked against its integrity hash.
  peers_dir=$(cd "$(dirname "$0")/../bench/peers" && pwd)
  (cd "$peers_dir" && npm ci --no-audit --no-fund --silent)
  echo "setup: three.js $(node -p "require('$peers_dir/node_modules/three/package.json').version") in $peers_dir/node_modules"
fi
pkgs=(
  build-essential cmake pkg-config            # compiler and build (a bare Debian 12 lacks them)
  libosmesa6-dev                              # OSMesa offscreen GL 3.3 core (backend osmesa)
  libegl-dev libgles-dev libegl1-mesa-dev     # EGL surfaceless/device + GLES 3.0 (backends egl, egl-gl)
  libgl-dev                                   # GL headers/libGL for the windowed app
  python3-glad                                # glad2: GL loader generated at build time
  libglm-dev                                  # vector maths shared by CPU twin and scene
  libopenexr-dev libpng-dev libstb-dev        # EXR, PNG and HDR read/write, linked (light at start-up)
  libopenimageio-dev openimageio-tools        # every other image format, in the dlopen'd plug-in
  libeigen3-dev                               # FFT module (KISS FFT in double) for the SH transform
  libtomlplusplus-dev                         # config files with file:line:column errors
  libcli11-dev                                # command line
  nlohmann-json3-dev                          # JSON output (--json) and bench results
  doctest-dev                                 # unit tests
  libglfw3-dev libimgui-dev                   # classroom window app
  python3-matplotlib                          # charts in bench reports
  python3-plotly                              # plotly.js for the report's interactive charts
  xvfb xauth                                  # headless X for the app test
  xdotool                                     # real key and mouse input in the app test
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "$web" -eq 1 ]; then
  for p in emscripten chromium-headless-shell; do  # wasm compiler; WebGL 2 (SwiftShader) for the web test
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
fi
if [ "$blender" -eq 1 ]; then
  # Cycles renders the lab's scene from `shadelab export --blender` (tests/cycles_test.py)
  dpkg-query -W -f='${Status}' blender 2>/dev/null | grep -q "install ok installed" || missing+=(blender)
fi
if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#pkgs[@]} packages present"
elif [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages (${missing[*]}); run this script as root" >&2
  exit 1
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup: done"
fi
[ "$web" -eq 1 ] || exit 0

# Dear ImGui's core .cpp files: libimgui-dev ships an x86-64 library only, so the page compiles
# them from Debian's source package, fetched once into /opt/shadelab-web (app/web/deps.cmake).
imgui_dir=/opt/shadelab-web/imgui-1.86
if [ -f "$imgui_dir/imgui.cpp" ]; then
  echo "setup: Dear ImGui sources present ($imgui_dir)"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: Dear ImGui sources missing ($imgui_dir); run this script as root" >&2
  exit 1
fi
# A deb-src entry for the mirror apt already uses, if there is none.
if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
  uri=$(grep -hm1 '^URIs:' /etc/apt/sources.list.d/debian.sources 2>/dev/null | awk '{print $2}')
  printf 'Types: deb-src\nURIs: %s\nSuites: bookworm\nComponents: main\nSigned-By: %s\n' \
    "${uri:-http://deb.debian.org/debian}" /usr/share/keyrings/debian-archive-keyring.gpg \
    > /etc/apt/sources.list.d/shadelab-src.sources
  apt-get update -qq
fi
mkdir -p /opt/shadelab-web
(cd /opt/shadelab-web && apt-get source -qq --download-only imgui=1.86+ds-1 && tar xf imgui_1.86+ds.orig.tar.xz)
echo "setup: Dear ImGui sources in $imgui_dir"
