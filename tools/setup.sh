#!/usr/bin/env bash
# flexrom set-up: installs every build and run dependency from Debian's packages and the Python
# side of the plotting/benchmark tools into a project virtual environment (.venv).
# Idempotent: when everything is present it only checks and returns in about a second.
#
#   tools/setup.sh            # install what is missing
#   FLEXROM_NO_APT=1 tools/setup.sh   # never call apt-get (report what is missing instead)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

debian_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev            # dense and sparse algebra
  libsuitesparse-dev       # CHOLMOD (supernodal sparse Cholesky)
  libopenblas-dev          # BLAS/LAPACK for the supernodal path
  libspectra-dev           # Lanczos eigen solvers
  libceres-dev             # model updating (least squares, covariance)
  libnlopt-cxx-dev         # global and constrained optimization
  libhdf5-dev              # results and reduced models
  libgtest-dev googletest  # unit tests
  libcli11-dev             # command line
  libtomlplusplus-dev      # case files
  libfmt-dev               # formatting
  nlohmann-json3-dev       # JSON output
  libfftw3-dev             # spectra (PSD)
  calculix-ccx             # independent FE solver for cross-checks
  python3 python3-venv     # Debian's interpreter for the tools' virtual environment
)

missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ -n "${FLEXROM_NO_APT:-}" ]]; then
    echo "setup: missing Debian packages: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  if ! "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >/tmp/flexrom-apt.log 2>&1; then
    "${sudo_cmd[@]}" apt-get update -q >>/tmp/flexrom-apt.log 2>&1
    "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >>/tmp/flexrom-apt.log 2>&1 ||
      { echo "setup: apt-get failed, see /tmp/flexrom-apt.log" >&2; exit 1; }
  fi
fi

# Python tools (plots, report, benchmark peers) live in .venv built on Debian's own interpreter,
# so that it works whatever python3 is first on PATH.
venv="$here/.venv"
py_packages=(numpy scipy h5py matplotlib)
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import numpy, scipy, h5py, matplotlib" 2>/dev/null; then
  echo "setup: creating Python environment in .venv"
  /usr/bin/python3 -m venv "$venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "${py_packages[@]}"
fi
# scikit-sparse (CHOLMOD for scipy) is an optional benchmark peer. 0.4.12 is the last release that
# builds against Debian 12's SuiteSparse 5; its sdist pins old numpy headers, so it is built without
# build isolation against the environment's own numpy (with Cython 3), else it fails to import.
if [[ -z "${FLEXROM_NO_SKSPARSE:-}" ]] && ! "$venv/bin/python" -c "import sksparse.cholmod" 2>/dev/null; then
  if [[ ! -f "$venv/.sksparse-failed" ]]; then
    { "$venv/bin/python" -m pip install -q --disable-pip-version-check cython setuptools wheel &&
      "$venv/bin/python" -m pip install -q --disable-pip-version-check --no-cache-dir --no-build-isolation \
        --force-reinstall --no-deps "scikit-sparse==0.4.12" &&
      "$venv/bin/python" -c "import sksparse.cholmod"; } >/tmp/flexrom-sksparse.log 2>&1 ||
      { touch "$venv/.sksparse-failed"; echo "setup: scikit-sparse did not install (optional benchmark peer); see /tmp/flexrom-sksparse.log"; }
  fi
fi
echo "setup: ok"
