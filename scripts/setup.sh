#!/usr/bin/env bash
# One-command set-up on Debian 12 (as root): install missing packages, build, then either run
# the default case (`setup.sh run`) or the default test suite (`setup.sh test`).
set -euo pipefail

mode="${1:-run}"
case "$mode" in run|test) ;; *) echo "usage: $0 [run|test]" >&2; exit 2 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

# Debian packages the build, the tests and the default case need.
packages=(
  build-essential cmake pkg-config git ca-certificates clang-format
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libpugixml-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libopencv-dev libopencv-contrib-dev fonts-dejavu-core libavformat-dev libavcodec-dev libavutil-dev
  libkainjow-mustache-dev nettle-dev libjs-dygraphs libjs-three chromium
  python3 python3-vtk9
  libcgal-dev libgmp-dev libmpfr-dev
)
# Test mode only: clang with libFuzzer and its OpenMP runtime for the fuzz build; Slurm and munge
# for the test that runs sweeps through a real single-node cluster on localhost.
if [ "$mode" = test ]; then packages+=(clang libclang-rt-14-dev libomp-dev slurm-wlm munge); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "== installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "error: run as root to install packages (or install them yourself)" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "== all ${#packages[@]} Debian packages present"
fi

echo "== configuring and building (Release, $(nproc) cores)"
cmake --preset release >/dev/null
if [ "$mode" = test ]; then
  cmake --build --preset release               # everything: the tool, tests, benchmarks
else
  cmake --build --preset release --target upanel   # just the tool
fi

if [ "$mode" = test ]; then
  phase_start=$SECONDS
  echo "== running the default test suite (labels unit, validation, golden, cases; 'slow' excluded)"
  ctest --preset release
  echo "== release tests: $((SECONDS - phase_start)) s"

  # Sanitizers: GCC AddressSanitizer + UndefinedBehaviorSanitizer build, under which
  # the unit and validation labels must pass (any report fails the test).
  phase_start=$SECONDS
  echo "== sanitizers: preset asan (address + undefined), labels unit and validation"
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  ctest --preset asan
  echo "== asan build and tests: $((SECONDS - phase_start)) s"

  # Fuzzing: clang libFuzzer targets for the readers of user files, each a bounded
  # run plus a replay of every input that once failed (fuzz/regressions/).
  phase_start=$SECONDS
  echo "== fuzzing: preset fuzz (clang, libFuzzer + address + undefined), label fuzz"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
  ctest --preset fuzz
  echo "== fuzz build and runs: $((SECONDS - phase_start)) s"
  echo "== all tests passed in $SECONDS s"
else
  echo "== running the default case: cases/02_wing_steady"
  ./build/release/app/upanel run cases/02_wing_steady/case.yaml --out runs/02_wing_steady
  echo "== the default case's report: $root/runs/02_wing_steady/report.html"
  echo "   (the run directory also holds loads.csv, manifest.json, and snapshots.pvd for ParaView)"
fi
