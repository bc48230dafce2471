"""The committed stubs python/humanoid_nbv/_core/*.pyi match the built extension."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _stubs_module():
    spec = importlib.util.spec_from_file_location("hnbv_stubs", REPO / "scripts" / "stubs.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


def test_committed_stubs_are_in_sync() -> None:
    pytest.importorskip("pybind11_stubgen")
    diff = _stubs_module().diff_against_committed()
    assert not diff, "stubs are stale: run `python scripts/stubs.py`\n" + diff


def test_every_submodule_has_a_stub() -> None:
    import humanoid_nbv._core as core

    committed = {p.stem for p in (REPO / "python/humanoid_nbv/_core").glob("*.pyi")}
    submodules = {name for name in dir(core) if type(getattr(core, name)).__name__ == "module"}
    assert submodules <= committed
