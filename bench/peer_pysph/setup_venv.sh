#!/bin/bash
# Creates a throw-away virtual environment with PySPH 1.0b2 for bench/peer_pysph.
#
#   bench/peer_pysph/setup_venv.sh [VENV_DIR]        (default /tmp/pysph-venv)
#
# Needs Debian's python3 (/usr/bin/python3, 3.11) with its venv module (package
# python3-venv), a C/C++ compiler and network access to PyPI. PySPH is built from its
# source distribution (about 3 minutes on 2 cores). The build dependencies are installed
# first at the pinned versions below and the build runs without pip's build isolation, so
# the build and the run use the same, pinned packages. Nothing outside VENV_DIR is
# changed, except pip's cache and, on the first run of each example, PySPH's cache of
# compiled code in ~/.pysph.
set -euo pipefail

VENV=${1:-/tmp/pysph-venv}
PY=/usr/bin/python3

# Pinned versions: PySPH 1.0b2 (May 2025) needs numpy, Cython, setuptools, wheel, Mako,
# pytools, Beaker, cyarray and compyle to build and to run (its pyproject.toml and
# install_requires); the last three lines are what those pull in. Releases of PySPH's time
# for the direct dependencies; the full list installed is written to VENV_DIR/pip-freeze.txt.
PINS=(
  "numpy==2.2.6"
  "Cython==3.0.12"
  "setuptools==80.9.0"
  "wheel==0.45.1"
  "mako==1.3.10"
  "pytools==2025.1.2"
  "Beaker==1.13.0"
  "cyarray==1.2"
  "compyle==0.9.1"
  "MarkupSafe==3.0.4"
  "platformdirs==4.14.9"
  "typing_extensions==4.16.0"
)
PYSPH="pysph==1.0b2"

if ! $PY -c 'import ensurepip, venv' 2>/dev/null; then
  echo "error: $PY has no venv/ensurepip module; install the Debian package python3-venv" >&2
  exit 2
fi

if [ -x "$VENV/bin/pysph" ] &&
   "$VENV/bin/python" -c 'import pysph; assert pysph.__version__ == "1.0b2"' 2>/dev/null; then
  echo "PySPH 1.0b2 already installed in $VENV"
  exit 0
fi

$PY -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --upgrade "pip==25.1.1"
"$VENV/bin/python" -m pip install "${PINS[@]}"
# The build needs the pinned packages above, so no isolated build environment.
"$VENV/bin/python" -m pip install --no-build-isolation "$PYSPH" "${PINS[@]}"
"$VENV/bin/python" -c 'import pysph, numpy, Cython, compyle
print("PySPH", pysph.__version__, "numpy", numpy.__version__, "Cython", Cython.__version__,
      "compyle", compyle.__version__)'
"$VENV/bin/python" -m pip freeze > "$VENV/pip-freeze.txt"
echo "installed into $VENV (pip freeze in $VENV/pip-freeze.txt)"
