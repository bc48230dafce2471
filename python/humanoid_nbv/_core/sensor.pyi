"""
Virtual stereo sensor: exact CPU ray casting (the sensor's only depth source;
no GL depth path), disparity d = f·b/Z with quantisation and seeded noise, world point clouds.
Image arrays are (h, w), row v, column u (u right, v down; see core.CameraIntrinsics).
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.scene
import numpy
import numpy.typing
import typing
__all__: list[str] = ['DepthImage', 'DisparityMap', 'GROUND_HIT', 'NO_HIT', 'OBSTACLE_HIT', 'PointCloud', 'RayCaster', 'StereoCamera', 'StereoSensor', 'to_disparity', 'to_point_cloud']
class StereoCamera:
    """
    The virtual stereo camera (paper §III-B, the HRP-2 head's pair): image size and field of view of the reference camera, baseline, disparity quantisation and noise, measuring range.
    
    StereoCamera(**fields): every field by keyword (validated); fields: width, height, fov_deg, baseline, disparity_step, noise_sigma, min_range, max_range. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [camera]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'camera'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> StereoCamera:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> StereoCamera:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    @staticmethod
    def hrp2_default() -> StereoCamera:
        """
        25° horizontal FOV at 320×240 (fx = fy ≈ 721.7 px), baseline 0.12 m, step 1/16 px, no noise, range 0.3–10 m: the defaults.
        """
    def __copy__(self) -> StereoCamera:
        ...
    def __deepcopy__(self, memo: typing.Any) -> StereoCamera:
        ...
    def __eq__(self, arg0: StereoCamera) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    @typing.overload
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    @typing.overload
    def __init__(self, intrinsics: humanoid_nbv._core.core.CameraIntrinsics, **kwargs) -> None:
        """
        These intrinsics, then any field by keyword (baseline, min_range, ...).
        """
    def __ne__(self, arg0: StereoCamera) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> StereoCamera:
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
    def baseline(self) -> float:
        """
        Between the two optical centres. Unit: m. Range: > 0. Default: 0.12.
        """
    @baseline.setter
    def baseline(self, arg1: typing.Any) -> None:
        ...
    @property
    def disparity_step(self) -> float:
        """
        Disparities are rounded to multiples of this (0: no quantisation). Unit: px. Range: ≥ 0. Default: 0.0625.
        """
    @disparity_step.setter
    def disparity_step(self, arg1: typing.Any) -> None:
        ...
    @property
    def focal_baseline(self) -> float:
        """
        f·b, px·m
        """
    @property
    def fov_deg(self) -> float:
        """
        Horizontal field of view; setting it rebuilds the intrinsics (square pixels, centred principal point). Unit: deg. Range: in (0, 180). Default: 25.0.
        """
    @fov_deg.setter
    def fov_deg(self, arg1: typing.Any) -> None:
        ...
    @property
    def height(self) -> int:
        """
        Image height; setting it rescales the intrinsics. Unit: px. Range: in [1, 16384]. Default: 240.
        """
    @height.setter
    def height(self, arg1: typing.Any) -> None:
        ...
    @property
    def intrinsics(self) -> humanoid_nbv._core.core.CameraIntrinsics:
        """
        Reference camera intrinsics (width, height, fov_deg describe them).
        """
    @intrinsics.setter
    def intrinsics(self, arg0: humanoid_nbv._core.core.CameraIntrinsics) -> None:
        ...
    @property
    def max_range(self) -> float:
        """
        Along the optical axis: farther surfaces are not seen. Unit: m. Range: > 0. Default: 1e+01.
        """
    @max_range.setter
    def max_range(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_range(self) -> float:
        """
        Along the optical axis: closer surfaces give no match. Unit: m. Range: > 0. Default: 0.3.
        """
    @min_range.setter
    def min_range(self, arg1: typing.Any) -> None:
        ...
    @property
    def noise_sigma(self) -> float:
        """
        Gaussian noise on the disparity before rounding (0: off). Unit: px. Range: ≥ 0. Default: 0.0.
        """
    @noise_sigma.setter
    def noise_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def width(self) -> int:
        """
        Image width; setting it rescales the intrinsics (same field of view). Unit: px. Range: in [1, 16384]. Default: 320.
        """
    @width.setter
    def width(self, arg1: typing.Any) -> None:
        ...
class DepthImage:
    """
    Ray-cast depth of one view: Z along the optical axis (m, +inf: no hit).
    """
    @property
    def depth(self) -> numpy.ndarray:
        """
        (h, w) float64 Z, m; +inf where nothing is hit (read-only view).
        """
    @property
    def height(self) -> int:
        ...
    @property
    def triangle_ids(self) -> numpy.ndarray:
        """
        (h, w) int32: object face id ≥ 0, OBSTACLE_HIT, GROUND_HIT or NO_HIT.
        """
    @property
    def width(self) -> int:
        ...
class DisparityMap:
    """
    Disparity map (h, w), px: d > 0 measured; 0 = nothing within max_range (free ray); NaN = no
    measurement (closer than min_range, or pushed out of range by noise).
    """
    def __init__(self, disparity: numpy.typing.ArrayLike, triangle_ids: typing.Any = None) -> None:
        """
        From arrays (copied): disparity (h, w) px, triangle_ids (h, w) int or None.
        """
    def valid_count(self) -> int:
        """
        Pixels with d > 0.
        """
    @property
    def disparity(self) -> numpy.ndarray:
        """
        (h, w) float64, px (read-only view).
        """
    @property
    def height(self) -> int:
        ...
    @property
    def triangle_ids(self) -> numpy.ndarray:
        """
        (h, w) int32 (read-only view).
        """
    @property
    def width(self) -> int:
        ...
class PointCloud:
    """
    World-frame point cloud of one view (m). points (N, 3) with triangle_ids (N,), normals (N, 3)
    (unit, turned to face the camera) and pixels (N, 2) (u, v); free_ray_ends (M, 3): the point at
    Z = max_range on each ray that saw nothing — carving clears space from origin to each of them.
    """
    def __init__(self, origin: numpy.typing.ArrayLike, points: numpy.typing.ArrayLike, triangle_ids: typing.Any = None, free_ray_ends: typing.Any = None, max_range: float = 0.0) -> None:
        """
        From arrays (copied); normals default to the reversed ray directions.
        """
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def free_ray_ends(self) -> numpy.ndarray:
        """
        (M, 3) float64 ends of the rays that saw nothing within max_range (read-only view).
        """
    @property
    def max_range(self) -> float:
        """
        m
        """
    @property
    def normals(self) -> numpy.ndarray:
        """
        (N, 3) unit normals facing the camera (read-only view).
        """
    @property
    def origin(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Camera centre (3,), world, m.
        """
    @property
    def pixels(self) -> numpy.ndarray:
        """
        (N, 2) int32 (u, v) (read-only view; −1 for clouds built from arrays).
        """
    @property
    def points(self) -> numpy.ndarray:
        """
        (N, 3) float64 world points, m (read-only view).
        """
    @property
    def triangle_ids(self) -> numpy.ndarray:
        """
        (N,) int32 source face ids (read-only view).
        """
class RayCaster:
    """
    Exact ray casting (Möller–Trumbore over a BVH) of a scene's object, its occluding obstacles and,
    if include_ground, the ground plane z = 0.
    """
    def __init__(self, scene: humanoid_nbv._core.scene.Scene, include_ground: bool = True) -> None:
        ...
    def cast(self, origins: numpy.typing.ArrayLike, directions: numpy.typing.ArrayLike) -> tuple:
        """
        First hits of rays origins (N, 3) or (1, 3) + t·directions (N, 3): (t (N,) in units of |direction|, +inf none; triangle ids (N,)).
        """
    def render(self, pose: humanoid_nbv._core.core.CameraPose, intrinsics: humanoid_nbv._core.core.CameraIntrinsics, threads: int = 1) -> DepthImage:
        """
        DepthImage through every pixel centre of a camera at `pose`.
        """
    @property
    def num_object_triangles(self) -> int:
        ...
    @property
    def num_triangles(self) -> int:
        ...
class StereoSensor:
    """
    A stereo camera and a ray caster of one scene.
    """
    def __init__(self, scene: humanoid_nbv._core.scene.Scene, camera: StereoCamera = ...) -> None:
        ...
    def capture(self, pose: humanoid_nbv._core.core.CameraPose, seed: int = 0, threads: int = 1) -> PointCloud:
        """
        Render, convert to disparity (seeded noise) and back-project: a PointCloud.
        """
    def depth(self, pose: humanoid_nbv._core.core.CameraPose, threads: int = 1) -> DepthImage:
        """
        threads: 1 or 2 (the same image)
        """
    def disparity(self, pose: humanoid_nbv._core.core.CameraPose, seed: int = 0, threads: int = 1) -> DisparityMap:
        ...
    @property
    def camera(self) -> StereoCamera:
        ...
def to_disparity(depth: DepthImage, camera: StereoCamera, seed: int = 0) -> DisparityMap:
    """
    d = f·b/Z, noise N(0, σ²) (seeded), rounded to the step; 0 beyond max_range, NaN closer than min_range or pushed out of range.
    """
def to_point_cloud(disparity: DisparityMap, pose: humanoid_nbv._core.core.CameraPose, camera: StereoCamera, mesh: humanoid_nbv._core.scene.TriangleMesh = None) -> PointCloud:
    """
    Back-projection: Z = f·b/d through the pixel centre, world = C + R·p; normals from `mesh` (the scene object) when given.
    """
GROUND_HIT: int = -3
NO_HIT: int = -1
OBSTACLE_HIT: int = -2
