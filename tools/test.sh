#!/usr/bin/env bash
# Set up everything the tests need on a fresh machine, then run them.
#   bash tools/test.sh            (extra pytest arguments are passed on)
# Installs Debian packages (libblas3/liblapack3 for openseespy, chromium for the browser test)
# when they are missing, a virtual environment in .venv, shrm with its test, verify, plot and
# fast, certify and sweep extras (python-flint: the certified path and the exact oracle of the tests;
# dask and zarr: the sweeps of tests/test_sweep_*.py), compiles the kernels (shrm warmup) and runs pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
for pkg in libblas3 liblapack3 chromium; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need_apt+=("$pkg")
done
if [ ${#need_apt[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e ".[test,verify,plot,fast,certify,sweep,dynamics,scene]"
# compile every numba kernel once here (about a minute, said on stderr), not in the first tests
.venv/bin/python -m shrm warmup --all-types
# two worker processes (the CI machine's two cores), each test file on one worker (its module
# fixtures built once); the tests that start services (Dask) pick free ports themselves; -rs names
# every skipped test and its reason in the summary
exec .venv/bin/python -m pytest -q -rs -n 2 --dist loadfile "$@"
