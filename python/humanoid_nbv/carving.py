"""A scene carved once by one stereo view, and f_e on it (re-exported by humanoid_nbv.studies).

:class:`CarvingSetup` describes it (picklable: worker processes rebuild it),
:func:`carve_once` builds it (the state of the paper's Fig. 2), :func:`make_evaluation_function`
gives the evaluation function f_e on it, the counter from the render stage's factory.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .core import _pose_vector

# --- Landscapes ----------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class CarvingSetup:
    """A scene carved once by one stereo view, and how f_e is evaluated on it (picklable).

    Attributes:
        scene: a built-in scene name (humanoid_nbv.scene.builtin_scene_names()).
        resolution: voxel edge of the occupancy grid, m.
        margin: region of interest = the object's bounds grown by this, m.
        carving_pose: (x, y, z, θx, θy, θz) of the carving view, m and rad.
        landmarks: landmarks picked in the carving view (seeded).
        seed: seed of the sensor noise and the landmark choice.
        backend: visibility counter backend ("raycast" is exact and needs no GL; "gl", "osmesa",
            "egl": render.visibility_backend_names()).
        render_width, render_height: pixels of the visibility renders.
        render_far_plane: far plane of the visibility renders, m: None (default) the stereo
            camera's max_range, as the modeling loop renders (voxels beyond the sensor's reach
            are not counted as seen); math.inf no limit; > 0 that distance.
        parameters: NbvParameters fields by name, over the "figures" preset
            (data/presets/figures.toml: the settings Fig. 2 and 3 were drawn with).
        forbidden: forbidden poses (K × 6) of eq. 12.
    """

    scene: str = "sculpture"
    resolution: float = 0.1
    margin: float = 0.5
    carving_pose: tuple[float, ...] = (-6.0, 0.0, 1.3, 0.0, 0.0, 0.0)
    landmarks: int = 20
    seed: int = 0
    backend: str = "raycast"
    render_width: int = 80
    render_height: int = 60
    render_far_plane: float | None = None
    parameters: tuple[tuple[str, Any], ...] = ()
    forbidden: tuple[tuple[float, ...], ...] = ()

    def with_parameters(self, **values: Any) -> CarvingSetup:
        """A copy with NbvParameters fields set (merged with those already given)."""
        merged = dict(self.parameters)
        merged.update(values)
        return dataclasses.replace(self, parameters=tuple(sorted(merged.items())))

    def with_forbidden(self, *poses: Any) -> CarvingSetup:
        """A copy with more forbidden poses (CameraPose or (6,) each)."""
        added = tuple(tuple(float(v) for v in _pose_vector(p)) for p in poses)
        return dataclasses.replace(self, forbidden=self.forbidden + added)

    def nbv_parameters(self):
        from .config import load_preset
        from .nbv import NbvParameters

        return NbvParameters.from_dict({**load_preset("figures")["nbv"], **dict(self.parameters)})


@dataclasses.dataclass
class CarvedScene:
    """What :func:`carve_once` builds: the scene, its grid after one view, the planning snapshot,
    the landmarks picked in that view and the carving pose."""

    setup: CarvingSetup
    scene: Any
    grid: Any
    snapshot: Any
    landmarks: list
    carving_pose: Any
    camera: Any
    carve_stats: dict

    def object_centre(self) -> np.ndarray:
        return _object_centre(self.scene)


def _object_centre(scene: Any) -> np.ndarray:
    """Centre (3,) m of a scene's object bounding box."""
    lo, hi = (np.asarray(b, float) for b in scene.object_bounds())
    return 0.5 * (lo + hi)


def _camera_pose(vector: Any):
    from .core import CameraPose

    v = _pose_vector(vector)
    return CameraPose(v[:3], v[3:])


def carve_once(setup: CarvingSetup | None = None) -> CarvedScene:
    """Builds the scene of `setup`, its occupancy grid, carves it with one view of the HRP-2
    stereo camera (StereoCamera.hrp2_default()) from ``setup.carving_pose`` and picks the
    landmarks of that view."""
    from .grid import OccupancyGrid, pick_landmarks
    from .scene import builtin_scene
    from .sensor import StereoCamera, StereoSensor

    setup = setup if setup is not None else CarvingSetup()
    scene = builtin_scene(setup.scene)
    grid = OccupancyGrid.for_scene(scene, setup.resolution, setup.margin)
    camera = StereoCamera.hrp2_default()
    sensor = StereoSensor(scene, camera)
    pose = _camera_pose(setup.carving_pose)
    cloud = sensor.capture(pose, setup.seed)
    stats = grid.carve(cloud)
    # pmin_i (eq. 7) in pixels of the visibility renders, not of the sensor's images.
    render_k = _render_intrinsics(camera.intrinsics, setup.render_width, setup.render_height)
    landmarks = pick_landmarks(grid, cloud, pose, render_k, count=setup.landmarks, seed=setup.seed)
    return CarvedScene(setup, scene, grid, grid.snapshot(), list(landmarks), pose, camera, stats)


def _render_intrinsics(sensor_intrinsics: Any, width: int, height: int):
    """The intrinsics the visibility counter renders with (the sensor's, rescaled)."""
    from .render import RenderOptions

    return RenderOptions(width, height).render_intrinsics(sensor_intrinsics)


def _far_plane(setup: CarvingSetup, camera: Any) -> float:
    """The render far plane of `setup` in m as RenderOptions takes it (0: no limit)."""
    far = setup.render_far_plane
    if far is None:
        return float(camera.max_range)  # as the modeling loop renders
    far = float(far)
    if not far > 0.0:
        raise ValueError(
            f"render_far_plane must be None (the camera's max range), > 0 m or inf (no limit), "
            f"got {setup.render_far_plane!r}"
        )
    return 0.0 if math.isinf(far) else far


def make_planner(setup: CarvingSetup, carved: CarvedScene | None = None):
    """The NBV planner (humanoid_nbv.nbv.NbvPlanner) on the carved scene of `setup`: the counter
    of ``setup.backend`` (for a gain criterion wrapped with its metric), the carving view's
    landmarks, ``setup.forbidden``, the parameters of `setup`. Picklable (worker processes
    rebuild the counter)."""
    from .nbv import NbvPlanner
    from .render import RenderOptions

    carved = carved if carved is not None else carve_once(setup)
    far = _far_plane(setup, carved.camera)
    return NbvPlanner(
        carved.snapshot,
        intrinsics=carved.camera.intrinsics,
        landmarks=carved.landmarks,
        parameters=setup.nbv_parameters(),
        backend=setup.backend,
        render=RenderOptions(
            width=setup.render_width, height=setup.render_height, far_plane=float(far) or None
        ),
        forbidden=[np.asarray(p, dtype=float) for p in setup.forbidden],
    )


def make_evaluation_function(setup: CarvingSetup, carved: CarvedScene | None = None):
    """f_e (humanoid_nbv.nbv.EvaluationFunction) of :func:`make_planner` (kept alive by it).
    Module-level so that ``functools.partial(make_evaluation_function, setup)`` pickles."""
    return make_planner(setup, carved).evaluation_function
