"""Visibility counter (paper §II-A): N_uv, unknown pixels and landmark pixels per camera pose.

The compiled backends come from ``humanoid_nbv._core.render``; this module adds
:class:`ParallelCounter` (one worker process per core, each owning a GL context: llvmpipe renders
on the calling thread and does not scale across contexts of one process) and
:func:`gl_available` (for tests that need GL).
"""

from __future__ import annotations

import hashlib as _hashlib
import multiprocessing as _mp
import os as _os
import signal as _signal
import subprocess as _subprocess
import sys as _sys
from collections.abc import Sequence
from pathlib import Path as _Path
from typing import Any

import numpy as _np

from ._core.render import *  # noqa: F403
from ._core.render import (
    GLBackend,
    InformationGainCounter,
    RenderOptions,
    VisibilityCounter,
    _counter_from_packed,
    _pack_counter_inputs,
    disable_gl_backend,
    gl_backend_compiled,
    gl_backend_disabled_reason,
)
from ._core.render import gl_renderer as _gl_renderer
from ._core.render import make_gain_counter as _make_gain_counter
from ._core.render import make_visibility_counter as _make_visibility_counter

# --- process-wide GL settings of the launcher ------------------------------------------------
#: Environment variable through which a process passes the GL backends it found unusable
#: (isolate_gl) to its child processes, which switch them off when this module is imported.
GL_DISABLED_ENV = "HNBV_GL_DISABLE"
#: ... and the backends whose probe passed, with the GL environment they passed in
#: ("osmesa,egl@<hash>"): a worker process (the NBV pool's, ParallelCounter's) of the same
#: environment then needs no probe of its own (1-4 s each) before it unpickles a planner.
GL_PROBED_ENV = "HNBV_GL_PROBED"


def use_single_threaded_llvmpipe() -> None:
    """Sets LP_NUM_THREADS=0 (unless already set): Mesa's llvmpipe then renders on the calling
    thread instead of its own rasteriser threads, which at 160×120 cost more than they give and
    take the core a second worker process would use (BENCHMARKS.md, render section). Mesa reads
    it when the driver loads, i.e. before the first GL context of the process. The CLI, the
    benchmarks, the tests and this package's worker processes call it; a library user chooses."""
    _os.environ.setdefault("LP_NUM_THREADS", "0")


def _switch_off_inherited() -> None:
    """Switches off the GL backends a parent process found unusable (GL_DISABLED_ENV)."""
    for name in filter(None, _os.environ.get(GL_DISABLED_ENV, "").lower().split(",")):
        if name.strip() in ("osmesa", "egl"):
            disable_gl_backend(
                GLBackend.__members__[name.strip().upper()],
                f"switched off by {GL_DISABLED_ENV} (its driver failed a parent process's probe)",
            )


_switch_off_inherited()


def compiled_gl_backends() -> list[str]:
    """The GL backends this build has, in the order 'auto' and 'gl' try them: 'osmesa' where
    libOSMesa was found at build time (Mesa 25.1 dropped it; ``-DHNBV_WITH_OSMESA=OFF``
    builds without it), then 'egl'."""
    return [b for b in ("osmesa", "egl") if gl_backend_compiled(GLBackend.__members__[b.upper()])]


def gl_available(backend: GLBackend | str | None = None) -> bool:
    """Whether an off-screen GL context of `backend` (default: any) starts in this process.

    Each backend is first tried in a child process (:func:`probe_gl`): one whose driver
    crashes is reported unavailable instead of crashing this process."""
    if isinstance(backend, str):
        backend = {"osmesa": GLBackend.OSMESA, "egl": GLBackend.EGL}[backend.lower()]
    for b in [backend] if backend is not None else [GLBackend.OSMESA, GLBackend.EGL]:
        if probe_gl(b.name.lower()) is not None:
            continue
        try:
            _gl_renderer(b)
            return True
        except RuntimeError:
            pass
    return False


# --- GL probe in a child process ------------------------------------------------------------
# A broken GL driver can kill the process that loads it: Mesa's zink (or a GALLIUM_DRIVER that
# Mesa lacks) segfaults inside OSMesaCreateContextAttribs, and the CLI died with exit 139 and no
# message (issue 18 C3). So a backend is started first in a short child process; one that fails
# there is switched off in this process (disable_gl_backend, and GL_DISABLED_ENV for the
# process's children) before any GL library is loaded here.

