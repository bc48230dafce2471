"""The README's planning-step example runs as written (its first code block after the heading),
with the exact ray-cast counter so that it needs no GL context."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def _block_after(heading: str) -> str:
    text = README.read_text(encoding="utf-8")
    start = text.index(heading)
    match = re.search(r"```python\n(.*?)```", text[start:], re.S)
    assert match is not None, f"no python block after {heading!r}"
    return match.group(1)


def test_readme_planning_step_runs_and_is_at_most_six_lines() -> None:
    pytest.importorskip("humanoid_nbv.render")
    code = _block_after("### One planning step")
    lines = code.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("house, camera"))
    last = next(i for i, line in enumerate(lines) if line.startswith("result = planner.plan"))
    statements = [line for line in lines[first : last + 1] if not line.startswith(" ")]
    assert len(statements) <= 6, statements
    code = code.replace("landmarks=10,", 'landmarks=10, backend="raycast",')
    scope: dict = {}
    exec(compile(code, str(README), "exec"), scope)  # noqa: S102 - the README's own example
    result, planner = scope["result"], scope["planner"]
    assert result.breakdown.unknown_voxels > 500
    assert planner.backend_used == "raycast"
    assert len(planner.landmarks) == 10
    # pmin_i in the render's pixels: 160×120 has 1/4 the pixels of the 320×240 sensor.
    assert planner.render_intrinsics.width == 160
