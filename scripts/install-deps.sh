#!/usr/bin/env bash
# Installs every Debian 12 package nbvsc needs to build, test and run. Idempotent; run as root.
# PCL (libpcl-dev, ~400 packages and 1.1 GB) is not listed: neighbour searches, clustering and
# normals use nanoflann (core/geometry/kd_tree.h).
set -euo pipefail

packages=(
  cmake ninja-build pkg-config g++ make git ca-certificates
  libmujoco-dev libosmesa6-dev libgl-dev libopengl-dev libegl-dev libqhull-dev
  libeigen3-dev liboctomap-dev libceres-dev libompl-dev liburdfdom-dev libyaml-cpp-dev
  libnanoflann-dev libpng-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
  # OMPL's CMake config links these three, but libompl-dev does not depend on them.
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  clang-format
  # scripts/depth-figure.py (the pictures of docs/sensor.md) and the report's figures
  # (scripts/report-figures.py).
  python3-matplotlib python3-numpy python3-pil
  # Trials on several cores or hosts through GNU parallel, or on a Slurm cluster (docs/runner.md;
  # the tests use GNU parallel, scripts/check-slurm.sh stands up a one-node cluster from these).
  parallel munge slurmctld slurmd slurm-client
  # Copying a run into results/ without its PLY files and logs (the results folders' READMEs).
  rsync
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages"