_PROBE_CODE = (
    "import sys; sys.path.insert(0, sys.argv[1]); "
    "from humanoid_nbv._core.render import GLBackend, gl_renderer; "
    "print(gl_renderer(GLBackend.__members__[sys.argv[2]]))"
)
_GL_ENV = (
    "GALLIUM_DRIVER",
    "MESA_LOADER_DRIVER_OVERRIDE",
    "LIBGL_ALWAYS_SOFTWARE",
    "EGL_PLATFORM",
    "LD_LIBRARY_PATH",
    "LD_PRELOAD",
)
_probe_cache: dict[tuple[str, tuple[str | None, ...]], str | None] = {}


def _gl_env() -> tuple[str | None, ...]:
    return tuple(_os.environ.get(v) for v in _GL_ENV)


def _env_key(env: tuple[str | None, ...]) -> str:
    return _hashlib.sha256(repr(env).encode()).hexdigest()[:16]


def _inherit_probes() -> None:
    """The probes a parent process passed (GL_PROBED_ENV) for this very GL environment."""
    names, _, key = _os.environ.get(GL_PROBED_ENV, "").partition("@")
    env = _gl_env()
    if key and key == _env_key(env):
        for name in filter(None, names.split(",")):
            if name in ("osmesa", "egl"):
                _probe_cache.setdefault((name, env), None)


_inherit_probes()


def gl_renderer(backend: GLBackend) -> str:
    """'vendor / renderer / version' of a 1×1 context of `backend` started in this process,
    after its probe in a child process (:func:`probe_gl`): RuntimeError saying why when it
    cannot start, never a crashed process."""
    name = backend.name.lower()
    why = probe_gl(name)
    if why is not None:
        raise RuntimeError(f"GL backend {name} cannot start: {why}")
    return _gl_renderer(backend)


def probe_gl(backend: str, timeout: float = 60.0) -> str | None:
    """Start a 1×1 context of `backend` ('osmesa' | 'egl') in a child process: None when it
    starts, else why, in words (its error, or the signal that killed it). Cached per backend and
    GL-related environment; `timeout` s bounds a hanging driver."""
    return _probe_all([backend], timeout)[backend.lower()]


def _probe_all(backends: Sequence[str], timeout: float = 60.0) -> dict[str, str | None]:
    """probe_gl of several backends, their child processes running at once."""
    env = _gl_env()
    # The folder this package was imported from, links not followed: in a dev build
    # (build/dev/python) the modules are links into python/, which has no compiled _core.
    package_root = str(_Path(_os.path.abspath(__file__)).parent.parent)
    out: dict[str, str | None] = {}
    running: dict[str, _subprocess.Popen[str]] = {}
    for backend in backends:
        name = backend.lower()
        if name not in ("osmesa", "egl"):
            raise ValueError(f"probe_gl: backend must be 'osmesa' or 'egl', got {backend!r}")
        switched_off = gl_backend_disabled_reason(GLBackend.__members__[name.upper()])
        if switched_off:  # disable_gl_backend in this process: nothing to probe
            out[name] = f"disabled: {switched_off}"
            continue
        if (name, env) in _probe_cache:
            out[name] = _probe_cache[(name, env)]
            continue
        try:
            running[name] = _subprocess.Popen(
                [_sys.executable, "-c", _PROBE_CODE, package_root, name.upper()],
                stdin=_subprocess.DEVNULL,
                stdout=_subprocess.DEVNULL,
                stderr=_subprocess.PIPE,
                text=True,
            )
        except OSError as e:
            out[name] = f"its probe process could not start ({e})"
    for name, child in running.items():
        try:
            _, stderr = child.communicate(timeout=timeout)
        except _subprocess.TimeoutExpired:
            child.kill()
            child.communicate()
            out[name] = f"its probe process hung for more than {timeout:g} s"
            continue
        if child.returncode == 0:
            out[name] = None
        elif child.returncode < 0:
            try:
                sig = _signal.Signals(-child.returncode).name
            except ValueError:
                sig = f"signal {-child.returncode}"
            out[name] = f"its driver crashed the probe process ({sig})"
        else:
            lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
            last = lines[-1] if lines else f"its probe process exited {child.returncode}"
            out[name] = last.removeprefix("RuntimeError: ")
    for name, why in out.items():
        if not (why or "").startswith("disabled: "):  # switched off here: may come back
            _probe_cache[(name, env)] = why
    passed = sorted(n for (n, e), why in _probe_cache.items() if e == env and why is None)
    if passed:
        _os.environ[GL_PROBED_ENV] = f"{','.join(passed)}@{_env_key(env)}"
    return out


