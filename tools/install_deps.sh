#!/usr/bin/env bash
# Installs what is missing for building, testing and running the project on
# Debian 12 (as root, or with sudo). Idempotent and quiet when all is present.
#
#   Debian packages: compiler, ccache, CMake, Eigen, SUNDIALS, Catch2, nlohmann-json,
#                    CLI11, a headless JDK (the lcm-spy jar of our types),
#                    Python venv, iproute2 (network namespaces for LCM tests),
#                    clang 14 with its runtime (libFuzzer), liburdfdom-dev
#                    (the URDF reader of controller/description)
#   .venv/         : project virtualenv with pinned lcm (C++ library, CMake
#                    config, lcm-gen, lcm-logger, Python module), numpy,
#                    matplotlib, mcap, jsonschema, pytest, ruff, foxglove-sdk,
#                    websockets, example-robot-data (URDFs of the shipped
#                    UR5 and Panda, ~131 MB), casadi (C++ headers, libcasadi and
#                    its solver plugins for controller/planner, ~277 MB); with --with-pinocchio also pin==4.1.0
#                    (headers for the benchmark baseline)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${RRR_VENV:-$ROOT/.venv}"
LCM_VERSION="1.5.3"
PY_PACKAGES=("lcm==${LCM_VERSION}" "numpy==2.2.6" "matplotlib==3.10.8"
             "mcap==1.6.0" "jsonschema==4.26.0" "pytest==9.2.0"  # MCAP export and its tests
             "ruff==0.17.7"  # lint of the Python tools (CTest py_ruff)
             "foxglove-sdk==0.30.3" "websockets==17.4"  # the live Foxglove bridge and its protocol test
             "example-robot-data==6.0.0"  # robots/ur_description, robots/panda_description (shipped "ur5", "panda")
             "casadi==3.8.2")  # the planner's solvers: C++ headers, libcasadi, sqpmethod, HPIPM (controller/planner)
# --with-pinocchio: also Pinocchio 4.1 (PyPI pin), the baseline of bench_pinocchio only.
if [ "${1:-}" = "--with-pinocchio" ]; then PY_PACKAGES+=("pin==4.1.0"); fi

DEB_PACKAGES=(g++ make cmake pkg-config libeigen3-dev libsundials-dev catch2
              nlohmann-json3-dev libcli11-dev python3 python3-venv iproute2
              default-jdk-headless
              ccache  # a rebuild of unchanged sources reuses the compile (CMake option RRR_CCACHE)
              liburdfdom-dev  # URDF parser (controller/description)
              clang-14 libclang-rt-14-dev libomp-14-dev)  # clang: libFuzzer targets (label "fuzz"); SUNDIALS' CMake config wants OpenMP

missing=()
for p in "${DEB_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "install_deps: installing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The virtualenv uses Debian's interpreter so that it matches a fresh machine.
PY=/usr/bin/python3
[ -x "$PY" ] || PY="$(command -v python3)"
if [ ! -x "$VENV/bin/python" ]; then
  echo "install_deps: creating virtualenv $VENV"
  "$PY" -m venv "$VENV"
fi
want_ok=1
for spec in "${PY_PACKAGES[@]}"; do
  name="${spec%%==*}"; ver="${spec##*==}"
  have="$("$VENV/bin/python" -c "import importlib.metadata as m; print(m.version('$name'))" 2>/dev/null || true)"
  [ "$have" = "$ver" ] || want_ok=0
done
if [ "$want_ok" -eq 0 ]; then
  echo "install_deps: installing Python packages: ${PY_PACKAGES[*]}"
  "$VENV/bin/pip" install -q --disable-pip-version-check "${PY_PACKAGES[@]}"
fi
