"""
Whole-body posture generator (Ipopt): the head camera reaches a desired
CameraPose with both soles flat on the ground, the centre of mass inside the support polygon,
joint limits, no self-collision and no collision with obstacles or the grid's non-free voxels.
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.grid
import humanoid_nbv._core.robot
import numpy
import numpy.typing
import typing
__all__: list[str] = ['PostureGenerator', 'PostureOptions', 'PostureProblem', 'PostureResult']
class PostureOptions:
    """
    Settings of the whole-body posture generator (Ipopt): tolerances, stance limits, margins and solver budget.
    
    PostureOptions(**fields): every field by keyword (validated); fields: position_tolerance, orientation_tolerance, support_margin, min_foot_separation, max_foot_separation, max_foot_stride, max_foot_yaw, self_collision_margin, environment_margin, max_base_tilt, tilt_weight, max_iterations, time_limit, solver_tolerance, hessian, constraint_tolerance, active_set_distance, max_active_set_passes, active_pairs_per_link_pair. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [posture]).
    """
    class Hessian:
        """
        Ipopt's Hessian of the Lagrangian.
        
        Members:
        
          LIMITED_MEMORY
        
          OBJECTIVE
        """
        LIMITED_MEMORY: typing.ClassVar[PostureOptions.Hessian]
        OBJECTIVE: typing.ClassVar[PostureOptions.Hessian]
        __members__: typing.ClassVar[dict[str, PostureOptions.Hessian]]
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
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'posture'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> PostureOptions:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> PostureOptions:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> PostureOptions:
        ...
    def __deepcopy__(self, memo: typing.Any) -> PostureOptions:
        ...
    def __eq__(self, arg0: PostureOptions) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    def __ne__(self, arg0: PostureOptions) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> PostureOptions:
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
    def active_pairs_per_link_pair(self) -> int:
        """
        At most this many capsule pairs (the closest) of one pair of links in the active set; 0: no limit. Range: ≥ 0. Default: 1.
        """
    @active_pairs_per_link_pair.setter
    def active_pairs_per_link_pair(self, arg1: typing.Any) -> None:
        ...
    @property
    def active_set_distance(self) -> float:
        """
        Collision rows enter the problem only for items closer than this. Unit: m. Range: > 0. Default: 0.1.
        """
    @active_set_distance.setter
    def active_set_distance(self, arg1: typing.Any) -> None:
        ...
    @property
    def constraint_tolerance(self) -> float:
        """
        Ipopt constr_viol_tol. Unit: m, rad. Range: > 0. Default: 1e-06.
        """
    @constraint_tolerance.setter
    def constraint_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def environment_margin(self) -> float:
        """
        Clearance to obstacles and non-free voxels. Unit: m. Range: ≥ 0. Default: 0.02.
        """
    @environment_margin.setter
    def environment_margin(self, arg1: typing.Any) -> None:
        ...
    @property
    def hessian(self) -> str:
        """
        Ipopt's Hessian of the Lagrangian: limited-memory BFGS, or the objective's own diagonal Hessian given as exact (fewer linear solves, 4-5 % failures on the 200-target benchmark). Default: 'limited_memory'.
        """
    @hessian.setter
    def hessian(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_active_set_passes(self) -> int:
        """
        Passes of the active-set loop. Range: ≥ 1. Default: 4.
        """
    @max_active_set_passes.setter
    def max_active_set_passes(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_base_tilt(self) -> float:
        """
        Bound on the base roll and pitch. Unit: rad. Range: in (0, 1.5707963267948966). Default: 1.0.
        """
    @max_base_tilt.setter
    def max_base_tilt(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_foot_separation(self) -> float:
        """
        Lateral distance between the sole centres, upper bound. Unit: m. Range: > 0. Default: 0.4.
        """
    @max_foot_separation.setter
    def max_foot_separation(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_foot_stride(self) -> float:
        """
        Fore-aft offset of the right sole, bound. Unit: m. Range: ≥ 0. Default: 0.3.
        """
    @max_foot_stride.setter
    def max_foot_stride(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_foot_yaw(self) -> float:
        """
        Relative yaw of the soles, bound. Unit: rad. Range: in [0, 3.141592653589793]. Default: 0.5235987755982988.
        """
    @max_foot_yaw.setter
    def max_foot_yaw(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Ipopt max_iter. Range: ≥ 1. Default: 300.
        """
    @max_iterations.setter
    def max_iterations(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_foot_separation(self) -> float:
        """
        Lateral distance between the sole centres, lower bound. Unit: m. Range: ≥ 0. Default: 0.16.
        """
    @min_foot_separation.setter
    def min_foot_separation(self, arg1: typing.Any) -> None:
        ...
    @property
    def orientation_tolerance(self) -> float:
        """
        Camera orientation success threshold. Unit: rad. Range: > 0. Default: 0.0017453292519943296.
        """
    @orientation_tolerance.setter
    def orientation_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def position_tolerance(self) -> float:
        """
        Camera position success threshold. Unit: m. Range: > 0. Default: 0.001.
        """
    @position_tolerance.setter
    def position_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def self_collision_margin(self) -> float:
        """
        Clearance between the robot's own capsules. Unit: m. Range: ≥ 0. Default: 0.01.
        """
    @self_collision_margin.setter
    def self_collision_margin(self, arg1: typing.Any) -> None:
        ...
    @property
    def solver_tolerance(self) -> float:
        """
        Ipopt tol (optimality, scaled). Range: > 0. Default: 0.01.
        """
    @solver_tolerance.setter
    def solver_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def support_margin(self) -> float:
        """
        CoM inside the support polygon by this. Unit: m. Range: ≥ 0. Default: 0.02.
        """
    @support_margin.setter
    def support_margin(self, arg1: typing.Any) -> None:
        ...
    @property
    def tilt_weight(self) -> float:
        """
        Objective weight of the base roll and pitch. Range: ≥ 0. Default: 1.0.
        """
    @tilt_weight.setter
    def tilt_weight(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_limit(self) -> float:
        """
        Ipopt max_cpu_time and a wall clock; keep it well above a typical solve so that a run does not depend on the machine's speed (max_iterations bounds the solve). Unit: s. Range: > 0. Default: 1e+01.
        """
    @time_limit.setter
    def time_limit(self, arg1: typing.Any) -> None:
        ...
class PostureResult:
    """
    Outcome of one solve (failure is a result).
    """
    def __bool__(self) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def achieved_camera(self) -> humanoid_nbv._core.core.CameraPose:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def objective(self) -> float:
        ...
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (nq,) final configuration
        """
    @property
    def reason(self) -> str:
        """
        'converged', 'out of reach', 'camera inside an obstacle', 'infeasible', 'iteration limit', 'time limit', ...
        """
    @property
    def residuals(self) -> dict[str, float]:
        """
        worst violation per constraint block (m or rad, 0 = satisfied)
        """
    @property
    def seconds(self) -> float:
        """
        wall-clock
        """
    @property
    def success(self) -> bool:
        """
        q satisfies every constraint within tolerance (checked independently)
        """
class PostureProblem:
    """
    The NLP for one target: x = (q (nq,), λ (8,) support weights); constraint blocks (name, start,
    size) documented in posture_problem.h. For inspection and derivative tests.
    """
    def constraint_jacobian(self, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        ∂g/∂x (m, n), dense
        """
    def constraints(self, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        g(x) (m,)
        """
    def objective(self, x: numpy.typing.ArrayLike) -> float:
        ...
    def objective_gradient(self, x: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def point_from_configuration(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def start_point(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Half-sitting moved to the target position and yaw, λ uniform (n,).
        """
    @property
    def blocks(self) -> list[tuple[str, int, int]]:
        """
        [(name, first row, rows)]
        """
    @property
    def constraint_lower(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def constraint_upper(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def num_constraints(self) -> int:
        ...
    @property
    def num_variables(self) -> int:
        ...
    @property
    def row_support(self) -> list[list[int]]:
        """
        columns that may be nonzero, per row
        """
    @property
    def variable_lower(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def variable_upper(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class PostureGenerator:
    """
    Whole-body posture generator for a RobotModel (copied). solve(target) starts from the
    half-sitting posture moved to the target position and yaw (paper §II-F).
    """
    options: PostureOptions
    def __init__(self, model: humanoid_nbv._core.robot.RobotModel, options: PostureOptions = ...) -> None:
        ...
    def feasible(self, residuals: dict[str, float]) -> bool:
        ...
    def presolve(self, target: humanoid_nbv._core.core.CameraPose, q0: numpy.typing.ArrayLike, max_steps: int = 40) -> numpy.typing.NDArray[numpy.float64]:
        """
        The damped least-squares refinement of a start q0 (nq,) used before Ipopt.
        """
    def problem(self, target: humanoid_nbv._core.core.CameraPose) -> PostureProblem:
        """
        The NLP for a target with every constraint row (no active set).
        """
    def reachable_camera_height(self, pitches: list[float], z_low: float, z_high: float, tolerance: float = 0.01) -> float:
        """
        Highest camera height in [z_low, z_high] (m) at which a posture exists in free space for every pitch of `pitches` (rad; roll 0), by bisection to `tolerance` m; z_high when all solve there; ValueError when a pitch fails already at z_low.
        """
    def reachable_camera_range(self, pitches: list[float], z_low: float, z_high: float, tolerance: float = 0.01) -> tuple[float, float]:
        """
        (lo, hi): the heights of [z_low, z_high] (m) at which a posture exists in free space for every pitch, both ends bisected to `tolerance` m; ValueError saying where the robot reaches and which way to move the range when no height does.
        """
    def residuals(self, target: humanoid_nbv._core.core.CameraPose, q: numpy.typing.ArrayLike) -> dict[str, float]:
        """
        Worst violation per constraint block of q.
        """
    def set_distance_field(self, field: humanoid_nbv._core.grid.DistanceField) -> None:
        """
        Distance field over the grid's non-free voxels (copied); None removes it.
        """
    def set_obstacles(self, boxes: typing.Any) -> None:
        """
        Obstacle boxes (world, m): a sequence of ObstacleBox, or an (N, 2, 3) array of (min, max) corners, or a sequence of (2, 3) pairs. Every box blocks the robot, whether or not it occludes the view.
        """
    def solve(self, target: humanoid_nbv._core.core.CameraPose, start: typing.Any = None) -> PostureResult:
        """
        Solve for a target CameraPose (optionally from a start q (nq,)); a failure is a PostureResult with success False and a reason.
        """
    @property
    def max_camera_height(self) -> float:
        """
        m, upper bound used by the out-of-reach pre-check
        """
    @property
    def model(self) -> humanoid_nbv._core.robot.RobotModel:
        ...
