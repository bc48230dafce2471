"""The objectives comparison of issue 16 through studies.compare_planners: a criterion
dimension, the entropy task (the same run as run_task, plus the map entropy after each view),
the map entropy and the λn calibration."""

from __future__ import annotations

import concurrent.futures as cf
import math

import numpy as np
import pytest
from humanoid_nbv import gain_study, grid, scene, studies

_OPTIONS = studies.QUICK_RUN_OPTIONS
_PARAMETERS = studies.QUICK_RUN_PARAMETERS


def _compare(task, criteria):
    with cf.ThreadPoolExecutor(1) as pool:
        return studies.compare_planners(
            "small",
            ["nbv"],
            seeds=(0,),
            options=_OPTIONS,
            parameters=_PARAMETERS,
            max_views=3,
            executor=pool,
            progress=False,
            criteria=criteria,
            task=task,
        )


@pytest.fixture(scope="module")
def objectives():
    return _compare(gain_study.entropy_task, {"unknown_voxels": 1.0, "kriegel": 0.004})


def test_criteria_are_a_dimension_with_the_map_entropy(objectives) -> None:
    assert set(objectives["criterion"]) == {"unknown_voxels", "kriegel"}
    assert set(objectives["lambda_n"]) == {1.0, 0.004}
    assert (objectives.groupby("criterion")["views"].max() == 3).all()
    for _, part in objectives.groupby("criterion"):
        part = part.sort_values("views")
        h0 = part["initial_entropy"].iloc[0]
        assert h0 > 0 and part["entropy"].iloc[0] < h0  # the first view removes entropy
        assert np.all(np.diff(part["coverage"].to_numpy()) >= -1e-12)


def test_the_entropy_task_runs_run_task_s_run(objectives) -> None:
    plain = _compare(studies.run_task, ["unknown_voxels"])
    mine = objectives[objectives["criterion"] == "unknown_voxels"].reset_index(drop=True)
    np.testing.assert_array_equal(plain["coverage"].to_numpy(), mine["coverage"].to_numpy())
    assert list(plain["stop_reason"]) == list(mine["stop_reason"])
    assert "entropy" not in plain.columns


def test_map_entropy_and_lambda_calibration() -> None:
    small = scene.builtin_scene("small")
    g = grid.OccupancyGrid.for_scene(small, resolution=0.2, margin=0.2)
    voxels = int(np.prod(g.snapshot().states.shape))
    assert gain_study.map_entropy(g) == pytest.approx(voxels * math.log(2.0))  # all unknown
    lambdas = gain_study.calibrate_lambda_n(["unknown_voxels", "kriegel"], poses=4)
    assert lambdas["unknown_voxels"] == 1.0
    assert 0.0 < lambdas["kriegel"] < 1.0 and math.isfinite(lambdas["kriegel"])
    with pytest.raises(ValueError, match="criteria"):
        studies.compare_planners("small", ["nbv"], criteria=[])
