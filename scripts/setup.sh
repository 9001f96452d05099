#!/usr/bin/env bash
# Installs the Debian 12 packages shadelab needs, only those missing (idempotent; run as root).
# Each package's reason is in README.md ("Dependencies").
set -euo pipefail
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
  xvfb xauth                                  # headless X for the app test
  xdotool                                     # real key and mouse input in the app test
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#pkgs[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages (${missing[*]}); run this script as root" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
