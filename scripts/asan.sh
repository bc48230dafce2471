#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: leaks, out of bounds, use after free, undefined
# behaviour. A report fails the run: ASan stops at the first error, UBSan is compiled with
# -fno-sanitize-recover=undefined (cmake/HnbvOptions.cmake) and runs with halt_on_error=1.
#
#   scripts/asan.sh --cpp   CI's sanitizer job (.ci/run, after scripts/test.sh): the whole C++
#                           suite (ctest) built without the bindings (preset "asan-cpp", build
#                           tree build/asan-cpp). Needs what scripts/setup.sh installs
#                           (the Debian packages; cmake and ninja in .venv).
#   scripts/asan.sh         everything (preset "asan", build/asan, bindings on), by hand or
#                           nightly: the C++ suite, then
#   2. a quick subset of the Python suite on the instrumented extension (build/asan/python),
#      the ASan runtime preloaded into the (uninstrumented) interpreter: the tests that drive
#      the binding boundary hardest — bad input, indices and states (test_safety), the
#      hypothesis property tests over the constructors and evaluators (test_fuzz), the
#      checkpoint and durable-write paths of a run (test_run_safety), grids and cores. Leak
#      detection is off there (CPython and numpy keep their allocations until exit). Needs the
#      set-up and .venv that scripts/test.sh makes. HNBV_ASAN_PYTEST=0 skips step 2.
# LSan ignores Mesa's own per-context leftovers (cmake/lsan_mesa.supp). Why CI runs only the C++
# suite, and what it costs: BENCHMARKS.md "Sanitizers". Extra arguments go to ctest (e.g. -R Grid).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
# cmake and ninja: the ones scripts/setup.sh put in .venv (a fresh Debian has no other).
if [ -x .venv/bin/cmake ]; then PATH="$repo/.venv/bin:$PATH"; fi
preset=asan
if [ "${1:-}" = "--cpp" ]; then
  preset=asan-cpp
  shift
fi
echo "[asan] configuring and building with ASan + UBSan (preset $preset, build/$preset)"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j2
echo "[asan] C++ suite (ctest)"
ctest --preset "$preset" -j2 "$@"
if [ "$preset" = asan ] && [ "${HNBV_ASAN_PYTEST:-1}" != "0" ]; then
  echo "[asan] Python subset (pytest) on the instrumented extension"
  # libstdc++ preloaded with the ASan runtime: python does not link it, and ASan's __cxa_throw
  # interceptor then finds no real __cxa_throw ("CHECK failed: asan_interceptors.cpp:320") at
  # the first C++ exception. GL drivers (llvmpipe's JIT) are not instrumented.
  asan_rt=$(g++ -print-file-name=libasan.so)
  cxx_rt=$(g++ -print-file-name=libstdc++.so)
  [ -f "$asan_rt" ] || { echo "[asan] no libasan.so from g++ ($asan_rt)" >&2; exit 1; }
  # Deselected: the tests that cap a child's address space (RLIMIT_AS), which ASan's shadow
  # memory cannot live under ("ERROR: Failed to mmap").
  LD_PRELOAD="$asan_rt $cxx_rt" \
    ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:detect_odr_violation=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    PYTHONPATH="$repo/build/asan/python" \
    .venv/bin/python -m pytest -q -p no:cacheprovider \
    tests/python/test_safety.py tests/python/test_fuzz.py tests/python/test_run_safety.py \
    tests/python/test_grid.py tests/python/test_core.py \
    -k "not refused_before_any_large_allocation and not random_corruptions_of_grid_files"
fi
