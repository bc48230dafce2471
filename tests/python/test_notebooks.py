"""Every notebook under notebooks/ runs top to bottom at small size (HNBV_NOTEBOOK_SMALL=1), and
the figures and arrays it makes are checked.

The kernel is this interpreter (a kernelspec written to a temporary JUPYTER_PATH), so the
notebooks run against the same build as the rest of the suite. Each notebook keeps its key
arrays in a dict ``results`` and its figures in a dict ``figures``; a cell appended here saves
both, and the test reads them back.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import humanoid_nbv as hn
import numpy as np
import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not hasattr(hn, "render"), reason="built without the render stage"),
]

_DUMP = """
import json as _json
import numpy as _np
_out = {out!r}
_arrays = {{k: _np.asarray(v) for k, v in results.items()}}
_np.savez(_out + "/results.npz", **_arrays)
for _name, _fig in figures.items():
    _fig.savefig(f"{{_out}}/{{_name}}.png", format="png", dpi=60)
with open(_out + "/figures.json", "w") as _f:
    _json.dump(sorted(figures), _f)
"""

# Arrays each notebook must produce: name → (dimensions, must be finite everywhere).
EXPECTED = {
    "01_quickstart": {
        "states": (3, True),
        "nbv_pose": (1, True),
        "search_history": (1, True),
        "depth": (2, False),  # +inf where the view sees nothing
        "posture_q": (1, True),
    },
    "02_fig2_landscape": {
        "f_e": (2, True),
        "unknown_voxels": (2, True),
        "k_d": (2, True),
        "k_l": (2, True),
        "xs": (1, True),
        "ys": (1, True),
    },
    "03_fig3_forbidden_pose": {
        "f_e_before": (2, True),
        "f_e_after": (2, True),
        "n_uv_before": (2, True),
        "n_uv_after": (2, True),
        "k_f_after": (2, True),
        "forbidden": (1, True),
    },
    "04_parameter_sweep": {"final_coverage": (1, True), "views": (1, True)},
    "05_house_modeling": {
        "coverage_curve": (1, True),
        "poses": (2, True),
        "report_bytes": (1, True),
    },
    "registration_paths": {
        "true_path": (2, True),
        "believed_path": (2, True),
        "corrected_path": (2, True),
        "position_error": (1, True),
        "position_error_without": (1, True),
    },
}


@pytest.fixture(scope="module")
def kernel_name(tmp_path_factory) -> str:
    """A kernelspec that runs ipykernel in this interpreter (the venv's python)."""
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / "hnbv-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(
        json.dumps(
            {
                "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
                "display_name": "humanoid_nbv tests",
                "language": "python",
            }
        )
    )
    mp = pytest.MonkeyPatch()
    # The kernel runs in a temporary folder: give it the humanoid_nbv this suite imported (an
    # absolute path; a relative PYTHONPATH would not resolve there).
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(hn.__file__)))
    mp.setenv("PYTHONPATH", os.pathsep.join([package_root, os.environ.get("PYTHONPATH", "")]))
    mp.setenv("JUPYTER_PATH", str(root))
    mp.setenv("JUPYTER_PLATFORM_DIRS", "1")  # no jupyter_core platformdirs DeprecationWarning
    mp.setenv("HNBV_NOTEBOOK_SMALL", "1")
    # The modeling stage's observable-mask cache (notebooks 04 and 05) in a temporary folder.
    mp.setenv("HNBV_CACHE_DIR", str(root / "hnbv_cache"))
    # Notebook 04's sweep cache and notebook 05's run folder (default: new temporary folders).
    mp.setenv("HNBV_SWEEP_CACHE", str(root / "sweep_cache"))
    mp.setenv("HNBV_RUN_DIR", str(root / "house_run"))
    mp.setenv("MPLBACKEND", "Agg")
    yield "hnbv-test"
    mp.undo()


def test_notebooks_exist_without_outputs() -> None:
    names = [p.stem for p in NOTEBOOKS]
    assert names == sorted(EXPECTED), names
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "code":
                assert not cell.outputs and cell.execution_count is None, (
                    f"{path.name} is committed with outputs"
                )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_and_makes_its_figures(path: Path, kernel_name: str, tmp_path) -> None:
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(_DUMP.format(out=str(tmp_path))))
    client = nbclient.NotebookClient(
        nb, kernel_name=kernel_name, timeout=120, resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    arrays = np.load(tmp_path / "results.npz")
    for name, (ndim, finite) in EXPECTED[path.stem].items():
        assert name in arrays, f"{path.stem} did not store results[{name!r}]"
        a = arrays[name]
        assert a.ndim == ndim and a.size > 0, (name, a.shape)
        assert not np.any(np.isnan(a.astype(float))), name
        if finite:
            assert np.all(np.isfinite(a.astype(float))), name
    figures = json.loads((tmp_path / "figures.json").read_text())
    assert figures, f"{path.stem} made no figure"
    from matplotlib.image import imread

    for name in figures:
        image = imread(tmp_path / f"{name}.png")
        assert image.ndim == 3 and min(image.shape[:2]) > 100, (name, image.shape)
        assert np.all(np.isfinite(image)) and image.std() > 0.01, f"{name} is blank"
    if path.stem == "02_fig2_landscape":
        f_e = arrays["f_e"]
        assert f_e.shape == (len(arrays["ys"]), len(arrays["xs"]))
        assert arrays["unknown_voxels"].max() > 0
    if path.stem == "03_fig3_forbidden_pose":
        assert np.all(arrays["f_e_before"].shape == arrays["f_e_after"].shape)
        assert arrays["k_f_after"].max() > 0
        assert np.all(arrays["f_e_after"] >= arrays["f_e_before"])  # converged pair (Fig. 3)
    if path.stem == "04_parameter_sweep":
        assert np.all((arrays["final_coverage"] >= 0) & (arrays["final_coverage"] <= 1))
        assert len(arrays["views"]) == 9 and np.all(arrays["views"] >= 1)
    if path.stem == "registration_paths":
        true, believed = arrays["true_path"], arrays["believed_path"]
        assert true.shape == believed.shape == arrays["corrected_path"].shape
        assert true.shape[1] == 3 and len(true) >= 2
        np.testing.assert_array_equal(true[0], believed[0])  # view 0 defines the map frame
        assert np.abs(true[1:] - believed[1:]).max() > 1e-3  # the drift moved the belief
    if path.stem == "05_house_modeling":
        assert {"coverage", "last_view", "montage"} <= set(figures)
        curve = arrays["coverage_curve"]
        assert np.all((curve >= 0) & (curve <= 1)) and np.all(np.diff(curve) >= -1e-12)
        assert arrays["poses"].shape == (len(curve), 6)
