"""The typed configuration layer (issue 14): every option type is driven by its C++ field table.

Every type is built with keywords, round-trips through dict, TOML and pickle, and its Python
view (attributes, to_dict, fields()) is the C++ defaults: there is no second table.
"""

from __future__ import annotations

import copy
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from humanoid_nbv import config, grid, modeling, nbv, posture, render, sensor

REPO = Path(__file__).resolve().parents[2]

#: Every option type, with keyword values that differ from the defaults (one of each kind the
#: type has: optional values set and None, choices, pose lists, seeds above 2^53).
CASES = [
    (
        nbv.NbvParameters,
        {
            "delta": 0.5,
            "method": "cobyla",
            "criterion": "unknown_pixels",
            "max_restarts": 3,
            "seed": 2**60 + 1,
            "start_offsets": [[0.0] * 6, [1.0, 2.0, 0.0, 0.0, 0.0, 0.5]],
        },
    ),
    (
        modeling.ModelingOptions,
        {
            "max_views": 3,
            "backend": "raycast",
            "render_far_plane": float("inf"),
            "ring_radius": 7.5,
            "fit_camera_height_to_robot": False,
            "seed": 2**63 + 5,
            "initial_pose": [1.0, -2.0, 1.3, 0.0, 0.1, 1.5],
        },
    ),
    (grid.ObservableOptions, {"heights": 1, "points_per_voxel": 1, "reach": 3.0}),
    (posture.PostureOptions, {"time_limit": 2.5, "hessian": "objective", "max_iterations": 50}),
    (sensor.StereoCamera, {"width": 160, "height": 120, "max_range": 8.0, "noise_sigma": 0.25}),
    (render.RenderOptions, {"width": 80, "height": 60, "far_plane": 9.0, "near_plane": 0.1}),
    (nbv.LandscapeOptions, {"look_at": [1.0, 2.0, 0.5], "yaw_starts": 4}),
]
IDS = [cls.__name__ for cls, _ in CASES]


def _same(a, b) -> bool:
    return np.array_equal(np.asarray(a, dtype=object), np.asarray(b, dtype=object))


@pytest.mark.parametrize(("cls", "values"), CASES, ids=IDS)
def test_keywords_and_round_trips(cls, values) -> None:
    obj = cls(**values)
    assert obj != cls() and obj == cls(**values)
    d = obj.to_dict()
    for key, value in values.items():
        if isinstance(value, list) and key not in ("initial_pose", "look_at"):
            assert d[key] == value
        elif key not in ("initial_pose",):
            assert _same(d[key], value), key
    assert list(d) == [f["name"] for f in cls.fields()]
    assert cls.from_dict(d) == obj
    assert cls.from_toml(obj.to_toml()) == obj
    assert pickle.loads(pickle.dumps(obj)) == obj
    assert copy.deepcopy(obj) == obj and obj.copy() == obj
    assert repr(obj).startswith(f"{cls.__name__}(")
    again = cls()
    again.update(values)
    assert again == obj


@pytest.mark.parametrize(("cls", "values"), CASES, ids=IDS)
def test_cpp_defaults_are_the_python_view(cls, values) -> None:
    fields = cls.fields()
    names = [f["name"] for f in fields]
    # The attributes are the table's fields, nothing declared beside it.
    properties = [n for n, v in vars(cls).items() if isinstance(v, property)]
    assert set(names) <= set(properties)
    assert set(properties) - set(names) <= {"focal_baseline", "intrinsics", "section"}
    defaults = cls()
    assert defaults == cls() and defaults.to_dict() == {f["name"]: f["default"] for f in fields}
    for f in fields:
        value = getattr(defaults, f["name"])
        if f["kind"].startswith("list") or f["kind"].startswith("("):
            if value is not None and not isinstance(value, list):
                value = np.asarray(value.vector() if hasattr(value, "vector") else value)
                np.testing.assert_array_equal(value, np.asarray(f["default"]))
        else:
            assert value == f["default"], f["name"]
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'no_such_field'.*fields: "):
        cls(no_such_field=1)
    with pytest.raises(ValueError, match=r"unknown .* parameter 'no_such_field'"):
        cls.from_dict({"no_such_field": 1})