def isolate_gl(backend: str) -> str | None:
    """Before a run with visibility `backend` uses GL in this process: probe the GL backends it
    may use (:func:`probe_gl`) and switch off the failing ones here (disable_gl_backend; and
    GL_DISABLED_ENV, so that this process's children skip them too). Returns
    a one-line warning when some failed and the run goes on without them ('auto': another GL
    backend, else the exact CPU ray cast); raises RuntimeError when the backend named
    ('osmesa', 'egl', or 'gl' = either) cannot start. Other backends: nothing to do, None."""
    return _isolate(backend)[0]


def _isolate(backend: str) -> tuple[str | None, bool]:
    """isolate_gl's warning, and whether a probe of this call failed (False when every failure
    was a backend switched off before: its warning was given then)."""
    if backend not in ("auto", "gl", "osmesa", "egl"):
        return None, False
    compiled = compiled_gl_backends()
    candidates = [b for b in compiled if b == backend] if backend in ("osmesa", "egl") else compiled
    failed = {b: why for b, why in _probe_all(candidates).items() if why is not None}
    new = any(not why.startswith("disabled: ") for why in failed.values())
    if failed:
        for b, why in failed.items():
            if not why.startswith("disabled: "):  # (switched off already: keep its reason)
                disable_gl_backend(GLBackend.__members__[b.upper()], why)
        disabled = _os.environ.get(GL_DISABLED_ENV, "")
        _os.environ[GL_DISABLED_ENV] = ",".join(filter(None, [disabled, *failed]))
    reasons = "; ".join(f"{b}: {why}" for b, why in failed.items())
    working = [b for b in candidates if b not in failed]
    if backend == "auto":
        if not failed:
            return None, False
        instead = working[0] if working else "the CPU ray-cast counter (exact, slower)"
        return f"GL backend unusable ({reasons}): using {instead}", new
    if not working:
        raise RuntimeError(
            f"the visibility backend '{backend}' cannot start ({reasons or 'not compiled in'}): "
            "choose --backend raycast (exact, no GL)"
        )
    return (f"GL backend unusable ({reasons}): using {working[0]}" if failed else None), new


def _isolate_for_python(backend: str) -> None:
    """isolate_gl for a counter made from Python: the failure as a RuntimeWarning (auto/gl
    going on with another backend; once per failed probe, not again for a backend switched off
    before) or a RuntimeError (the named GL backend cannot start). The warning points at the
    line that called this module's function (stacklevel 3)."""
    import warnings

    warning, new = _isolate(str(backend))
    if warning and new:
        warnings.warn(warning, RuntimeWarning, stacklevel=3)


def _guard_gl(backend: str) -> None:
    """Called by the bindings (python/bindings/gl_probe.h) before they make a GL context in this
    process: NbvPlanner (built, from_view, unpickled), GLVisibilityCounter, ModelingSession,
    default_gl_backend, the counter factories. The warning points at the line that called the
    binding (a compiled function has no frame of its own: stacklevel 3 is that line)."""
    _isolate_for_python(backend)


def make_visibility_counter(
    backend: str,
    snapshot: Any,
    landmarks: Any,
    intrinsics: Any,
    options: RenderOptions | None = None,
) -> VisibilityCounter:
    """A counter of the named backend: 'gl' (default GL, falling back to the other), 'osmesa',
    'egl', 'raycast', 'octomap', 'octomap_camera' (``_core.render.make_visibility_counter``).
    A GL backend is first started in a child process (:func:`isolate_gl`), so that a driver
    that crashes (issue 18 C3) is a RuntimeWarning and the other GL backend for 'gl', or a
    RuntimeError naming what failed, never a dead process. ValueError for another name."""
    _isolate_for_python(backend)
    return _make_visibility_counter(
        backend,
        snapshot,
        landmarks,
        intrinsics,
        options if options is not None else RenderOptions(),
    )


