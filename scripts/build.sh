#!/usr/bin/env bash
# Configures and builds the toolkit. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# BUILD_DIR defaults to build/. HALE_SANITIZE=1 builds with ASan+UBSan into build-asan/.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
[ $# -gt 0 ] && shift
args=(-DCMAKE_BUILD_TYPE=Release)
# The MPI campaign runner and its test (mpirun -np 2) whenever OpenMPI is installed.
command -v mpicxx >/dev/null 2>&1 && args+=(-DHALE_WITH_MPI=ON)
if [ "${HALE_SANITIZE:-0}" = 1 ]; then
  args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DHALE_SANITIZE=ON -DHALE_BUILD_BENCH=OFF)
  command -v mpicxx >/dev/null 2>&1 && args+=(-DHALE_WITH_MPI=ON)
fi
cmake -S . -B "$dir" "${args[@]}" "$@" >/dev/null
cmake --build "$dir" -j"$(nproc)"
