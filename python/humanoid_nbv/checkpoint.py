"""Checkpoints of a modeling run, written durably and checked on resume (issue 18 W1, W5, W7).

A checkpoint is the folder ``checkpoint/`` of a run::

    state.json          the session state, the run log's header and the manifest (below)
    grid_NN.ot          the grid after the last completed view NN (OctoMap full log-odds)
    log/view_NN.json    one file per completed view: its run-log entry and its timings

The log is stored **once**, as a delta per view: a checkpoint writes the new view's file, the
new grid and a ``state.json`` whose size does not grow with the log's views (the state's
landmarks and forbidden poses aside), instead of re-embedding the whole log each time (issue
14). The **manifest** in ``state.json`` holds the configuration's SHA-256, the scene's (mesh,
obstacles, grid lattice), the SHA-256 of the state and log header it holds, the size and
SHA-256 of the grid file, and the number of view files with a hash chain over them
(``chain_n = SHA-256(chain_{n-1} + "\\n" + bytes of view n's file)``): one hash that covers
every view file and their order.

Writing order keeps a good checkpoint at every instant: the view's file and the grid (new
names, durably), then ``state.json`` replaced in one durable rename, and only then the older
grid removed. Every write goes through :mod:`humanoid_nbv._durable` (core/durable_file): a
failed write raises OSError naming the file and leaves the previous checkpoint intact.

On resume everything is checked before the session is touched: a grid from another scene or an
edited / truncated grid, an edited ``next_q`` / ``next_pose``, an edited or dropped log view, a
state from another configuration, an index out of range (``next_view = 2**31 - 1``): each is a
:class:`CheckpointError` (a ValueError) with one line saying what is wrong, never a resumed
run with a different result. Checkpoints of older versions (which embedded the whole log and
had no manifest) are refused with a message saying so.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ._durable import write_text_durably
from .records import SCHEMA_VERSION

#: Version of the checkpoint layout (state.json's "manifest"."version"). 2: the log stored as
#: one file per view under log/ (version 1, a manifest over an embedded log, never shipped).
MANIFEST_VERSION = 2
FORMAT = "humanoid_nbv.checkpoint"
LOG_FOLDER = "log"


class CheckpointError(ValueError):
    """A checkpoint that cannot be resumed; the message says why, on one line."""


def _sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _canonical(data: Any) -> bytes:
    """JSON bytes that do not depend on key order (what the manifest hashes)."""
    return json.dumps(data, sort_keys=True, separators=(",", ":")).encode()


def body_sha256(state: Mapping[str, Any], header: Mapping[str, Any]) -> str:
    """The manifest's hash of the state and the log header held in state.json."""
    return hashlib.sha256(_canonical({"state": state, "log_header": header})).hexdigest()


def _chain(previous: str, data: bytes) -> str:
    return hashlib.sha256(previous.encode() + b"\n" + data).hexdigest()


