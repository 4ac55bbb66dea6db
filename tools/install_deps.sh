#!/usr/bin/env bash
# Installs every build and run dependency from Debian's packages (Debian 12).
# Idempotent: packages already present are left alone; nothing is downloaded
# outside the package manager. Uses sudo when not run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libbullet-dev                      # physics
  libassimp-dev                      # meshes
  libmeshoptimizer-dev               # levels of detail for catalogue models that bring none
  liburdfdom-dev libtinyxml-dev      # robot description; its XML parser (joints checked first)
  libegl-dev libgl-dev libepoxy-dev  # EGL + OpenGL headers and loader
  libegl-mesa0 libgl1-mesa-dri       # Mesa's EGL and llvmpipe (no GPU needed)
  libopencv-dev                      # images; run videos (videoio, FFmpeg backend)
  # ROS 1 bags without ROS (src/bag): Debian's rosbag C++ library and the
  # message headers; python3-rosbag reads bags back in tests/bag (with
  # /usr/bin/python3). pluginlib-dev comes with rosbag's headers.
  librosbag-storage-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  python3-rosbag
  libeigen3-dev                      # geometry
  libtorch-dev                       # segmentation network
  libopenblas-dev                    # fast BLAS for libtorch (see below)
  libyaml-cpp-dev                    # configuration
  libssl-dev                         # SHA-256 of the files a run reads (libcrypto)
  nlohmann-json3-dev                 # JSON output
  libgtest-dev libgmock-dev          # tests
  chromium-headless-shell            # a real browser loads report.html in tests/html (report_cli_test)
  libxml2-utils                      # xmllint: JUnit files checked against tests/evaluation/junit.xsd
  # The Python package (src/python, docs/python.md) for Debian's python3,
  # and its tests.
  python3-dev pybind11-dev python3-numpy python3-pytest
  libbenchmark-dev                   # benchmarks
  clang libclang-rt-14-dev           # fuzz targets: clang 14 with libFuzzer, ASan and UBSan (tools/fuzz.sh)
  ccache                             # compiles again only what changed, across clones too (tools/build.sh)
  # Slurm and munge for tools/slurm_submit.sh and the one-node cluster test
  # (tests/cluster, label cluster), which starts its own daemons. Under
  # systemd the packages start munge's service too (slurmd's and slurmctld's
  # fail for want of /etc/slurm/slurm.conf); neither is needed.
  slurmctld slurmd slurm-client munge
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install_deps: all ${#packages[@]} packages present"
fi

# libtorch is several times slower on the reference BLAS than on OpenBLAS:
# make OpenBLAS the system BLAS and LAPACK.
for alt in libblas.so.3 liblapack.so.3; do
  target=$(update-alternatives --list "${alt}-x86_64-linux-gnu" 2>/dev/null | grep -m1 openblas || true)
  if [ -n "$target" ]; then
    $SUDO update-alternatives --quiet --set "${alt}-x86_64-linux-gnu" "$target"
  fi
done
echo "install_deps: BLAS in use: $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3)"
