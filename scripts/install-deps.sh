#!/usr/bin/env bash
# Installs the Debian 12 packages ccm-suite needs, and only those that are missing.
# Usage: scripts/install-deps.sh [build|test|bench|fuzz|all]   (default: build)
# Safe to run twice; runs non-interactively; uses sudo only when not root.
set -euo pipefail

profile="${1:-build}"

build_pkgs=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libopenmesh-dev libtbb-dev libassimp-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  tetgen  # the elastic reference's volume mesh (run as a child process)
  libsuitesparse-dev  # CHOLMOD: the elastic reference's Newton systems
  libembree-dev libopenimageio-dev openimageio-tools fonts-dejavu-core
  libcli11-dev nlohmann-json3-dev libfmt-dev libtomlplusplus-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  libjs-three  # the report's 3D viewer: three.js r111 and OrbitControls, copied into every report
)
# assimp-testmodels: real skinned files (X, Collada, glTF 2.0, MD5, ...) for trying `--rig`.
# slurm-wlm, munge, python3: the single-node Slurm cluster of tests/slurm/local_cluster_test.sh.
# python3-dolfinx, python3-gmsh, python3-scipy: the FEniCSx anchor of the elastic reference
# (tests/anchor, ctest label anchor; Debian's /usr/bin/python3 imports them).
test_pkgs=(chromium assimp-testmodels slurm-wlm munge python3 python3-dolfinx python3-gmsh python3-scipy)
bench_pkgs=(libbenchmark-tools python3-scipy)
# make fuzz: clang with libFuzzer and the sanitizer runtimes, llvm-symbolizer for the traces.
fuzz_pkgs=(clang libclang-rt-14-dev llvm)

case "$profile" in
  build) wanted=("${build_pkgs[@]}") ;;
  test) wanted=("${build_pkgs[@]}" "${test_pkgs[@]}") ;;
  bench) wanted=("${build_pkgs[@]}" "${bench_pkgs[@]}") ;;
  fuzz) wanted=("${build_pkgs[@]}" "${fuzz_pkgs[@]}") ;;
  all) wanted=("${build_pkgs[@]}" "${test_pkgs[@]}" "${bench_pkgs[@]}" "${fuzz_pkgs[@]}") ;;
  *) echo "install-deps.sh: unknown profile '$profile' (expected build, test, bench, fuzz or all)" >&2; exit 2 ;;
esac

missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "install-deps.sh: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
