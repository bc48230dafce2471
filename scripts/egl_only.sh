#!/usr/bin/env bash
# The build a Mesa without OSMesa gives (Mesa 25.1 dropped libOSMesa; Debian may follow): no
# OSMesa backend compiled in, EGL (surfaceless llvmpipe here) the only GL backend. CI's third
# job (.ci/run): configure and build the preset "egl-only" (Release, bindings on, build tree
# build/egl-only), the whole C++ suite (ctest), then the whole Python suite on that build's
# extension (build/egl-only/python). Before this job, the NBV worker pool's EGL-only runs failed
# at their first search (EGL_BAD_ACCESS) while every test passed on the OSMesa build. Needs what
# scripts/setup.sh installs and the .venv that scripts/test.sh makes. Extra arguments go to
# pytest.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
if [ -x .venv/bin/cmake ]; then PATH="$repo/.venv/bin:$PATH"; fi
echo "[egl-only] configuring and building without OSMesa (preset egl-only, build/egl-only)"
cmake --preset egl-only >/dev/null
cmake --build --preset egl-only -j2
echo "[egl-only] C++ suite (ctest)"
ctest --preset egl-only
echo "[egl-only] Python suite (pytest) on build/egl-only/python"
PYTHONPATH="$repo/build/egl-only/python" .venv/bin/python - <<'PY'
from humanoid_nbv import render

assert render.compiled_gl_backends() == ["egl"], render.compiled_gl_backends()
PY
PYTHONPATH="$repo/build/egl-only/python" .venv/bin/python -m pytest -q -p no:cacheprovider \
  tests/python "$@"
