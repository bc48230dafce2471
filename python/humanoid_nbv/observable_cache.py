"""The observable surface of a run's scene (grid.compute_observable_surface under the run's
camera and NBV constraints), cached on disk by a hash of everything its definition reads
(docs/run_log.md "Observable surface voxels"). The cache lives in $HNBV_CACHE_DIR, else
$XDG_CACHE_HOME/humanoid_nbv, else ~/.cache/humanoid_nbv; a damaged entry is recomputed."""

from __future__ import annotations

import hashlib
import io
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ._core.grid import ObservableOptions, compute_observable_surface
from ._core.modeling import ModelingSession
from ._durable import write_bytes_durably
from .checkpoint import scene_digest


def _observable_options(values: Mapping[str, Any]) -> ObservableOptions:
    return ObservableOptions.from_dict(dict(values))


def _cache_dir() -> Path:
    base = os.environ.get("HNBV_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "humanoid_nbv"
    )
    return Path(base) / "observable"


def observable_mask(session: ModelingSession, values: Mapping[str, Any]) -> tuple[np.ndarray, bool]:
    """The session's observable mask (nx, ny, nz) uint8, from the cache when there (and whether
    it was). The cache key hashes the scene (mesh and obstacles), the lattice, the camera and
    the NBV constraints that enter the definition."""
    scene, truth, camera, nbv = (
        session.scene,
        session.ground_truth,
        session.camera,
        session.nbv_parameters,
    )
    h = hashlib.sha256()
    # The scene (mesh, obstacles) and the lattice: the checkpoints' scene key.
    h.update(
        scene_digest(
            scene, session.grid_origin, session.grid_resolution, session.grid_dims
        ).encode()
    )
    k = camera.intrinsics
    h.update(
        repr(
            (
                (k.width, k.height, k.fx, k.fy, k.cx, k.cy),
                camera.min_range,
                camera.max_range,
                nbv.z_min,
                nbv.z_max,
                nbv.pitch_min,
                nbv.pitch_max,
                nbv.d_min,
                sorted(values.items()),
                1,  # definition version
            )
        ).encode()
    )
    path = _cache_dir() / f"{h.hexdigest()[:24]}.npy"
    if path.is_file():
        try:
            mask = np.load(path, allow_pickle=False)
            if (
                mask.shape == tuple(int(x) for x in session.grid_dims)
                and np.isin(mask, (0, 1)).all()
            ):
                return mask.astype(np.uint8), True
        except (OSError, ValueError):
            pass  # unreadable or damaged: computed again and rewritten
    mask = compute_observable_surface(
        scene,
        truth,
        camera,
        z_range=(nbv.z_min, nbv.z_max),
        pitch_range=(nbv.pitch_min, nbv.pitch_max),
        d_min=nbv.d_min,
        options=_observable_options(values),
    )
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        buffer = io.BytesIO()
        np.save(buffer, mask)
        write_bytes_durably(path, buffer.getvalue())
    except OSError:
        pass  # a read-only or full cache only costs the recomputation next time
    return mask, False
