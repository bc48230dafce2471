"""
Occupancy grid over the region of interest, planning snapshots, distance field.
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.scene
import humanoid_nbv._core.sensor
import numpy
import numpy.typing
import typing
__all__: list[str] = ['DistanceField', 'GridSnapshot', 'Landmark', 'ObservableOptions', 'OccupancyGrid', 'SurfaceGroundTruth', 'VoxelState', 'compute_observable_surface', 'coverage', 'pick_landmarks']
class VoxelState:
    """
    Voxel state (uint8 values in snapshot arrays).
    
    Members:
    
      FREE
    
      UNKNOWN
    
      OCCUPIED
    """
    FREE: typing.ClassVar[VoxelState]
    OCCUPIED: typing.ClassVar[VoxelState]
    UNKNOWN: typing.ClassVar[VoxelState]
    __members__: typing.ClassVar[dict[str, VoxelState]]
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
class GridSnapshot:
    """
    Dense copy of the grid's states over the region of interest, for one planning step.
    
    Voxel (i, j, k) spans [origin + r·(i, j, k), origin + r·(i+1, j+1, k+1)) in the world frame
    (m). Outside the box the environment is known: below z = 0 is the ground (occupied), every
    other voxel is free.
    """
    def __init__(self, origin: numpy.typing.ArrayLike, resolution: float, states: typing.Any, probabilities: typing.Any = None) -> None:
        """
        origin (3,) m, resolution r (m), states (nx, ny, nz) of 0 free / 1 unknown / 2 occupied (copied); probabilities: optional (nx, ny, nz) occupancy probabilities in [0, 1] (copied; None: each state's default, see `probabilities`).
        """
    def __repr__(self) -> str:
        ...
    def border_voxels(self, state: VoxelState) -> numpy.typing.NDArray[numpy.int32]:
        """
        Voxel coordinates (N, 3) int of the voxels in `state` that touch free space.
        """
    def center(self, i: int, j: int, k: int) -> numpy.typing.NDArray[numpy.float64]:
        """
        World centre (3,) of voxel (i, j, k), m.
        """
    def counts(self) -> dict:
        """
        Voxel counts inside the box: {'free': n, 'unknown': n, 'occupied': n}.
        """
    def state_at(self, point: numpy.typing.ArrayLike) -> VoxelState:
        """
        State of the voxel holding a world point (3,), m.
        """
    @property
    def dims(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (nx, ny, nz).
        """
    @property
    def has_probabilities(self) -> bool:
        """
        Whether per-voxel probabilities were set (else the defaults).
        """
    @property
    def origin(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Min corner (3,), m.
        """
    @property
    def probabilities(self) -> numpy.typing.NDArray[numpy.float32]:
        """
        (nx, ny, nz) float32 occupancy probabilities (a copy). A grid's snapshot carries each voxel's P = 1/(1 + exp(-L)) from its log-odds L, clamped as OctoMap does to [0.1192, 0.9707], 0.5 for unknown voxels; a snapshot built from states alone gives each state's default (free 0.1192, unknown 0.5, occupied 0.9707). Assign an array of that shape to set them, None to clear them.
        """
    @probabilities.setter
    def probabilities(self, arg1: typing.Any) -> None:
        ...
    @property
    def resolution(self) -> float:
        """
        Voxel edge, m.
        """
    @property
    def states(self) -> numpy.ndarray:
        """
        (nx, ny, nz) uint8 read-only view of the states (zero-copy; edit a copy and build a new GridSnapshot from it).
        """
    @property
    def upper_corner(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Max corner (3,), m.
        """
class DistanceField:
    """
    Distance (m) from a point to the nearest obstacle voxel.
    """
    class Obstacles:
        """
        Members:
        
          NON_FREE
        
          OCCUPIED
        """
        NON_FREE: typing.ClassVar[DistanceField.Obstacles]
        OCCUPIED: typing.ClassVar[DistanceField.Obstacles]
        __members__: typing.ClassVar[dict[str, DistanceField.Obstacles]]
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
    def __init__(self, snapshot: GridSnapshot, obstacles: DistanceField.Obstacles = ..., include_ground: bool = True) -> None:
        """
        Exact Euclidean distance transform of `snapshot` (copied).
        """
    def distance(self, points: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Distances (N,), m, of world points (N, 3) to the nearest obstacle.
        """
    def gradient(self, points: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        ∂distance/∂p (N, 3) at world points (N, 3).
        """
class Landmark:
    """
    A landmark (paper §II-C-1): a known occupied voxel seen in a view, with its outward unit normal
    N_i (world) and pmin_i, the pixels it needs to count as visible (eq. 7).
    """
    def __init__(self, id: int, voxel: numpy.typing.ArrayLike, position: numpy.typing.ArrayLike, normal: numpy.typing.ArrayLike, min_pixels: float = 1.0, view_index: int = 0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def id(self) -> int:
        """
        Index in the session's landmark list.
        """
    @id.setter
    def id(self, arg0: int) -> None:
        ...
    @property
    def min_pixels(self) -> float:
        """
        pmin_i, pixels.
        """
    @min_pixels.setter
    def min_pixels(self, arg0: float) -> None:
        ...
    @property
    def normal(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) outward unit normal, world.
        """
    @normal.setter
    def normal(self, arg0: numpy.typing.NDArray[numpy.float64]) -> None:
        ...
    @property
    def position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) voxel centre, world, m.
        """
    @position.setter
    def position(self, arg0: numpy.typing.NDArray[numpy.float64]) -> None:
        ...
    @property
    def view_index(self) -> int:
        """
        View where it was picked.
        """
    @view_index.setter
    def view_index(self, arg0: int) -> None:
        ...
    @property
    def voxel(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (3,) int voxel coordinates in the snapshot.
        """
    @voxel.setter
    def voxel(self, arg0: numpy.typing.NDArray[numpy.int32]) -> None:
        ...
class OccupancyGrid:
    """
    OctoMap-backed occupancy grid over a region of interest (ROI), world frame, m.
    
    The ROI is grown to whole voxels of OctoMap's lattice (boundaries at multiples of the
    resolution) and starts at z = 0. Inside it a voxel is UNKNOWN until a ray updates it, then
    OCCUPIED when its log-odds > 0 (p > 0.5), else FREE (OctoMap's default hit 0.7 / miss 0.4,
    clamping 0.12–0.97). By default a voxel ever hit stays OCCUPIED (occupied_is_final). Outside the
    ROI: z < 0 is the ground (OCCUPIED), the rest FREE. Dense log-odds over the ROI, mirrored into
    an octomap::OcTree on save().
    """
    @staticmethod
    def for_scene(scene: humanoid_nbv._core.scene.Scene, resolution: float = 0.1, margin: float = 0.5) -> OccupancyGrid:
        """
        A grid over region_around(scene, margin).
        """
    @staticmethod
    def load(path: str, roi_min: typing.Any = None, roi_max: typing.Any = None) -> OccupancyGrid:
        """
        Read a .bt/.ot file over the given ROI (default: the tree's bounds). Missing file → RuntimeError; corrupt or not an OcTree → ValueError.
        """
    @staticmethod
    def region_around(scene: humanoid_nbv._core.scene.Scene, margin: float = 0.5) -> tuple:
        """
        (min (3,), max (3,)): the object's bounds grown by margin (m), z from 0.
        """
    def __init__(self, roi_min: numpy.typing.ArrayLike, roi_max: numpy.typing.ArrayLike, resolution: float = 0.1) -> None:
        """
        ROI corners (3,), m; resolution (m) > 0.
        """
    def __repr__(self) -> str:
        ...
    def carve(self, cloud: humanoid_nbv._core.sensor.PointCloud, sensor_origin: typing.Any = None) -> dict:
        """
        Space carving of one view (rays from sensor_origin, default cloud.origin). Returns {'newly_free', 'newly_occupied', 'revealed', 'free_updates', 'occupied_updates', 'rays', 'shadowed', 'partly_seen'}.
        """
    def carve_with_octomap(self, cloud: humanoid_nbv._core.sensor.PointCloud, sensor_origin: typing.Any = None) -> dict:
        """
        The same update through OctoMap's insertPointCloud (baseline, plain log-odds).
        """
    def copy(self) -> OccupancyGrid:
        """
        A deep copy.
        """
    def counts(self) -> dict:
        """
        {'free': n, 'unknown': n, 'occupied': n} inside the ROI.
        """
    def log_odds(self) -> numpy.typing.NDArray[numpy.float32]:
        """
        (nx, ny, nz) float32 log-odds (NaN = unknown), a copy.
        """
    def octree_leaf_count(self) -> int:
        """
        Leaves of the synced OctoMap octree.
        """
    def require_contains(self, min: numpy.typing.ArrayLike, max: numpy.typing.ArrayLike) -> None:
        """
        Raises ValueError unless the box [min, max] (m) lies inside the ROI (below z = 0 ignored).
        """
    def save(self, path: str) -> None:
        """
        Write a .bt (binary, max-likelihood) or .ot (full log-odds) OctoMap file.
        """
    def snapshot(self) -> GridSnapshot:
        """
        Dense GridSnapshot over the ROI (same lattice), with each voxel's occupancy probability from its log-odds (`GridSnapshot.probabilities`).
        """
    def state(self, points: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.uint8]:
        """
        States (N,) uint8 (0 free, 1 unknown, 2 occupied) of world points (N, 3), m.
        """
    @property
    def dims(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (nx, ny, nz).
        """
    @property
    def frustum_check(self) -> bool:
        """
        False (default); True: carve() gives no free update to voxels partly outside the pyramid of the view's pixel rays.
        """
    @frustum_check.setter
    def frustum_check(self, arg1: bool) -> None:
        ...
    @property
    def landmarks(self) -> list[Landmark]:
        """
        Every landmark picked on this grid (pick_landmarks), copies.
        """
    @property
    def num_voxels(self) -> int:
        ...
    @property
    def occupied_is_final(self) -> bool:
        """
        True (default): a voxel ever hit stays occupied; False: plain log-odds.
        """
    @occupied_is_final.setter
    def occupied_is_final(self, arg1: bool) -> None:
        ...
    @property
    def origin(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        ROI min corner (3,), m.
        """
    @property
    def region(self) -> tuple:
        """
        (min (3,), max (3,)) of the aligned ROI, m.
        """
    @property
    def resolution(self) -> float:
        """
        Voxel edge, m.
        """
    @property
    def shadow_depth(self) -> float:
        """
        m (default 1.0, 0 = off, inf = to the region's edge): carve() leaves the voxels this far behind each object point alone unless the view hits them (surface hidden behind surface, e.g. the back of a thin limb, is not made free).
        """
    @shadow_depth.setter
    def shadow_depth(self, arg1: float) -> None:
        ...
class SurfaceGroundTruth:
    """
    The object's surface voxelised on a grid's lattice: voxels a triangle (moved 1 µm inwards)
    overlaps and that touch the exterior (voxels connected to the ROI boundary without crossing the
    surface). coverage = the fraction of them OCCUPIED.
    """
    def __init__(self, object: humanoid_nbv._core.scene.TriangleMesh, grid: OccupancyGrid) -> None:
        """
        Raises ValueError unless the object lies inside the grid's ROI.
        """
    def coverage(self, grid: typing.Any) -> float:
        """
        Fraction of surface voxels OCCUPIED in an OccupancyGrid or GridSnapshot.
        """
    def exterior_mask(self) -> numpy.ndarray[bool]:
        """
        (nx, ny, nz) bool: space reachable from the ROI boundary.
        """
    def exterior_unknown(self, grid: typing.Any) -> int:
        """
        UNKNOWN voxels of the exterior (space still to clear).
        """
    def intersected_mask(self) -> numpy.ndarray[bool]:
        """
        (nx, ny, nz) bool: every voxel a triangle overlaps (buried ones included).
        """
    def surface_mask(self) -> numpy.ndarray[bool]:
        """
        (nx, ny, nz) bool.
        """
    @property
    def size(self) -> int:
        """
        Number of surface voxels.
        """
    @property
    def voxels(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (N, 3) int surface voxel coordinates.
        """
class ObservableOptions:
    """
    Sampling of the camera space that defines the observable surface voxels (computeObservableSurface): the denominator of coverage_observable.
    
    ObservableOptions(**fields): every field by keyword (validated); fields: position_spacing, heights, reach, points_per_voxel. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [observable]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'observable'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> ObservableOptions:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> ObservableOptions:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> ObservableOptions:
        ...
    def __deepcopy__(self, memo: typing.Any) -> ObservableOptions:
        ...
    def __eq__(self, arg0: ObservableOptions) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    def __ne__(self, arg0: ObservableOptions) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> ObservableOptions:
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
    def heights(self) -> int:
        """
        Camera heights, evenly over the NBV's [z_min, z_max]. Range: ≥ 1. Default: 3.
        """
    @heights.setter
    def heights(self, arg1: typing.Any) -> None:
        ...
    @property
    def points_per_voxel(self) -> int:
        """
        Target points per voxel: 1 (its centre) or 9 (and its 8 octant centres). Range: in [1, 9]. Default: 9.
        """
    @points_per_voxel.setter
    def points_per_voxel(self, arg1: typing.Any) -> None:
        ...
    @property
    def position_spacing(self) -> float:
        """
        xy lattice spacing of the camera positions. Unit: m. Range: > 0. Default: 1.0.
        """
    @position_spacing.setter
    def position_spacing(self, arg1: typing.Any) -> None:
        ...
    @property
    def reach(self) -> float:
        """
        Camera positions within the ROI grown by this in x and y. Unit: m. Range: ≥ 0. Default: 1e+01.
        """
    @reach.setter
    def reach(self, arg1: typing.Any) -> None:
        ...
def compute_observable_surface(scene: humanoid_nbv._core.scene.Scene, truth: SurfaceGroundTruth, camera: humanoid_nbv._core.sensor.StereoCamera, *, z_range: tuple[float, float], pitch_range: tuple[float, float], d_min: float, options: ObservableOptions = ...) -> numpy.typing.NDArray[numpy.uint8]:
    """
    Observable surface voxels (nx, ny, nz) uint8 mask over the truth's lattice (grid/observable_surface.h: first ray hit from a lattice of free camera positions at heights in z_range (m), within the stereo range and the elevations that a pitch in pitch_range (rad, positive down) puts in the image, at least d_min (m) from the object and obstacles): the NBV's constraints, e.g. z_range=(nbv.z_min, nbv.z_max).
    """
def coverage(object: humanoid_nbv._core.scene.TriangleMesh, grid: OccupancyGrid) -> float:
    """
    Surface coverage of `object` in `grid` (builds a SurfaceGroundTruth each call).
    """
def pick_landmarks(grid: OccupancyGrid, view: humanoid_nbv._core.sensor.PointCloud, view_pose: humanoid_nbv._core.core.CameraPose, intrinsics: humanoid_nbv._core.core.CameraIntrinsics, *, count: int, seed: int, view_index: int = 0, first_id: int | None = None, pmin_fraction: float = 0.5) -> list[Landmark]:
    """
    Landmarks (paper §II-C-1) of one carved view (grid/landmark_picking.h): `count` random OCCUPIED
    voxels (seeded) hit by the object points of `view` (call after grid.carve(view)), excluding the
    grid's earlier landmarks; normal = mean source-triangle normal facing the camera;
    pmin = max(1, pmin_fraction·(fx·r/Z)·(fy·r/Z)·max(0.1, |N·u|)) with Z the voxel centre's depth in
    view_pose. `intrinsics`: those of the visibility render (NbvPlanner.render_intrinsics), so that
    pmin and the counted pixels share a unit. Ids from first_id (None: the grid's landmark count).
    Appended to grid.landmarks and returned.
    """
