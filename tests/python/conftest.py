"""Shared pytest set-up: the Hypothesis profiles of the property tests (test_fuzz.py).

"ci" (the default, the README's test command): a bounded number of examples per property,
derandomised so that a run is reproducible. "nightly" (HYPOTHESIS_PROFILE=nightly, see
scripts/fuzz_nightly.sh): many more, random.
"""

from __future__ import annotations

import os

import pytest

# The launcher's llvmpipe setting (humanoid_nbv.render.use_single_threaded_llvmpipe), before any
# GL context of the test process starts.
os.environ.setdefault("LP_NUM_THREADS", "0")


@pytest.fixture
def no_gl(monkeypatch):
    """Every GL backend switched off in this process (as on a machine without GL), then back;
    render.GL_DISABLED_ENV, which render.isolate_gl sets for child processes, is restored too."""
    from humanoid_nbv import render

    monkeypatch.setenv(render.GL_DISABLED_ENV, "")  # restored (removed) at the end
    backends = [render.GLBackend.OSMESA, render.GLBackend.EGL]
    for b in backends:
        render.disable_gl_backend(b, "test: as on a machine without GL")
    yield
    for b in backends:
        render.enable_gl_backend(b)


try:
    from hypothesis import HealthCheck, settings
except ImportError:  # the property tests skip themselves
    pass
else:
    settings.register_profile(
        "ci",
        max_examples=40,
        deadline=None,
        derandomize=True,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )
    settings.register_profile(
        "nightly",
        max_examples=3000,
        deadline=None,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )
    settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
