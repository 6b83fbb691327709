#!/usr/bin/env bash
# Installs every Debian 12 package mast needs to build, test and draw figures.
# Idempotent; run as root (or through sudo) on a fresh Debian 12 machine.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git ca-certificates
  coinor-libipopt-dev      # Ipopt 3.11: interior-point NLP solver (found through pkg-config)
  libnlopt-cxx-dev         # NLopt: SLSQP/MMA, COBYLA/BOBYQA, global methods
  libceres-dev             # Ceres Solver 2.1: Levenberg-Marquardt and dogleg least squares for identification
  libsdp-dev               # CSDP: interior-point SDP solver for the dwell-time and Lyapunov LMIs
  libgmp-dev               # GMP integers: the certificate checker's exact positivity test (Bareiss)
  libmpfi-dev              # MPFI intervals on MPFR: the checker's multiple-precision matrix exponentials
  libboost-dev             # Boost.Interval (header-only): the checker's outward-rounded enclosures
  libeigen3-dev            # dense/sparse linear algebra and AutoDiffScalar
  libcgal-dev              # exact 2-D geometry for visibility cones
  libtomlplusplus-dev      # TOML configs with source positions for error messages
  nlohmann-json3-dev       # summary.json writing and CLI --json
  libcli11-dev             # the command line
  libgtest-dev             # tests
  libbenchmark-dev         # benchmarks
  python3-matplotlib python3-numpy   # figures, drawn from the CSV results
  pybind11-dev python3-pybind11 python3-dev   # the Python module `mast` (pybind11 2.10, Debian's python3)
  python3-pytest           # the Python module's tests
  clang libclang-rt-14-dev # libFuzzer for the fuzz run of the XBee frame decoder, and the sanitizer
                           # leg's compiler; the runtimes (ASan, UBSan, libFuzzer) are only
                           # recommended by clang, so they are named here
  libopenmpi-dev openmpi-bin   # Open MPI: `mpirun -n K mast sweep` spreads a sweep over ranks and machines
  sumo                     # SUMO 1.15 (sumo, netconvert): the traffic_fit_sumo experiment fits its sublane
                           # trajectories, and the scale case is timed against it
)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
# libceres-dev depends on ATLAS, whose BLAS and LAPACK take over the system's alternatives at a
# higher priority than the reference ones. Ipopt's MUMPS and CSDP call BLAS and LAPACK, so the
# switch changes their round-off and, on borderline solves, their iteration counts and results.
# mast's results and tests are pinned with the reference BLAS and LAPACK: select them.
arch="$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)"
for lib in blas lapack; do
  $SUDO update-alternatives --quiet --set "lib${lib}.so.3-${arch}" "/usr/lib/${arch}/${lib}/lib${lib}.so.3"
done