def make_gain_counter(
    metric: Any,
    backend: str,
    snapshot: Any,
    landmarks: Any,
    intrinsics: Any,
    options: RenderOptions | None = None,
    implementation: str = "fast",
    gain_options: Any = None,
) -> InformationGainCounter:
    """``_core.render.make_gain_counter`` (an InformationGainCounter of `metric` on the counter
    of `backend`), its GL backend first probed in a child process as for
    :func:`make_visibility_counter`."""
    _isolate_for_python(backend)
    extra = {} if gain_options is None else {"gain_options": gain_options}
    return _make_gain_counter(
        metric,
        backend,
        snapshot,
        landmarks,
        intrinsics,
        options if options is not None else RenderOptions(),
        implementation,
        **extra,
    )


# --- worker side --------------------------------------------------------------------------
_worker_counter: Any = None


def _worker_init(packed: bytes, backend: str) -> None:
    global _worker_counter
    use_single_threaded_llvmpipe()
    _worker_counter = _counter_from_packed(packed, backend)


def _worker_count(poses: _np.ndarray) -> dict[str, _np.ndarray]:
    return _worker_counter.count_batch(poses)


def _worker_backend(_: int) -> str:
    return _worker_counter.backend_name


class ParallelCounter:
    """A visibility counter spread over worker processes, one context each.

    Each worker builds its own counter of `backend` from the same snapshot, landmarks,
    intrinsics and options (sent once, serialised, when the pool starts). ``count_batch`` splits
    the poses into one contiguous chunk per worker and returns the results in order, exactly as
    a single counter's ``count_batch`` would. Start-up costs a process spawn and a mesh build per
    worker (about a second); batches of a few hundred poses amortise the inter-process transfer.
    Use it as a context manager or call :meth:`close`.
    """

    def __init__(
        self,
        snapshot: Any,
        landmarks: Sequence[Any],
        intrinsics: Any,
        options: RenderOptions | None = None,
        backend: str = "gl",
        workers: int | None = None,
        start_method: str = "spawn",
    ) -> None:
        options = options if options is not None else RenderOptions()
        packed = _pack_counter_inputs(snapshot, list(landmarks), intrinsics, options)
        # Fail in the caller's process, with the real error, if the backend cannot start (a
        # GL driver that would crash it is found in a child process first).
        _isolate_for_python(backend)
        probe = _counter_from_packed(packed, backend)
        self.backend_name: str = probe.backend_name
        self.landmark_count = len(landmarks)
        del probe
        self.workers = int(workers) if workers else max(1, min(2, _mp.cpu_count()))
        if self.workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        context = _mp.get_context(start_method)
        self._pool = context.Pool(
            self.workers, initializer=_worker_init, initargs=(packed, self.backend_name)
        )

    def count_batch(self, poses: Any) -> dict[str, _np.ndarray]:
        """Counts of K poses (K, 6): {'unknown_voxels': (K,), 'unknown_pixels': (K,),
        'landmark_pixels': (K, L)}."""
        array = _np.ascontiguousarray(_np.asarray(poses, dtype=_np.float64))
        if array.ndim != 2 or array.shape[1] != 6:
            raise ValueError(f"poses must have shape (K, 6), got {array.shape}")
        if array.shape[0] == 0:
            return {
                "unknown_voxels": _np.zeros(0, _np.int64),
                "unknown_pixels": _np.zeros(0, _np.int64),
                "landmark_pixels": _np.zeros((0, self.landmark_count), _np.int32),
            }
        chunks = [c for c in _np.array_split(array, self.workers) if len(c)]
        parts = self._pool.map(_worker_count, chunks)
        return {key: _np.concatenate([p[key] for p in parts]) for key in parts[0]}

    def count(self, pose: Any) -> dict[str, _np.ndarray]:
        """Counts of one pose (6,) (one round trip to a worker: prefer count_batch)."""
        return self.count_batch(_np.asarray(pose, dtype=_np.float64).reshape(1, 6))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool.join()
            self._pool = None

    def __enter__(self) -> ParallelCounter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        pool = getattr(self, "_pool", None)
        if pool is not None:
            pool.terminate()
