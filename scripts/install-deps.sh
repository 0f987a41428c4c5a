#!/usr/bin/env bash
# Installs every Debian 12 package that GoS Studio needs to build, run and test. Idempotent:
# packages already present are skipped by apt. Runs apt as root, or through sudo otherwise.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config clang-format
  # simulation and assets
  libbullet-dev liburdfdom-dev libtinyxml-dev libassimp-dev libstb-dev libeigen3-dev
  # headless rendering: EGL + Mesa (llvmpipe when there is no GPU)
  libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgbm1
  # images, JSON, command line, tests
  libpng-dev nlohmann-json3-dev libcli11-dev libgtest-dev
  # the policy: LibTorch (CPU) with OpenBLAS (without it LibTorch is ~10x slower), OpenCV
  libtorch-dev libopenblas0-pthread libopencv-dev libopencv-contrib-dev
  # data-parallel training: the Gloo headers behind LibTorch's ProcessGroupGloo
  libgloo-dev
  # the studio: Dear ImGui (OpenGL3 + GLFW backends), GLFW for the window, Chromium and a
  # fixed font for the HTML snapshot test (OpenCV's VideoWriter encodes H.264 through
  # libavcodec59's libx264, which libopencv-dev already pulls in)
  libimgui-dev libglfw3-dev chromium fonts-dejavu-core
  # CI reports: the JUnit files of gos golden / check / eval are tested with a real consumer
  python3-junitparser
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  as_root=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
