#!/usr/bin/env bash
# Installs the Debian packages the toolkit needs, only those that are missing. Idempotent.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev libsundials-dev libboost-program-options-dev libboost-random-dev
  libyaml-cpp-dev libmatio-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib
  pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