def test_run_config_defaults_are_the_cpp_defaults() -> None:
    full = config.RunConfig().to_dict()
    for section, cls in config.SECTIONS.items():
        expected = cls().to_dict()
        if section == "modeling":
            expected["seed"] = 1
        assert full[section] == expected, section
    assert not [n for n in vars(modeling) if n.startswith("DEFAULT_")]
    assert not [n for n in vars(config) if n.startswith("DEFAULT_")]


def test_validation_names_the_field() -> None:
    with pytest.raises(ValueError, match=r"nbv\.z_scale must be > 0, got 0\.0"):
        nbv.NbvParameters(z_scale=0.0)
    with pytest.raises(ValueError, match=r"nbv\.z_min \(2\) must be ≤ nbv\.z_max \(1\.6\)"):
        nbv.NbvParameters(z_min=2.0)
    with pytest.raises(ValueError, match=r"modeling\.max_views must be ≥ 1, got 0"):
        modeling.ModelingOptions(max_views=0)
    with pytest.raises(ValueError, match=r"modeling\.max_views must be an integer"):
        modeling.ModelingOptions(max_views=2.5)
    with pytest.raises(ValueError, match=r"modeling\.ring_radius must be > 0"):
        modeling.ModelingOptions(ring_radius=0.0)
    with pytest.raises(ValueError, match=r"unknown posture\.hessian 'exact'"):
        posture.PostureOptions(hessian="exact")
    with pytest.raises(ValueError, match=r"nbv\.seed must be in \[0, 2\^64\)"):
        nbv.NbvParameters(seed=-1)
    with pytest.raises(ValueError, match=r"nbv\.seed must be in \[0, 2\^64\)"):
        nbv.NbvParameters(seed=2**64)
    o = modeling.ModelingOptions()
    with pytest.raises(ValueError, match="modeling.coverage_target must be in"):
        o.coverage_target = 1.5
    with pytest.raises(ValueError, match="modeling.coverage_target"):
        o.update({"max_views": 5, "coverage_target": 0.0})
    assert o.max_views == modeling.ModelingOptions().max_views  # unchanged on error


def test_seed_above_2_53_round_trips_exactly() -> None:
    seed = 2**53 + 1  # not a double
    p = nbv.NbvParameters(seed=seed)
    assert p.seed == seed and nbv.NbvParameters.from_dict(p.to_dict()).seed == seed
    assert f"seed = {seed}\n" in p.to_toml()
    assert nbv.NbvParameters.from_toml(p.to_toml()).seed == seed


def test_none_is_the_automatic_choice() -> None:
    o = modeling.ModelingOptions()
    assert o.render_far_plane is None and o.ring_radius is None and o.initial_pose is None
    assert "# render_far_plane = None" in o.to_toml()
    o.ring_radius = 4.0
    o.ring_radius = None
    assert o == modeling.ModelingOptions()
    r = render.RenderOptions()
    assert r.far_plane is None and r.scale is None


def test_configuration_page_is_in_sync() -> None:
    check = subprocess.run(
        [sys.executable, str(REPO / "scripts" / "configuration_doc.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert check.returncode == 0, "run python scripts/configuration_doc.py\n" + check.stdout


def test_house_preset_is_a_parameter_file_on_top_of_the_defaults() -> None:
    assert "house" in config.preset_names()
    house = config.load_preset("house")
    cfg = config.config_from_parameters(house, scene="house")
    full = cfg.to_dict()
    assert full["modeling"]["inner_ring_starts"] == house["modeling"]["inner_ring_starts"] > 0
    assert full["nbv"]["d_min"] == house["nbv"]["d_min"] < nbv.NbvParameters().d_min
    with pytest.raises(ValueError, match="unknown preset 'castle'"):
        config.load_preset("castle")
