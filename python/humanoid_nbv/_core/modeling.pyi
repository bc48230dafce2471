"""
The modeling loop (paper §III-B, docs/design.md §6): a ModelingSession senses, carves, picks landmarks, searches the next best view and solves the posture, view after view.
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.grid
import humanoid_nbv._core.nbv
import humanoid_nbv._core.posture
import humanoid_nbv._core.registration
import humanoid_nbv._core.robot
import humanoid_nbv._core.scene
import humanoid_nbv._core.sensor
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ModelingEvent', 'ModelingOptions', 'ModelingSession', 'PostureAttempt', 'PostureStatus', 'SessionState', 'StageTimes', 'StopReason', 'ViewRecord', 'framing_far_plane', 'ring_poses', 'view_planner_names', 'view_seed']
class ModelingOptions:
    """
    Settings of the modeling loop (paper §III-B): grid, landmarks, stop rules, visibility render and the extra NBV starts around and inside the object.
    
    ModelingOptions(**fields): every field by keyword (validated); fields: resolution, roi_margin, landmarks_per_view, landmark_min_pixels_fraction, max_views, coverage_target, stop_at_coverage_target, min_expected_gain, min_gain_fraction, forbid_empty_views, max_posture_attempts, backend, render_width, render_height, render_far_plane, ring_starts, ring_radius, centre_starts, framing_starts, inner_ring_starts, inner_ring_scale, fit_camera_height_to_robot, shadow_depth, frustum_check, planner, ring_views, oracle_candidates, coarse_render_factor, refine_candidates, workers, seed, initial_pose. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [modeling]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'modeling'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> ModelingOptions:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> ModelingOptions:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> ModelingOptions:
        ...
    def __deepcopy__(self, memo: typing.Any) -> ModelingOptions:
        ...
    def __eq__(self, arg0: ModelingOptions) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    def __ne__(self, arg0: ModelingOptions) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> ModelingOptions:
        ...
    def to_dict(self) -> dict:
        """
        Every field as a plain Python value (None for automatic choices).
        """
    def to_toml(self) -> str:
        """
        The [section] table of a parameter file (None fields as comments).
        """
    def update(self, values: dict) -> None:
        """
        Sets the given fields (validated; unchanged on error).
        """
    def validate(self) -> None:
        """
        Raises ValueError naming the first bad field.
        """
    @property
    def backend(self) -> str:
        """
        Visibility counter: auto (GL, else the exact CPU ray cast), gl, osmesa, egl or raycast. Default: 'auto'.
        """
    @backend.setter
    def backend(self, arg1: typing.Any) -> None:
        ...
    @property
    def centre_starts(self) -> int:
        """
        Extra NBV starts at the object's centre, yaws evenly spread (objects the camera can enter). Range: in [0, 64]. Default: 0.
        """
    @centre_starts.setter
    def centre_starts(self, arg1: typing.Any) -> None:
        ...
    @property
    def coarse_render_factor(self) -> int:
        """
        Coarse-to-fine counting (opt-in): the NBV search renders this many times smaller in each direction, its refine_candidates best starts are recounted at the full render size (1: off, the search counts at full size). Range: in [1, 16]. Default: 1.
        """
    @coarse_render_factor.setter
    def coarse_render_factor(self, arg1: typing.Any) -> None:
        ...
    @property
    def coverage_target(self) -> float:
        """
        Coverage target: a fraction of the observable surface voxels occupied (of all surface voxels when no observable mask is set); evaluated (views to the target), a stop only with stop_at_coverage_target. Range: in (0, 1]. Default: 0.9.
        """
    @coverage_target.setter
    def coverage_target(self, arg1: typing.Any) -> None:
        ...
    @property
    def fit_camera_height_to_robot(self) -> bool:
        """
        Lower nbv.z_max to the highest camera height at which the robot reaches every pitch of [pitch_min, pitch_max] in free space. Default: True.
        """
    @fit_camera_height_to_robot.setter
    def fit_camera_height_to_robot(self, arg1: typing.Any) -> None:
        ...
    @property
    def forbid_empty_views(self) -> bool:
        """
        A view that revealed fewer than min_expected_gain unknown voxels makes its desired pose a forbidden pose (eq. 12), so the search does not return to it. Default: True.
        """
    @forbid_empty_views.setter
    def forbid_empty_views(self, arg1: typing.Any) -> None:
        ...
    @property
    def framing_starts(self) -> int:
        """
        Extra NBV starts at the ring baselines' candidate views (the ring that frames the object, two aim heights alternating, with their height and pitch), so that NEWUOA refines the best of them (0: none). Range: in [0, 64]. Default: 8.
        """
    @framing_starts.setter
    def framing_starts(self, arg1: typing.Any) -> None:
        ...
    @property
    def frustum_check(self) -> bool:
        """
        Carving gives no free update to voxels partly outside the view's pixel rays. Default: True.
        """
    @frustum_check.setter
    def frustum_check(self, arg1: typing.Any) -> None:
        ...
    @property
    def initial_pose(self) -> humanoid_nbv._core.core.CameraPose | None:
        """
        First camera pose; None: the half-sitting robot on the object's -y side. Unit: m, rad. Default: None.
        """
    @initial_pose.setter
    def initial_pose(self, arg1: typing.Any) -> None:
        ...
    @property
    def inner_ring_scale(self) -> float:
        """
        Half-axes of the inner ring as a fraction of the footprint's half sides. Range: in (0, 1). Default: 0.7.
        """
    @inner_ring_scale.setter
    def inner_ring_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def inner_ring_starts(self) -> int:
        """
        Extra NBV starts on an ellipse inside the object's footprint, looking at its centre (objects the camera can enter: the house preset uses 8). Range: in [0, 64]. Default: 0.
        """
    @inner_ring_starts.setter
    def inner_ring_starts(self, arg1: typing.Any) -> None:
        ...
    @property
    def landmark_min_pixels_fraction(self) -> float:
        """
        pmin_i as a fraction of the pixels the landmark covers when picked. Range: > 0. Default: 0.5.
        """
    @landmark_min_pixels_fraction.setter
    def landmark_min_pixels_fraction(self, arg1: typing.Any) -> None:
        ...
    @property
    def landmarks_per_view(self) -> int:
        """
        Known voxels of each view that become landmarks. Range: ≥ 0. Default: 10.
        """
    @landmarks_per_view.setter
    def landmarks_per_view(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_posture_attempts(self) -> int:
        """
        NBV + posture attempts per view (a failed posture makes its pose forbidden). Range: ≥ 1. Default: 8.
        """
    @max_posture_attempts.setter
    def max_posture_attempts(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_views(self) -> int:
        """
        View budget (views sensed). Range: ≥ 1. Default: 120.
        """
    @max_views.setter
    def max_views(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_expected_gain(self) -> float:
        """
        The robot's own stop (low_gain): the best pose's expected N_uv is below this. Unit: voxels. Range: ≥ 0. Default: 5.0.
        """
    @min_expected_gain.setter
    def min_expected_gain(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_gain_fraction(self) -> float:
        """
        ... or below this fraction of the map's occupied voxels (the next view would grow the model by less). Range: in [0, 1]. Default: 0.005.
        """
    @min_gain_fraction.setter
    def min_gain_fraction(self, arg1: typing.Any) -> None:
        ...
    @property
    def oracle_candidates(self) -> int:
        """
        Candidate views the oracle scores per view. Range: in [1, 1024]. Default: 32.
        """
    @oracle_candidates.setter
    def oracle_candidates(self, arg1: typing.Any) -> None:
        ...
    @property
    def planner(self) -> str:
        """
        Next-view planner: nbv (the paper's NEWUOA search, default), ring, ring2, random or oracle (modeling/view_planner.h). Default: 'nbv'.
        """
    @planner.setter
    def planner(self, arg1: typing.Any) -> None:
        ...
    @property
    def refine_candidates(self) -> int:
        """
        Best starts of a coarse search recounted at the full render size. Range: in [1, 64]. Default: 3.
        """
    @refine_candidates.setter
    def refine_candidates(self, arg1: typing.Any) -> None:
        ...
    @property
    def render_far_plane(self) -> float | None:
        """
        Far clipping distance of the visibility render; None: the stereo camera's max_range (N_uv counts only what the sensor can measure), or for an object too big to frame within 0.6 max_range the distance from the framing ring to its far side when nearer; inf: no limit. Unit: m. Range: > 0 or inf. Default: None.
        """
    @render_far_plane.setter
    def render_far_plane(self, arg1: typing.Any) -> None:
        ...
    @property
    def render_height(self) -> int:
        """
        Visibility render height. Unit: px. Range: in [1, 4096]. Default: 120.
        """
    @render_height.setter
    def render_height(self, arg1: typing.Any) -> None:
        ...
    @property
    def render_width(self) -> int:
        """
        Visibility render width. Unit: px. Range: in [1, 4096]. Default: 160.
        """
    @render_width.setter
    def render_width(self, arg1: typing.Any) -> None:
        ...
    @property
    def resolution(self) -> float:
        """
        Grid voxel size. Unit: m. Range: > 0. Default: 0.1.
        """
    @resolution.setter
    def resolution(self, arg1: typing.Any) -> None:
        ...
    @property
    def ring_radius(self) -> float | None:
        """
        Radius of the ring; None: half the object's larger footprint side plus half the camera's max_range. Unit: m. Range: > 0. Default: None.
        """
    @ring_radius.setter
    def ring_radius(self, arg1: typing.Any) -> None:
        ...
    @property
    def ring_starts(self) -> int:
        """
        Extra NBV starts evenly in azimuth on a circle around the object, at the current camera height, looking at its centre (0: none). Range: in [0, 64]. Default: 8.
        """
    @ring_starts.setter
    def ring_starts(self, arg1: typing.Any) -> None:
        ...
    @property
    def ring_views(self) -> int:
        """
        Views per ring of the ring/ring2 baselines (and the oracle's ring2 poses). Range: in [1, 64]. Default: 8.
        """
    @ring_views.setter
    def ring_views(self, arg1: typing.Any) -> None:
        ...
    @property
    def roi_margin(self) -> float:
        """
        ROI = object bounds grown by this on every side (z from 0). Unit: m. Range: ≥ 0. Default: 0.5.
        """
    @roi_margin.setter
    def roi_margin(self, arg1: typing.Any) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        Session seed: every random draw derives from it (viewSeed). Default: 1.
        """
    @seed.setter
    def seed(self, arg1: typing.Any) -> None:
        ...
    @property
    def shadow_depth(self) -> float:
        """
        Carving leaves the voxels this far behind each measured point alone unless the view hits them (0: off; 1.0 for thin objects; OccupancyGrid::setShadowDepth). Unit: m. Range: ≥ 0. Default: 0.0.
        """
    @shadow_depth.setter
    def shadow_depth(self, arg1: typing.Any) -> None:
        ...
    @property
    def stop_at_coverage_target(self) -> bool:
        """
        Stop once coverage_target is reached (an experiment's stop: it reads the ground truth, which the robot does not have). Default: False.
        """
    @stop_at_coverage_target.setter
    def stop_at_coverage_target(self, arg1: typing.Any) -> None:
        ...
    @property
    def workers(self) -> int:
        """
        Worker processes of each NBV search, one GL context each (0: one per core; 1: none, the search runs in the run's process); same result for any count. Range: in [0, 64]. Default: 0.
        """
    @workers.setter
    def workers(self, arg1: typing.Any) -> None:
        ...
class StopReason:
    """
    Why the modeling loop stopped (modeling/records.h); str() is the run log's text ('' for NONE), parse() its inverse.
    
    Members:
    
      NONE
    
      COVERAGE_TARGET
    
      MAX_VIEWS
    
      LOW_GAIN
    
      POSTURE_FAILED
    """
    COVERAGE_TARGET: typing.ClassVar[StopReason]
    LOW_GAIN: typing.ClassVar[StopReason]
    MAX_VIEWS: typing.ClassVar[StopReason]
    NONE: typing.ClassVar[StopReason]
    POSTURE_FAILED: typing.ClassVar[StopReason]
    __members__: typing.ClassVar[dict[str, StopReason]]
    @staticmethod
    def names() -> list[str]:
        """
        The run log's texts, in order.
        """
    @staticmethod
    def parse(text: str) -> StopReason:
        """
        The value of a run log's text; ValueError for another text.
        """
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: int) -> None:
        ...
    def __int__(self) -> int:
        ...
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: int) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PostureStatus:
    """
    What became of one attempt's posture (modeling/records.h); str() is the run log's text, parse() its inverse.
    
    Members:
    
      REACHED
    
      FAILED
    
      NOT_ATTEMPTED
    """
    FAILED: typing.ClassVar[PostureStatus]
    NOT_ATTEMPTED: typing.ClassVar[PostureStatus]
    REACHED: typing.ClassVar[PostureStatus]
    __members__: typing.ClassVar[dict[str, PostureStatus]]
    @staticmethod
    def names() -> list[str]:
        """
        The run log's texts, in order.
        """
    @staticmethod
    def parse(text: str) -> PostureStatus:
        """
        The value of a run log's text; ValueError for another text.
        """
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: int) -> None:
        ...
    def __int__(self) -> int:
        ...
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: int) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PostureAttempt:
    """
    One NBV search + posture attempt.
    """
    def __init__(self) -> None:
        ...
    @property
    def achieved(self) -> humanoid_nbv._core.core.CameraPose:
        """
        FK camera pose of the posture
        """
    @property
    def desired(self) -> humanoid_nbv._core.core.CameraPose:
        """
        the NBV's best pose
        """
    @property
    def expected_unknown(self) -> float:
        """
        the criterion's count at desired
        """
    @property
    def expected_unknown_voxels(self) -> int:
        """
        N_uv at desired
        """
    @property
    def f_e(self) -> float:
        ...
    @property
    def nbv_evaluations(self) -> int:
        ...
    @property
    def nbv_seconds(self) -> float:
        ...
    @property
    def nbv_stop_reason(self) -> str:
        ...
    @property
    def position_error(self) -> float:
        """
        m
        """
    @property
    def posture_iterations(self) -> int:
        ...
    @property
    def posture_seconds(self) -> float:
        ...
    @property
    def reason(self) -> str:
        """
        posture result or why not attempted
        """
    @property
    def status(self) -> PostureStatus:
        """
        PostureStatus: reached, failed or not attempted
        """
    @property
    def success(self) -> bool:
        """
        posture found (REACHED)
        """
class StageTimes:
    """
    Wall-clock seconds per stage of one view.
    """
    def __init__(self) -> None:
        ...
    @property
    def carve(self) -> float:
        ...
    @property
    def landmarks(self) -> float:
        ...
    @property
    def nbv(self) -> float:
        ...
    @property
    def posture(self) -> float:
        ...
    @property
    def registration(self) -> float:
        """
        drift, landmark measurements, RANSAC, tracks, model quality (0 when off)
        """
    @property
    def sense(self) -> float:
        ...
    @property
    def snapshot(self) -> float:
        """
        snapshot, distance field and counter
        """
    @property
    def total(self) -> float:
        ...
class ViewRecord:
    """
    Everything logged about one view.
    """
    def __init__(self) -> None:
        ...
    @property
    def achieved(self) -> humanoid_nbv._core.core.CameraPose:
        """
        pose sensed from (FK of q)
        """
    @property
    def attempts(self) -> list[PostureAttempt]:
        ...
    @property
    def coverage_all(self) -> float:
        ...
    @property
    def coverage_observable(self) -> float:
        ...
    @property
    def desired(self) -> humanoid_nbv._core.core.CameraPose:
        """
        pose asked for (view 0: initial pose)
        """
    @property
    def free_voxels(self) -> int:
        ...
    @property
    def index(self) -> int:
        ...
    @property
    def landmarks_picked(self) -> int:
        ...
    @property
    def landmarks_total(self) -> int:
        ...
    @property
    def landmarks_visible(self) -> int:
        ...
    @property
    def nbv_evaluations(self) -> int:
        ...
    @property
    def newly_occupied(self) -> int:
        ...
    @property
    def observable_covered(self) -> int:
        ...
    @property
    def occupied_voxels(self) -> int:
        ...
    @property
    def points(self) -> int:
        ...
    @property
    def predicted_unknown(self) -> int:
        """
        N_uv predicted at desired by the NBV that chose this view (-1 for view 0)
        """
    @property
    def predicted_unknown_at_achieved(self) -> int:
        """
        N_uv of that planning snapshot at achieved (-1 for view 0)
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (nq,) robot posture
        """
    @property
    def registration(self) -> humanoid_nbv._core.registration.RegistrationRecord:
        """
        registration.RegistrationRecord (active only with drift or registration)
        """
    @property
    def revealed(self) -> int:
        """
        unknown voxels made known
        """
    @property
    def seconds(self) -> StageTimes:
        ...
    @property
    def stop_reason(self) -> StopReason:
        """
        set on the last view
        """
    @property
    def surface_covered(self) -> int:
        ...
    @property
    def unknown_left(self) -> int:
        ...
class SessionState:
    """
    Where the loop stands between two views.
    """
    finished: bool
    forbidden: list[humanoid_nbv._core.core.CameraPose]
    landmarks: list[humanoid_nbv._core.grid.Landmark]
    next_desired: humanoid_nbv._core.core.CameraPose
    next_pose: humanoid_nbv._core.core.CameraPose
    next_predicted: int
    next_predicted_at_achieved: int
    next_q: numpy.typing.NDArray[numpy.float64]
    next_view: int
    stop_reason: StopReason
    def __init__(self) -> None:
        ...
    @property
    def registration(self) -> humanoid_nbv._core.registration.RegistrationState:
        """
        registration.RegistrationState (odometry error, landmark tracks)
        """
    @registration.setter
    def registration(self, arg1: humanoid_nbv._core.registration.RegistrationState) -> None:
        ...
class ModelingEvent:
    """
    Given to the progress callback.
    """
    @property
    def attempt(self) -> int:
        ...
    @property
    def search(self) -> typing.Any:
        """
        SearchProgress during the NBV search, else None
        """
    @property
    def stage(self) -> str:
        ...
    @property
    def view(self) -> int:
        ...
class ModelingSession:
    """
    The modeling loop of §III-B. step() senses the next view from the achieved camera pose, carves,
    picks landmarks, and plans the view after it (NBV search, posture generator; a failed posture
    makes the desired pose forbidden and the search runs again). Deterministic for a seed.
    """
    @staticmethod
    def default_initial_posture(scene: humanoid_nbv._core.scene.Scene, robot: humanoid_nbv._core.robot.RobotModel, camera: humanoid_nbv._core.sensor.StereoCamera, nbv: humanoid_nbv._core.nbv.NbvParameters) -> numpy.typing.NDArray[numpy.float64]:
        """
        (nq,) half-sitting posture on the object's -y side, facing +y.
        """
    def __init__(self, scene: humanoid_nbv._core.scene.Scene, robot: humanoid_nbv._core.robot.RobotModel, camera: humanoid_nbv._core.sensor.StereoCamera, nbv: humanoid_nbv._core.nbv.NbvParameters, posture: humanoid_nbv._core.posture.PostureOptions, options: ModelingOptions, registration: humanoid_nbv._core.registration.RegistrationOptions = ...) -> None:
        """
        registration: odometry drift and landmark registration (off by default).
        """
    def restore(self, grid: humanoid_nbv._core.grid.OccupancyGrid, state: SessionState) -> None:
        """
        Continue from a checkpoint (grid after the last completed view, its state).
        """
    def restore_from_file(self, grid_path: str, state: SessionState) -> None:
        """
        restore() from a .ot file written by save_grid.
        """
    def save_grid(self, path: str) -> None:
        """
        Writes the grid (.bt or .ot), quietly.
        """
    def set_observable_mask(self, mask: typing.Any) -> None:
        """
        (nx, ny, nz) 0/1 mask, or None for all surface voxels.
        """
    def set_start_executor(self, executor: humanoid_nbv._core.nbv.StartExecutor) -> None:
        """
        Where each NBV search's starts run (nbv.StartExecutor, e.g. humanoid_nbv.pool.PlanningPool; None: this process). Same results either way.
        """
    def snapshot(self) -> humanoid_nbv._core.grid.GridSnapshot:
        ...
    def step(self, callback: typing.Any = None) -> ViewRecord:
        """
        Senses one view and plans the next; callback(ModelingEvent) reports progress.
        """
    def view_parameters(self, current: humanoid_nbv._core.core.CameraPose, view: int) -> humanoid_nbv._core.nbv.NbvParameters:
        """
        NbvParameters of one view (ring starts appended).
        """
    @property
    def backend_fallback(self) -> str:
        """
        Why backend 'auto' fell back from GL to the ray cast, and to what; '' when it did not.
        """
    @property
    def backend_used(self) -> str:
        ...
    @property
    def camera(self) -> humanoid_nbv._core.sensor.StereoCamera:
        ...
    @property
    def finished(self) -> bool:
        ...
    @property
    def grid(self) -> humanoid_nbv._core.grid.OccupancyGrid:
        """
        a copy of the occupancy grid
        """
    @property
    def grid_dims(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (nx, ny, nz)
        """
    @property
    def grid_origin(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        ROI min corner (3,), m
        """
    @property
    def grid_resolution(self) -> float:
        """
        m
        """
    @property
    def ground_truth(self) -> humanoid_nbv._core.grid.SurfaceGroundTruth:
        """
        the session's SurfaceGroundTruth (a live, read-only view)
        """
    @property
    def nbv_parameters(self) -> humanoid_nbv._core.nbv.NbvParameters:
        ...
    @property
    def observable_count(self) -> int:
        ...
    @property
    def observable_mask(self) -> numpy.typing.NDArray[numpy.uint8]:
        ...
    @property
    def options(self) -> ModelingOptions:
        ...
    @property
    def registration_options(self) -> humanoid_nbv._core.registration.RegistrationOptions:
        ...
    @property
    def robot(self) -> humanoid_nbv._core.robot.RobotModel:
        """
        the session's RobotModel (a live, read-only view)
        """
    @property
    def scene(self) -> humanoid_nbv._core.scene.Scene:
        """
        the session's Scene (a live, read-only view)
        """
    @property
    def start_executor(self) -> humanoid_nbv._core.nbv.StartExecutor:
        ...
    @property
    def state(self) -> SessionState:
        """
        a copy of the SessionState
        """
    @property
    def stop_reason(self) -> StopReason:
        ...
def framing_far_plane(scene: humanoid_nbv._core.scene.Scene, camera: humanoid_nbv._core.sensor.StereoCamera, nbv: humanoid_nbv._core.nbv.NbvParameters) -> float:
    """
    The visibility render's default far plane, m (ModelingOptions.render_far_plane None): the camera's max_range, or for an object too big to frame within 0.6 max_range the framing ring's radius plus half the footprint's larger side when nearer (modeling/view_planner.h).
    """
def ring_poses(scene: humanoid_nbv._core.scene.Scene, camera: humanoid_nbv._core.sensor.StereoCamera, nbv: humanoid_nbv._core.nbv.NbvParameters, count: int, azimuth0: float, camera_z: float, aim_z: float) -> list[humanoid_nbv._core.core.CameraPose]:
    """
    The baselines' ring: count poses from azimuth0 (rad) at camera_z (m, clamped to the height range) aimed at aim_z (m) on the object's axis (modeling/view_planner.h).
    """
def view_planner_names() -> list[str]:
    """
    Names of ModelingOptions.planner: nbv (the paper's search) and the baselines.
    """
def view_seed(seed: int, view: int, stage: int) -> int:
    """
    Seed of one draw: SplitMix64 mix of the session seed, the view index and the stage (0 sensor noise, 1 landmarks, 2 NBV random sampling).
    """
