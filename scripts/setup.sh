#!/usr/bin/env bash
# Idempotent set-up of a fresh Debian 12 or 13 machine for humanoid_nbv:
#   1. the Debian packages the C++ build needs (apt-get, as root or through sudo);
#   2. the virtual environment .venv with the Python build and test dependencies.
# Quick when everything is already there: it only checks, and installs what is missing.
# Environment: HNBV_VENV (default: <repo>/.venv), HNBV_PYTHON (default: python3 on PATH).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv=${HNBV_VENV:-$repo/.venv}
python=${HNBV_PYTHON:-python3}
log() { printf '[setup] %s\n' "$*" >&2; }

# ---- 1. Debian packages -------------------------------------------------------------------
debian_packages=(
  build-essential pkg-config
  libeigen3-dev pybind11-dev libnlopt-dev libnlopt-cxx-dev liboctomap-dev
  coinor-libipopt-dev liburdfdom-dev liburdfdom-headers-dev libassimp-dev
  libgl-dev libegl-dev libegl-mesa0 libgles-dev libgtest-dev libgmock-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-features2d-dev
  clang-format
)
# OSMesa is gone from Mesa 25.1 on: take it where the distribution still has it, else the
# renderer uses EGL (surfaceless llvmpipe) alone.
# chromium-headless-shell: the report.html test renders the page in it (skipped without it).
optional_packages=(libosmesa6-dev chromium-headless-shell)

if [ -r /etc/debian_version ]; then
  missing=()
  for p in "${debian_packages[@]}" "${optional_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    log "installing Debian packages: ${missing[*]}"
    $sudo apt-get update -qq
    wanted=()
    for p in "${missing[@]}"; do
      if [[ " ${optional_packages[*]} " == *" $p "* ]] &&
        ! apt-cache show "$p" >/dev/null 2>&1; then
        log "optional package $p is not available on Debian $(cat /etc/debian_version): skipped"
        continue
      fi
      wanted+=("$p")
    done
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
      "${wanted[@]}" >/dev/null
  fi
else
  log "not a Debian system: install the packages listed in scripts/setup.sh yourself"
fi

# ---- 2. virtual environment ---------------------------------------------------------------
if [ ! -x "$venv/bin/python" ]; then
  log "creating the virtual environment $venv"
  "$python" -m venv "$venv"
fi

# pybind11 < 2.12 (Debian 12) only understands numpy 1.x (see python/humanoid_nbv/__init__.py).
pybind11_version=$(sed -n 's/^#define PYBIND11_VERSION_\(MAJOR\|MINOR\) \([0-9]*\)/\2/p' \
  /usr/include/pybind11/detail/common.h 2>/dev/null | paste -sd. -)
constraints="$venv/hnbv-constraints.txt"
if [ -n "$pybind11_version" ] && [ "$(printf '%s\n2.12\n' "$pybind11_version" | sort -V | head -1)" != "2.12" ]; then
  printf 'numpy<2\npandas<3\n' >"$constraints"
else
  : >"$constraints"
fi

# Re-install only when the requirements changed (hash of pyproject.toml and the constraints).
stamp="$venv/.hnbv-requirements"
wanted_hash=$(cat "$repo/pyproject.toml" "$constraints" "$0" | sha256sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted_hash" ]; then
  log "installing Python build and test dependencies into $venv"
  pip_log="$venv/hnbv-pip.log"
  pip() { "$venv/bin/python" -m pip "$@" >>"$pip_log" 2>&1 || { cat "$pip_log" >&2; exit 1; }; }
  : >"$pip_log"
  pip install -q --upgrade pip
  # Build tools for `pip install --no-build-isolation .`, then the package's own dependencies
  # (runtime + test + dev extras, read from pyproject.toml).
  deps=$("$venv/bin/python" - "$repo/pyproject.toml" <<'PY'
import sys
try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib
with open(sys.argv[1], "rb") as f:
    project = tomllib.load(f)["project"]
deps = list(project["dependencies"])
for extra in ("test", "dev"):
    deps += project["optional-dependencies"][extra]
print("\n".join(deps))
PY
)
  mapfile -t dep_list <<<"$deps"
  pip install -q -c "$constraints" \
    "scikit-build-core>=0.10" "cmake>=3.20" ninja "${dep_list[@]}"
  echo "$wanted_hash" >"$stamp"
fi
log "ready: $venv"
