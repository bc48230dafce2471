"""
Next-best-view step: the evaluation function f_e (eq. 1-13), the NEWUOA multi-start search (§II-E), comparison methods and landscapes (Fig. 2-3).
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.grid
import humanoid_nbv._core.render
import humanoid_nbv._core.sensor
import numpy
import numpy.typing
import typing
__all__: list[str] = ['CallbackCounter', 'Criterion', 'EvaluationFunction', 'Landscape', 'LandscapeOptions', 'Method', 'NbvParameters', 'NbvPlanner', 'NbvSearchResult', 'SearchProgress', 'SerialStartExecutor', 'StartExecutor', 'StartOutcome', 'StartResult', 'TermBreakdown', 'combine_starts', 'compute_landscape', 'plan_with_executor', 'poses_agree', 'refine_landscape', 'run_start', 'search_next_best_view', 'starting_poses']
class CallbackCounter(humanoid_nbv._core.render.VisibilityCounter):
    """
    Visibility counter implemented in Python: `fn(pose: CameraPose)` returns
    (unknown_voxels, unknown_pixels, landmark_pixels) with landmark_pixels a sequence of ints
    indexed like the landmarks. Slow (the GIL is taken per pose): for tests and prototypes.
    """
    def __init__(self, fn: typing.Callable) -> None:
        ...
    def count(self, pose: humanoid_nbv._core.core.CameraPose) -> tuple:
        """
        Calls fn(pose) through the C++ interface (checks its result).
        """
class Criterion:
    """
    What 'unknown visible' counts in −λn·N_uv.
    
    Members:
    
      UNKNOWN_VOXELS
    
      UNKNOWN_PIXELS
    
      OCCLUSION_AWARE
    
      UNOBSERVED_VOXEL
    
      REAR_SIDE_VOXEL
    
      REAR_SIDE_ENTROPY
    
      PROXIMITY_COUNT
    
      AVERAGE_ENTROPY
    
      VASQUEZ_GOMEZ
    
      KRIEGEL
    """
    AVERAGE_ENTROPY: typing.ClassVar[Criterion]
    KRIEGEL: typing.ClassVar[Criterion]
    OCCLUSION_AWARE: typing.ClassVar[Criterion]
    PROXIMITY_COUNT: typing.ClassVar[Criterion]
    REAR_SIDE_ENTROPY: typing.ClassVar[Criterion]
    REAR_SIDE_VOXEL: typing.ClassVar[Criterion]
    UNKNOWN_PIXELS: typing.ClassVar[Criterion]
    UNKNOWN_VOXELS: typing.ClassVar[Criterion]
    UNOBSERVED_VOXEL: typing.ClassVar[Criterion]
    VASQUEZ_GOMEZ: typing.ClassVar[Criterion]
    __members__: typing.ClassVar[dict[str, Criterion]]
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
class Method:
    """
    Local method of each search run (or random sampling).
    
    Members:
    
      NEWUOA
    
      BOBYQA
    
      COBYLA
    
      NELDER_MEAD
    
      SBPLX
    
      RANDOM_SAMPLING
    """
    BOBYQA: typing.ClassVar[Method]
    COBYLA: typing.ClassVar[Method]
    NELDER_MEAD: typing.ClassVar[Method]
    NEWUOA: typing.ClassVar[Method]
    RANDOM_SAMPLING: typing.ClassVar[Method]
    SBPLX: typing.ClassVar[Method]
    __members__: typing.ClassVar[dict[str, Method]]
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
class NbvParameters:
    """
    Every parameter of the next-best-view step (paper §II-B to §II-E): the weights and shapes of the terms of f_e (eq. 13) and the search settings.
    
    NbvParameters(**fields): every field by keyword (validated); fields: lambda_z, lambda_x, lambda_y, lambda_d, lambda_l, lambda_f, lambda_n, lambda_p, z_min, z_max, z_scale, roll_min, roll_max, roll_scale, pitch_min, pitch_max, pitch_scale, d_min, beta, phi, eta, nlm_min, delta, criterion, method, bobyqa_bounds, position_scale, angle_scale, initial_radius, final_radius, function_tolerance, max_evaluations_per_run, max_restarts, position_agreement, angle_agreement, start_offsets, random_samples, random_position_radius, seed. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [nbv]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'nbv'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> NbvParameters:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> NbvParameters:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> NbvParameters:
        ...
    def __deepcopy__(self, memo: typing.Any) -> NbvParameters:
        ...
    def __eq__(self, arg0: NbvParameters) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    def __ne__(self, arg0: NbvParameters) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> NbvParameters:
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
    def angle_agreement(self) -> float:
        """
        ... and every wrapped |Δθ| ≤ this. Unit: rad. Range: > 0. Default: 0.025.
        """
    @angle_agreement.setter
    def angle_agreement(self, arg1: typing.Any) -> None:
        ...
    @property
    def angle_scale(self) -> float:
        """
        rad per scaled unit. Unit: rad. Range: > 0. Default: 0.5.
        """
    @angle_scale.setter
    def angle_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def beta(self) -> float:
        """
        β: slope of the normal sigmoid ln_i (eq. 8). Range: ≥ 0. Default: 1e+01.
        """
    @beta.setter
    def beta(self, arg1: typing.Any) -> None:
        ...
    @property
    def bobyqa_bounds(self) -> bool:
        """
        BOBYQA only: bound each run by [z_min, z_max], [roll_min, roll_max], [pitch_min, pitch_max] (start clamped into the box); off: every variable free. Default: False.
        """
    @bobyqa_bounds.setter
    def bobyqa_bounds(self, arg1: typing.Any) -> None:
        ...
    @property
    def criterion(self) -> str:
        """
        What the unknown term of f_e counts: distinct unknown voxels N_uv (this paper), pixels showing an unknown voxel (the earlier surface criterion), or an information-gain metric (docs/information_gain.md; needs its counter). Default: 'unknown_voxels'.
        """
    @criterion.setter
    def criterion(self, arg1: typing.Any) -> None:
        ...
    @property
    def d_min(self) -> float:
        """
        d_min: closest a non-free voxel may be, for stereo matching (eq. 2). Unit: m. Range: ≥ 0. Default: 0.7.
        """
    @d_min.setter
    def d_min(self, arg1: typing.Any) -> None:
        ...
    @property
    def delta(self) -> float:
        """
        δ: sensitivity of K_f = exp(−δ·D_fp) (eq. 12). Unit: 1/(m + rad). Range: ≥ 0. Default: 2.0.
        """
    @delta.setter
    def delta(self, arg1: typing.Any) -> None:
        ...
    @property
    def eta(self) -> float:
        """
        η: reward per landmark beyond Nlm_min (eq. 10), in units of λl. Range: ≥ 0. Default: 0.001.
        """
    @eta.setter
    def eta(self, arg1: typing.Any) -> None:
        ...
    @property
    def final_radius(self) -> float:
        """
        Final radius (NLopt xtol_abs); smaller radii spend evaluations on N_uv's plateaus. Unit: scaled units. Range: > 0. Default: 0.05.
        """
    @final_radius.setter
    def final_radius(self, arg1: typing.Any) -> None:
        ...
    @property
    def function_tolerance(self) -> float:
        """
        NLopt ftol_abs on f_e (0 disables). Range: ≥ 0. Default: 1e-06.
        """
    @function_tolerance.setter
    def function_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def initial_radius(self) -> float:
        """
        Initial trust radius / simplex step. Unit: scaled units. Range: > 0. Default: 1.0.
        """
    @initial_radius.setter
    def initial_radius(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_d(self) -> float:
        """
        λd: weight of K_d (minimum distance, eq. 2). Range: ≥ 0. Default: 1e+03.
        """
    @lambda_d.setter
    def lambda_d(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_f(self) -> float:
        """
        λf: weight of K_f (forbidden poses, eq. 12). Range: ≥ 0. Default: 1e+03.
        """
    @lambda_f.setter
    def lambda_f(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_l(self) -> float:
        """
        λl: weight of K_l (landmarks, eq. 10-11). Range: ≥ 0. Default: 1e+02.
        """
    @lambda_l.setter
    def lambda_l(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_n(self) -> float:
        """
        λn: weight of N_uv (or of the unknown pixels). Range: ≥ 0. Default: 1.0.
        """
    @lambda_n.setter
    def lambda_n(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_p(self) -> float:
        """
        λp: smoothing, not in the paper (0 = eq. 13): f_e also subtracts λp × the unknown pixel count in the voxel criterion. Default: 0.0.
        """
    @lambda_p.setter
    def lambda_p(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_x(self) -> float:
        """
        λx: weight of K_Θx (roll range, eq. 3). Range: ≥ 0. Default: 1e+03.
        """
    @lambda_x.setter
    def lambda_x(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_y(self) -> float:
        """
        λy: weight of K_Θy (pitch range, eq. 4). Range: ≥ 0. Default: 1e+03.
        """
    @lambda_y.setter
    def lambda_y(self, arg1: typing.Any) -> None:
        ...
    @property
    def lambda_z(self) -> float:
        """
        λz: weight of K_Cz (height range, eq. 1). Range: ≥ 0. Default: 1e+03.
        """
    @lambda_z.setter
    def lambda_z(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_evaluations_per_run(self) -> int:
        """
        NLopt maxeval of one local run. Range: ≥ 1. Default: 150.
        """
    @max_evaluations_per_run.setter
    def max_evaluations_per_run(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_restarts(self) -> int:
        """
        Runs per start after the first, restarting from the last optimum. Range: ≥ 0. Default: 1.
        """
    @max_restarts.setter
    def max_restarts(self, arg1: typing.Any) -> None:
        ...
    @property
    def method(self) -> str:
        """
        Local method of each search run (§II-E: NEWUOA), or seeded random sampling. Default: 'newuoa'.
        """
    @method.setter
    def method(self, arg1: typing.Any) -> None:
        ...
    @property
    def nlm_min(self) -> float:
        """
        Nlm_min: landmarks to keep visible (eq. 9, 11). Range: > 0. Default: 3.0.
        """
    @nlm_min.setter
    def nlm_min(self, arg1: typing.Any) -> None:
        ...
    @property
    def phi(self) -> float:
        """
        φ: ln_i = ½ where C_view·N_i = −φ (eq. 8). Default: 0.3.
        """
    @phi.setter
    def phi(self, arg1: typing.Any) -> None:
        ...
    @property
    def pitch_max(self) -> float:
        """
        Θ_cymax (eq. 4). Unit: rad. Default: 0.8.
        """
    @pitch_max.setter
    def pitch_max(self, arg1: typing.Any) -> None:
        ...
    @property
    def pitch_min(self) -> float:
        """
        Θ_cymin (eq. 4; positive pitch looks down). Unit: rad. Default: -0.4.
        """
    @pitch_min.setter
    def pitch_min(self, arg1: typing.Any) -> None:
        ...
    @property
    def pitch_scale(self) -> float:
        """
        s_y: normalising scale of K_Θy. Unit: rad. Range: > 0. Default: 0.1.
        """
    @pitch_scale.setter
    def pitch_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def position_agreement(self) -> float:
        """
        Two successive runs agree: every |Δx,y,z| ≤ this. Unit: m. Range: > 0. Default: 0.05.
        """
    @position_agreement.setter
    def position_agreement(self, arg1: typing.Any) -> None:
        ...
    @property
    def position_scale(self) -> float:
        """
        m per scaled unit. Unit: m. Range: > 0. Default: 1.0.
        """
    @position_scale.setter
    def position_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def random_position_radius(self) -> float:
        """
        Random sampling: x, y uniform within ± this of the current position. Unit: m. Range: ≥ 0. Default: 3.0.
        """
    @random_position_radius.setter
    def random_position_radius(self, arg1: typing.Any) -> None:
        ...
    @property
    def random_samples(self) -> int:
        """
        Evaluation budget of random sampling. Range: ≥ 1. Default: 2000.
        """
    @random_samples.setter
    def random_samples(self, arg1: typing.Any) -> None:
        ...
    @property
    def roll_max(self) -> float:
        """
        Θ_cxmax (eq. 3). Unit: rad. Default: 0.1.
        """
    @roll_max.setter
    def roll_max(self, arg1: typing.Any) -> None:
        ...
    @property
    def roll_min(self) -> float:
        """
        Θ_cxmin (eq. 3). Unit: rad. Default: -0.1.
        """
    @roll_min.setter
    def roll_min(self, arg1: typing.Any) -> None:
        ...
    @property
    def roll_scale(self) -> float:
        """
        s_x: normalising scale of K_Θx. Unit: rad. Range: > 0. Default: 0.1.
        """
    @roll_scale.setter
    def roll_scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        Random sampling seed (any 64-bit value). Default: 1.
        """
    @seed.setter
    def seed(self, arg1: typing.Any) -> None:
        ...
    @property
    def start_offsets(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Starting poses: offsets (dx, dy, dz, dθx, dθy, dθz) added to the current camera pose, the position offset in the current camera's yaw frame (dx along the horizontal view direction, dy to its left, dz up); at least one. Unit: m, rad. Default: [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0, 0.0, 0.0], [-2.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.57], [0.0, 0.0, 0.0, 0.0, 0.0, -1.57]].
        """
    @start_offsets.setter
    def start_offsets(self, arg1: typing.Any) -> None:
        ...
    @property
    def z_max(self) -> float:
        """
        C_zmax: highest camera height (eq. 1). Unit: m. Default: 1.6.
        """
    @z_max.setter
    def z_max(self, arg1: typing.Any) -> None:
        ...
    @property
    def z_min(self) -> float:
        """
        C_zmin: lowest camera height (eq. 1). Unit: m. Default: 1.0.
        """
    @z_min.setter
    def z_min(self, arg1: typing.Any) -> None:
        ...
    @property
    def z_scale(self) -> float:
        """
        s_z: K_Cz = (violation / s_z)². Unit: m. Range: > 0. Default: 0.1.
        """
    @z_scale.setter
    def z_scale(self, arg1: typing.Any) -> None:
        ...
class TermBreakdown:
    """
    Every term of f_e (eq. 13) at one pose: raw K and weighted λ·K.
    """
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        Every scalar term by name.
        """
    @property
    def distance(self) -> float:
        """
        d to the nearest non-free voxel, m.
        """
    @property
    def f_e(self) -> float:
        """
        f_e as computed (may be inf far off).
        """
    @property
    def finite(self) -> bool:
        ...
    @property
    def k_cz(self) -> float:
        """
        K_Cz (eq. 1).
        """
    @property
    def k_d(self) -> float:
        """
        K_d (eq. 2).
        """
    @property
    def k_f(self) -> float:
        """
        K_f (eq. 12).
        """
    @property
    def k_l(self) -> float:
        """
        K_l (eq. 10-11).
        """
    @property
    def k_theta_x(self) -> float:
        """
        K_Θx (eq. 3).
        """
    @property
    def k_theta_y(self) -> float:
        """
        K_Θy (eq. 4).
        """
    @property
    def landmark_pixels(self) -> list[int]:
        """
        pv_i per landmark.
        """
    @property
    def landmark_sum(self) -> float:
        """
        Σ ls_i·ln_i (eq. 9).
        """
    @property
    def landmark_visibility(self) -> float:
        """
        lv (eq. 9).
        """
    @property
    def pose(self) -> humanoid_nbv._core.core.CameraPose:
        ...
    @property
    def unknown(self) -> float:
        """
        The count the criterion uses.
        """
    @property
    def unknown_pixels(self) -> int:
        """
        Pixels of unknown voxels.
        """
    @property
    def unknown_voxels(self) -> int:
        """
        N_uv.
        """
    @property
    def weighted_cz(self) -> float:
        """
        λz·K_Cz.
        """
    @property
    def weighted_d(self) -> float:
        """
        λd·K_d.
        """
    @property
    def weighted_f(self) -> float:
        """
        λf·K_f.
        """
    @property
    def weighted_l(self) -> float:
        """
        λl·K_l.
        """
    @property
    def weighted_pixels(self) -> float:
        """
        −λp·unknown_pixels (smoothing, voxel mode only).
        """
    @property
    def weighted_theta_x(self) -> float:
        """
        λx·K_Θx.
        """
    @property
    def weighted_theta_y(self) -> float:
        """
        λy·K_Θy.
        """
    @property
    def weighted_unknown(self) -> float:
        """
        −λn·unknown.
        """
class EvaluationFunction:
    """
    f_e of eq. 13 over one planning snapshot: one counter call per pose gives N_uv and every pv_i.
    The counter and the distance field are kept alive by this object. The value given to optimisers
    (and by __call__) is finite: NaN/inf or anything above MAX_VALUE becomes MAX_VALUE.
    """
    MAX_VALUE: typing.ClassVar[float] = 1000000000000000.0
    def __call__(self, pose: humanoid_nbv._core.core.CameraPose) -> float:
        """
        Guarded f_e at `pose`.
        """
    def __init__(self, counter: humanoid_nbv._core.render.VisibilityCounter, distance_field: humanoid_nbv._core.grid.DistanceField, landmarks: typing.Any = None, forbidden: typing.Any = None, parameters: NbvParameters = ...) -> None:
        """
        landmarks: sequence of objects with position (3,), normal (3,), min_pixels; forbidden: sequence of CameraPose or (6,) vectors.
        """
    def add_forbidden(self, pose: humanoid_nbv._core.core.CameraPose) -> None:
        ...
    def evaluate(self, pose: humanoid_nbv._core.core.CameraPose) -> TermBreakdown:
        """
        Every term at `pose`.
        """
    def evaluate_many(self, poses: numpy.typing.ArrayLike) -> dict:
        """
        Every term for poses (K, 6): dict of (K,) float64 arrays.
        """
    def reset_counters(self) -> None:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def forbidden(self) -> list[humanoid_nbv._core.core.CameraPose]:
        """
        Forbidden poses of eq. 12 (list of CameraPose).
        """
    @forbidden.setter
    def forbidden(self, arg1: typing.Any) -> None:
        ...
    @property
    def landmark_count(self) -> int:
        ...
    @property
    def non_finite_evaluations(self) -> int:
        ...
    @property
    def parameters(self) -> NbvParameters:
        """
        Term and search parameters (copy).
        """
    @parameters.setter
    def parameters(self, arg1: NbvParameters) -> None:
        ...
class StartResult:
    """
    One start of the multi-start search.
    """
    def __getstate__(self) -> tuple:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def best(self) -> humanoid_nbv._core.core.CameraPose:
        """
        Best pose exactly as found (angles not wrapped): f_e there is `value`, and it is the pose the C++ restart loop restarted from, so restarting from it (one zero start offset, max_restarts = 0) continues that loop exactly.
        """
    @property
    def best_wrapped(self) -> humanoid_nbv._core.core.CameraPose:
        """
        `best` with angles wrapped to [-π, π) (a few ULPs from `best`: f_e there may differ from `value` on a step-like f_e).
        """
    @property
    def converged(self) -> bool:
        """
        Two successive runs agreed.
        """
    @property
    def evaluations(self) -> int:
        ...
    @property
    def runs(self) -> int:
        """
        1 + restarts.
        """
    @property
    def seconds(self) -> float:
        ...
    @property
    def start(self) -> humanoid_nbv._core.core.CameraPose:
        ...
    @property
    def stop_reason(self) -> str:
        """
        NLopt result of the last run.
        """
    @property
    def value(self) -> float:
        """
        Guarded f_e at best (not best_wrapped).
        """
class SearchProgress:
    """
    Given to the progress callback.
    """
    @property
    def best(self) -> humanoid_nbv._core.core.CameraPose:
        ...
    @property
    def best_value(self) -> float:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def run(self) -> int:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def start(self) -> int:
        ...
    @property
    def starts(self) -> int:
        ...
class NbvSearchResult:
    """
    Result of search_next_best_view.
    """
    def __repr__(self) -> str:
        ...
    @property
    def best(self) -> humanoid_nbv._core.core.CameraPose:
        """
        The next best view (angles wrapped).
        """
    @property
    def breakdown(self) -> TermBreakdown:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def history(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (E,) best guarded f_e after each optimiser evaluation.
        """
    @property
    def non_finite_evaluations(self) -> int:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def starts(self) -> list[StartResult]:
        ...
    @property
    def stop_reason(self) -> str:
        ...
class LandscapeOptions:
    """
    Orientation search of a landscape (Fig. 2-3): where each position's first start looks, and how many yaw starts per position.
    
    LandscapeOptions(**fields): every field by keyword (validated); fields: look_at, yaw_starts. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [landscape]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'landscape'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> LandscapeOptions:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> LandscapeOptions:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> LandscapeOptions:
        ...
    def __deepcopy__(self, memo: typing.Any) -> LandscapeOptions:
        ...
    def __eq__(self, arg0: LandscapeOptions) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    def __ne__(self, arg0: LandscapeOptions) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> LandscapeOptions:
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
    def look_at(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Each position's first start looks at this world point: yaw towards it, pitch towards it clipped to [pitch_min, pitch_max], roll 0. Unit: m. Default: [0.0, 0.0, 0.0].
        """
    @look_at.setter
    def look_at(self, arg1: typing.Any) -> None:
        ...
    @property
    def yaw_starts(self) -> int:
        """
        Starts per position, spread evenly in yaw from the look-at yaw. Range: ≥ 1. Default: 1.
        """
    @yaw_starts.setter
    def yaw_starts(self, arg1: typing.Any) -> None:
        ...
class Landscape:
    """
    f_e and its terms over xs × ys at one height, with the best orientation at each position.
    Every array has shape (ny, nx) (row iy, column ix); positions not computed hold NaN.
    """
    def __getstate__(self) -> tuple:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def merge(self, part: Landscape) -> None:
        """
        Copy the computed range of `part` (same axes) into this one.
        """
    @property
    def begin(self) -> int:
        ...
    @property
    def distance(self) -> numpy.ndarray:
        ...
    @property
    def end(self) -> int:
        ...
    @property
    def evaluations(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    @property
    def f_e(self) -> numpy.ndarray:
        ...
    @property
    def height(self) -> float:
        ...
    @property
    def k_cz(self) -> numpy.ndarray:
        ...
    @property
    def k_d(self) -> numpy.ndarray:
        ...
    @property
    def k_f(self) -> numpy.ndarray:
        ...
    @property
    def k_l(self) -> numpy.ndarray:
        ...
    @property
    def k_theta_x(self) -> numpy.ndarray:
        ...
    @property
    def k_theta_y(self) -> numpy.ndarray:
        ...
    @property
    def landmark_visibility(self) -> numpy.ndarray:
        ...
    @property
    def pitch(self) -> numpy.ndarray:
        ...
    @property
    def roll(self) -> numpy.ndarray:
        ...
    @property
    def seconds(self) -> float:
        ...
    @property
    def total_evaluations(self) -> int:
        ...
    @property
    def unknown_pixels(self) -> numpy.ndarray:
        ...
    @property
    def unknown_voxels(self) -> numpy.ndarray:
        ...
    @property
    def weighted_d(self) -> numpy.ndarray:
        ...
    @property
    def weighted_f(self) -> numpy.ndarray:
        ...
    @property
    def weighted_l(self) -> numpy.ndarray:
        ...
    @property
    def xs(self) -> list[float]:
        ...
    @property
    def yaw(self) -> numpy.ndarray:
        ...
    @property
    def ys(self) -> list[float]:
        ...
class NbvPlanner:
    """
    The NBV planning problem of one view (nbv/planner.h): the grid snapshot, its distance field
    (K_d), the visibility counter of `backend` bound to the snapshot and the landmarks, the
    landmarks, the forbidden poses (eq. 12), the world starts (x, y, yaw[, z, pitch]) added to the local start
    pattern, and the multi-start NEWUOA search of f_e (eq. 13). plan(current) -> NbvSearchResult;
    add_forbidden(pose) after a posture failure. Picklable: the state is the snapshot (its states
    and, when it has them, its occupancy probabilities, which the gain criteria read), landmarks,
    parameters, backend, intrinsics, render options, forbidden poses and starts; the counter is
    rebuilt on unpickling (GL contexts do not cross processes). Not thread-safe: one planner per
    thread (per process for GL backends).
    """
    @staticmethod
    def from_view(grid: humanoid_nbv._core.grid.OccupancyGrid, cloud: humanoid_nbv._core.sensor.PointCloud, pose: humanoid_nbv._core.core.CameraPose, *, intrinsics: humanoid_nbv._core.core.CameraIntrinsics, landmarks: int = 10, seed: int = 0, min_pixels_fraction: float = 0.5, parameters: NbvParameters = ..., backend: str = 'auto', render: humanoid_nbv._core.render.RenderOptions = ..., forbidden: typing.Any = None, starts: typing.Any = None) -> NbvPlanner:
        """
        After grid.carve(cloud): picks `landmarks` landmarks of the view (cloud taken at pose) in the render's pixels (grid.pick_landmarks with render_intrinsics), then plans on grid.snapshot() with every landmark of the grid.
        """
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, snapshot: humanoid_nbv._core.grid.GridSnapshot, *, intrinsics: humanoid_nbv._core.core.CameraIntrinsics, landmarks: typing.Any = None, parameters: NbvParameters = ..., backend: str = 'auto', render: humanoid_nbv._core.render.RenderOptions = ..., forbidden: typing.Any = None, starts: typing.Any = None) -> None:
        """
        snapshot: GridSnapshot; intrinsics: the SENSOR's CameraIntrinsics (rescaled by `render` for the counter); landmarks picked in render_intrinsics' pixels; backend: render.visibility_backend_names() or 'auto' (GL, else raycast); forbidden: CameraPose or (6,) each; starts: (x, y, yaw) or (x, y, yaw, z, pitch) world starts, m and rad (no z: the current height, pitch 0).
        """
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def add_forbidden(self, pose: humanoid_nbv._core.core.CameraPose) -> None:
        """
        A pose the posture generator could not reach: later plans avoid it (eq. 12).
        """
    def evaluate(self, pose: humanoid_nbv._core.core.CameraPose) -> TermBreakdown:
        """
        Every term of f_e at pose.
        """
    def parameters_at(self, current: humanoid_nbv._core.core.CameraPose) -> NbvParameters:
        """
        The search's parameters from `current`: parameters with the starts' offsets.
        """
    def plan(self, current: humanoid_nbv._core.core.CameraPose, *, progress: typing.Any = None) -> NbvSearchResult:
        """
        The multi-start search of f_e from `current` (local pattern + world starts). Releases the GIL.
        """
    @property
    def backend(self) -> str:
        ...
    @property
    def backend_used(self) -> str:
        ...
    @property
    def counter(self) -> humanoid_nbv._core.render.VisibilityCounter:
        """
        The planner's own visibility counter (a live view).
        """
    @property
    def distance_field(self) -> humanoid_nbv._core.grid.DistanceField:
        ...
    @property
    def evaluation_function(self) -> EvaluationFunction:
        """
        The planner's own f_e (a live view: what it counts, the planner counted).
        """
    @property
    def forbidden(self) -> list[humanoid_nbv._core.core.CameraPose]:
        ...
    @property
    def intrinsics(self) -> humanoid_nbv._core.core.CameraIntrinsics:
        ...
    @property
    def landmarks(self) -> list[humanoid_nbv._core.grid.Landmark]:
        ...
    @property
    def parameters(self) -> NbvParameters:
        ...
    @property
    def render(self) -> humanoid_nbv._core.render.RenderOptions:
        ...
    @property
    def render_intrinsics(self) -> humanoid_nbv._core.core.CameraIntrinsics:
        ...
    @property
    def snapshot(self) -> humanoid_nbv._core.grid.GridSnapshot:
        """
        The planning snapshot (a copy).
        """
    @property
    def starts(self) -> list[tuple]:
        ...
class StartOutcome:
    """
    What one start contributes to a search (nbv/parallel_starts.h): its StartResult, its best-so-far f_e after each evaluation (from +inf) and its non-finite evaluations. Picklable (worker processes send it).
    """
    def __getstate__(self) -> tuple:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def history(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (E,) best guarded f_e after each of the start's evaluations.
        """
    @property
    def non_finite_evaluations(self) -> int:
        ...
    @property
    def result(self) -> StartResult:
        ...
class StartExecutor:
    """
    Runs the starts of one NBV search (nbv/parallel_starts.h). Subclass it in Python and override
    run_starts(planner, parameters, starts, done) -> list of StartOutcome (one per start, in start
    order: run_start(planner', parameters, start) on a planner' equal to `planner`); call
    done(index, outcome) as each start finishes (done may be None). Raise on any error: the
    search raises it. humanoid_nbv.pool.PlanningPool is the worker-process implementation.
    """
    def __init__(self) -> None:
        ...
    def run_starts(self, planner: NbvPlanner, parameters: NbvParameters, starts: list[humanoid_nbv._core.core.CameraPose], done: typing.Callable[[int, StartOutcome], None]) -> list[StartOutcome]:
        ...
class SerialStartExecutor(StartExecutor):
    """
    Every start in this process, in order (the reference executor).
    """
    def __init__(self) -> None:
        ...
def combine_starts(f: EvaluationFunction, parameters: NbvParameters, outcomes: list[StartOutcome], seconds: float = 0.0) -> NbvSearchResult:
    """
    The search's NbvSearchResult from its starts' outcomes in start order (first start of the lowest value wins; its breakdown is one evaluation of f).
    """
def compute_landscape(f: EvaluationFunction, xs: list[float], ys: list[float], height: float, parameters: typing.Any = None, options: LandscapeOptions = ..., begin: int = 0, end: int = -1) -> Landscape:
    """
    Landscape over xs (nx,) × ys (ny,) at `height` (m), for flattened positions [begin, end) (iy·nx + ix; end = -1: all): best orientation by NEWUOA over (θx, θy, θz) at each; f is evaluated with `parameters` (default f.parameters) during the call. Split a landscape across processes with begin/end and Landscape.merge (compute_landscape_parallel does it). Releases the GIL.
    """
def plan_with_executor(planner: NbvPlanner, executor: StartExecutor, current: humanoid_nbv._core.core.CameraPose, *, progress: typing.Any = None) -> NbvSearchResult:
    """
    planner.plan(current) with the starts run by `executor`: the same result for every executor; progress(SearchProgress) after each finished start. Releases the GIL.
    """
def poses_agree(a: humanoid_nbv._core.core.CameraPose, b: humanoid_nbv._core.core.CameraPose, parameters: NbvParameters) -> bool:
    """
    Whether two poses agree within the search's tolerances (position_agreement per axis, m; angle_agreement per wrapped angle, rad): the restart loop's stopping test.
    """
def refine_landscape(f: EvaluationFunction, landscape: Landscape, seeds: Landscape, parameters: typing.Any = None, begin: int = 0, end: int = -1) -> Landscape:
    """
    One more start per position [begin, end) of `landscape`: the orientation `seeds` (same axes) holds there, with the same restart loop; a position keeps the lower f_e, so afterwards f_e <= f(seed pose) exactly at every refined position. `f` must be the function `landscape` was computed with. Returns the refined range as a Landscape part (merge it). Fig. 3's pair refined both ways is monotone: before <= after everywhere. Releases the GIL.
    """
def run_start(planner: NbvPlanner, parameters: NbvParameters, start: humanoid_nbv._core.core.CameraPose) -> StartOutcome:
    """
    One start of a search: the restart loop from `start` on the planner's evaluation function, with `parameters` (planner.parameters_at(current)) installed for the call; depends on nothing else. Releases the GIL.
    """
def search_next_best_view(f: EvaluationFunction, current: humanoid_nbv._core.core.CameraPose, parameters: typing.Any = None, progress: typing.Any = None) -> NbvSearchResult:
    """
    Minimise f_e from the pattern of starts around `current` (§II-E). `parameters` (default: f.parameters) is the whole parameter set of the step: f is evaluated with it during the call (its own are restored after) and it gives the search settings. progress(SearchProgress) is called after every local run. Releases the GIL.
    """
def starting_poses(current: humanoid_nbv._core.core.CameraPose, parameters: NbvParameters) -> list[humanoid_nbv._core.core.CameraPose]:
    """
    The multi-start pattern's poses around `current`.
    """