def scene_digest(scene: Any, origin: Any, resolution: float, dims: Any) -> str:
    """SHA-256 of a scene (the object's mesh and the obstacles) and of the grid lattice over it
    (origin (3,) m, resolution m, dims (3,)): what makes a grid file belong to a run."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(scene.object.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(scene.object.faces, dtype=np.int64).tobytes())
    for o in scene.obstacles:
        h.update(
            repr(([float(x) for x in o.min], [float(x) for x in o.max], o.occludes_view)).encode()
        )
    h.update(repr(([float(x) for x in origin], float(resolution), [int(x) for x in dims])).encode())
    return h.hexdigest()


def _view_file(folder: Path, index: int) -> Path:
    return folder / LOG_FOLDER / f"view_{index:02d}.json"


def _log_header(log: Mapping[str, Any]) -> dict[str, Any]:
    """The log without its per-view lists (views, timings.views), key order kept, so that the
    header filled with the view files is the log again, byte for byte once serialised."""
    header = {k: v for k, v in log.items()}
    header["views"] = []
    timings = dict(log.get("timings") or {})
    timings["views"] = []
    header["timings"] = timings
    return header


class CheckpointWriter:
    """Writes a run's checkpoints into `folder` (created), continuing a chain of `views`
    view files whose chain hash is `chain` (a fresh run: 0 and "")."""

    def __init__(
        self, folder: Path, config_key: str, scene_key: str, views: int = 0, chain: str = ""
    ) -> None:
        self.folder = Path(folder)
        self.config_key = config_key
        self.scene_key = scene_key
        self.views = views
        self.chain = chain
        (self.folder / LOG_FOLDER).mkdir(parents=True, exist_ok=True)

    def write(self, grid_name: str, state: Mapping[str, Any], log: Mapping[str, Any]) -> None:
        """Checkpoint the views of `log` not written yet, and `state` naming the grid file
        `grid_name` (in the folder already, written durably); then remove the older grids and
        any stale view file. OSError (the file and the reason) when a write fails; the previous
        checkpoint is then left as it was (and this writer too)."""
        views, timings = log["views"], log["timings"]["views"]
        if len(views) != len(timings) or len(views) < self.views:
            raise ValueError(
                f"checkpoint: the log holds {len(views)} views and {len(timings)} view timings, "
                f"{self.views} of them checkpointed already"
            )
        chain = self.chain
        for i in range(self.views, len(views)):
            text = json.dumps({"index": i, "view": views[i], "timing": timings[i]}, indent=1)
            write_text_durably(_view_file(self.folder, i), text + "\n")
            chain = _chain(chain, (text + "\n").encode())
        grid = self.folder / grid_name
        header = _log_header(log)
        manifest = {
            "version": MANIFEST_VERSION,
            "config_sha256": self.config_key,
            "scene_sha256": self.scene_key,
            "body_sha256": body_sha256(state, header),
            "files": {grid_name: {"size": grid.stat().st_size, "sha256": _sha256_file(grid)}},
            "log_views": {"count": len(views), "chain_sha256": chain},
        }
        text = json.dumps(
            {
                "format": FORMAT,
                "manifest": manifest,
                "config_key": self.config_key,
                "grid_file": grid_name,
                "state": state,
                "log_header": header,
            },
            indent=1,
        )
        write_text_durably(self.folder / "state.json", text + "\n")
        self.views, self.chain = len(views), chain
        for old in self.folder.glob("grid_*.ot"):
            if old.name != grid_name:
                old.unlink(missing_ok=True)
        for old in (self.folder / LOG_FOLDER).glob("view_*.json"):
            index = old.stem.removeprefix("view_")
            if not index.isdigit() or int(index) >= self.views:
                old.unlink(missing_ok=True)  # of an older, longer run in the same folder


def _int_in(d: Mapping[str, Any], key: str, lo: int, hi: int, what: str) -> int:
    v = d.get(key)
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise CheckpointError(f"{what}: {key} must be an integer in [{lo}, {hi}], got {v!r}")
    return v


def _finite_list(d: Mapping[str, Any], key: str, n: int, what: str) -> None:
    v = d.get(key)
    if (
        not isinstance(v, list)
        or len(v) != n
        or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v
        )
    ):
        raise CheckpointError(f"{what}: {key} must be a list of {n} finite numbers")


def read_checkpoint(
    folder: Path, config_key: str, scene_key: str, max_views: int, nq: int
) -> tuple[Path, dict[str, Any], dict[str, Any], CheckpointWriter]:
    """(grid file, state dict, log, writer continuing it) of the checkpoint in `folder`, after
    checking its manifest against the files, this run's configuration and scene, and its
    indices. CheckpointError saying what is wrong otherwise."""
    folder = Path(folder)
    path = folder / "state.json"
    what = str(path)
    try:
        saved = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise CheckpointError(f"{what} cannot be read as JSON ({e}): start afresh") from None
    if not isinstance(saved, dict) or not isinstance(saved.get("manifest"), dict):
        raise CheckpointError(
            f"{what} has no manifest: a checkpoint of an older humanoid_nbv (the whole log "
            "embedded, no integrity check) or a damaged one; it cannot be resumed, start afresh "
            "without --resume"
        )
    m = saved["manifest"]
    if m.get("version") != MANIFEST_VERSION or saved.get("format") != FORMAT:
        raise CheckpointError(
            f"{what}: checkpoint format version {m.get('version')!r} is not supported (this "
            f"humanoid_nbv reads version {MANIFEST_VERSION}); start afresh without --resume"
        )
    header = saved.get("log_header")
    written = header.get("schema_version") if isinstance(header, dict) else None
    if written != SCHEMA_VERSION:
        # Before the configuration check: an older version's configuration differs anyway (a
        # section or key added since), and "another configuration" would send the user looking
        # for an option they never changed.
        raise CheckpointError(
            f"{what} was written by another humanoid_nbv version (run log schema {written!r}; "
            f"this one writes and resumes schema {SCHEMA_VERSION}): it cannot be resumed, start "
            "afresh without --resume (or with another --out)"
        )
    if m.get("config_sha256") != config_key or saved.get("config_key") != config_key:
        raise CheckpointError(
            f"{folder.parent} holds a run with another configuration: resume it with the same "
            "options, or choose another --out"
        )
    if m.get("scene_sha256") != scene_key:
        raise CheckpointError(f"{what} belongs to another scene or grid lattice than this run")
    state, header = saved.get("state"), saved.get("log_header")
    if not isinstance(state, dict) or not isinstance(header, dict):
        raise CheckpointError(f"{what} lacks its state or its log header")
    if body_sha256(state, header) != m.get("body_sha256"):
        raise CheckpointError(
            f"{what} was changed after it was written (its state or log header does not match "
            "the manifest's SHA-256)"
        )
    grid_name = saved.get("grid_file")
    files = m.get("files")
    if not isinstance(grid_name, str) or not isinstance(files, dict) or grid_name not in files:
        raise CheckpointError(f"{what}: the manifest does not list the grid file")
    if Path(grid_name).name != grid_name:
        raise CheckpointError(f"{what}: grid file {grid_name!r} is not a plain file name")
    grid = folder / grid_name
    if not grid.is_file():
        raise CheckpointError(f"{what}: its grid file {grid} is missing")
    expected = files[grid_name]
    if grid.stat().st_size != expected.get("size") or _sha256_file(grid) != expected.get("sha256"):
        raise CheckpointError(
            f"{grid} is not the grid this checkpoint wrote (size or SHA-256 differs): it was "
            "changed, truncated or replaced"
        )
    # Indices before the view files are read (a matching manifest was written by this code,
    # but an index is cheap to check, and the C++ restore checks next_view too).
    next_view = _int_in(state, "next_view", 0, max_views, what)
    log_views = m.get("log_views")
    if not isinstance(log_views, dict) or log_views.get("count") != next_view:
        raise CheckpointError(
            f"{what}: the manifest lists {log_views and log_views.get('count')!r} log views "
            f"but next_view is {next_view}"
        )
    _finite_list(state, "next_q", nq, what)
    for key in ("next_pose", "next_desired"):
        pose = state.get(key)
        if not isinstance(pose, dict):
            raise CheckpointError(f"{what}: {key} is missing")
        _finite_list(pose, "position", 3, f"{what} {key}")
        _finite_list(pose, "angles", 3, f"{what} {key}")
    # The log: the header filled with the view files, checked against the chain hash.
    chain, views, timings = "", [], []
    for i in range(next_view):
        view_path = _view_file(folder, i)
        try:
            data = view_path.read_bytes()
            entry = json.loads(data)
        except OSError as e:
            raise CheckpointError(f"{what}: its log view {view_path} is missing ({e})") from None
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            raise CheckpointError(f"{view_path} cannot be read as JSON ({e})") from None
        chain = _chain(chain, data)
        if not isinstance(entry, dict) or entry.get("index") != i:
            raise CheckpointError(f"{view_path} is not the log entry of view {i}")
        views.append(entry.get("view"))
        timings.append(entry.get("timing"))
    if chain != log_views.get("chain_sha256"):
        raise CheckpointError(
            f"{folder / LOG_FOLDER}: the log views were changed, replaced or reordered after "
            "they were written (their hash chain does not match the manifest)"
        )
    log = header
    log["views"] = views
    if not isinstance(log.get("timings"), dict):
        raise CheckpointError(f"{what}: the log header has no timings")
    log["timings"]["views"] = timings
    writer = CheckpointWriter(folder, config_key, scene_key, next_view, chain)
    return grid, state, log, writer
