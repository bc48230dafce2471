"""
Visibility counter (paper §II-A): N_uv, unknown pixels and landmark pixels per pose.

Backends: 'osmesa' and 'egl' (GL renders of the faces bordering free space, ids as colours),
'raycast' (exact Amanatides–Woo at pixel centres, the reference); 'gl' picks the GL default (environment variable HNBV_GL = osmesa | egl).
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.grid
import numpy
import numpy.typing
import typing
__all__: list[str] = ['GLBackend', 'GLVisibilityCounter', 'GainMetric', 'GainOptions', 'InformationGainCounter', 'RaycastVisibilityCounter', 'RenderOptions', 'VisibilityCounter', 'VisibilityCounts', 'VoxelFaceMesh', 'VoxelIds', 'default_gl_backend', 'disable_gl_backend', 'enable_gl_backend', 'gain_metric_names', 'gl_backend_compiled', 'gl_backend_disabled_reason', 'gl_renderer', 'make_gain_counter', 'make_visibility_counter', 'visibility_backend_names']
class GLBackend:
    """
    Off-screen GL backend.
    
    Members:
    
      OSMESA
    
      EGL
    """
    EGL: typing.ClassVar[GLBackend]
    OSMESA: typing.ClassVar[GLBackend]
    __members__: typing.ClassVar[dict[str, GLBackend]]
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
class RenderOptions:
    """
    Resolution and clipping of the visibility render (N_uv and pv_i).
    
    RenderOptions(**fields): every field by keyword (validated); fields: width, height, scale, near_plane, far_plane. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [render]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'render'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> RenderOptions:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> RenderOptions:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> RenderOptions:
        ...
    def __deepcopy__(self, memo: typing.Any) -> RenderOptions:
        ...
    def __eq__(self, arg0: RenderOptions) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    @typing.overload
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    @typing.overload
    def __init__(self, width: int, height: int) -> None:
        """
        width × height pixels, the rest by default.
        """
    def __ne__(self, arg0: RenderOptions) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> RenderOptions:
        ...
    def render_intrinsics(self, sensor: humanoid_nbv._core.core.CameraIntrinsics) -> humanoid_nbv._core.core.CameraIntrinsics:
        """
        The intrinsics used for rendering: the sensor's, rescaled.
        """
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
    def far_plane(self) -> float | None:
        """
        Depth beyond which nothing is seen; None: no limit (everything in the snapshot box). Unit: m. Range: > 0. Default: None.
        """
    @far_plane.setter
    def far_plane(self, arg1: typing.Any) -> None:
        ...
    @property
    def height(self) -> int | None:
        """
        Render height (see width). Unit: px. Range: in [1, 8192]. Default: None.
        """
    @height.setter
    def height(self, arg1: typing.Any) -> None:
        ...
    @property
    def near_plane(self) -> float:
        """
        Depth along the optical axis below which nothing is seen. Unit: m. Range: > 0. Default: 0.05.
        """
    @near_plane.setter
    def near_plane(self, arg1: typing.Any) -> None:
        ...
    @property
    def scale(self) -> float | None:
        """
        When set, overrides width/height: the sensor's size times this, rounded; None: width/height. Range: in (0, 16]. Default: None.
        """
    @scale.setter
    def scale(self, arg1: typing.Any) -> None:
        ...
    @property
    def width(self) -> int | None:
        """
        Render width: the sensor intrinsics are rescaled to width × height; None (both): the sensor's own size. Unit: px. Range: in [1, 8192]. Default: None.
        """
    @width.setter
    def width(self, arg1: typing.Any) -> None:
        ...
class GainMetric:
    """
    Volumetric information-gain metrics (docs/information_gain.md).
    
    Members:
    
      NONE
    
      OCCLUSION_AWARE
    
      UNOBSERVED_VOXEL
    
      REAR_SIDE_VOXEL
    
      REAR_SIDE_ENTROPY
    
      PROXIMITY_COUNT
    
      AVERAGE_ENTROPY
    
      VASQUEZ_GOMEZ
    
      KRIEGEL
    """
    AVERAGE_ENTROPY: typing.ClassVar[GainMetric]
    KRIEGEL: typing.ClassVar[GainMetric]
    NONE: typing.ClassVar[GainMetric]
    OCCLUSION_AWARE: typing.ClassVar[GainMetric]
    PROXIMITY_COUNT: typing.ClassVar[GainMetric]
    REAR_SIDE_ENTROPY: typing.ClassVar[GainMetric]
    REAR_SIDE_VOXEL: typing.ClassVar[GainMetric]
    UNOBSERVED_VOXEL: typing.ClassVar[GainMetric]
    VASQUEZ_GOMEZ: typing.ClassVar[GainMetric]
    __members__: typing.ClassVar[dict[str, GainMetric]]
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
class GainOptions:
    """
    Parameters of the information-gain metrics.
    """
    def __init__(self, proximity_distance: float = 0.5, vg_occupied_target: float = 0.2, vg_occplane_target: float = 0.8) -> None:
        """
        ValueError naming a bad field.
        """
    @property
    def proximity_distance(self) -> float:
        """
        D of the proximity count, m.
        """
    @property
    def vg_occplane_target(self) -> float:
        """
        α_p of the area factor.
        """
    @property
    def vg_occupied_target(self) -> float:
        """
        α_o of the area factor.
        """
class VisibilityCounts:
    """
    What one view sees.
    """
    def __repr__(self) -> str:
        ...
    @property
    def gain(self) -> float:
        """
        That metric's value at the pose.
        """
    @property
    def gain_metric(self) -> GainMetric:
        """
        The metric `gain` holds (GainMetric.NONE for plain backends).
        """
    @property
    def landmark_pixels(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        pv_i (L,) int32, indexed like the landmark list.
        """
    @property
    def unknown_pixels(self) -> int:
        """
        Pixels showing an unknown voxel.
        """
    @property
    def unknown_voxels(self) -> int:
        """
        N_uv: distinct unknown voxels visible.
        """
class VoxelIds:
    """
    Id numbering of one snapshot, shared by every backend: 0 = nothing / known occupied; 1 … L =
    landmark voxels (landmarks sharing a voxel share an id); an unknown voxel with linear index n
    (C order, GridSnapshot) has id L + 1 + n.
    """
    def id_of_landmark(self, landmark: int) -> int:
        """
        The id of landmark number `landmark` (index in the list).
        """
    def ids_of_voxels(self, snapshot: humanoid_nbv._core.grid.GridSnapshot, voxels: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.uint32]:
        """
        Ids (N,) uint32 of voxels (N, 3) of `snapshot` (0 when they have none).
        """
    def voxels_of_ids(self, ids: list[int]) -> numpy.typing.NDArray[numpy.int32]:
        """
        Voxel coordinates (N, 3) int of non-zero ids (N,).
        """
    @property
    def id_count(self) -> int:
        """
        Largest id + 1.
        """
    @property
    def landmark_id_count(self) -> int:
        ...
    @property
    def unknown_id_base(self) -> int:
        """
        Id of unknown voxel 0: unknown voxel with linear index n has id unknown_id_base + n.
        """
class VoxelFaceMesh:
    """
    Faces of the snapshot that border free space, one quad each with its voxel's id, grouped in 8³
    blocks: what the GL backends draw. Memory grows with the border, not with the volume.
    """
    def __init__(self, snapshot: humanoid_nbv._core.grid.GridSnapshot, landmarks: list[humanoid_nbv._core.grid.Landmark] = []) -> None:
        ...
    @property
    def block_count(self) -> int:
        ...
    @property
    def byte_size(self) -> int:
        """
        Bytes held.
        """
    @property
    def face_count(self) -> int:
        """
        Quads (merged).
        """
    @property
    def ids(self) -> VoxelIds:
        ...
    @property
    def voxel_faces(self) -> int:
        """
        Voxel faces bordering free space (before merging).
        """
class VisibilityCounter:
    """
    Interface of every backend, bound to one snapshot and its landmarks. Poses: CameraPose or
    (x, y, z, θx, θy, θz) (6,). Visible = the first voxel face that the ray through a pixel centre
    crosses from a free voxel into a non-free one, at depth in [near, far].
    """
    def count(self, pose: typing.Any) -> VisibilityCounts:
        """
        Counts of one view.
        """
    def count_batch(self, poses: numpy.typing.ArrayLike) -> dict:
        """
        Counts of K poses (K, 6) in one call, GIL released: {'unknown_voxels': (K,) int64, 'unknown_pixels': (K,) int64, 'landmark_pixels': (K, L) int32}.
        """
    def render_ids(self, pose: typing.Any) -> numpy.typing.NDArray[numpy.uint32]:
        """
        Id image (H, W) uint32, row 0 the top row (see VoxelIds).
        """
    def visible_unknown_ids(self, pose: typing.Any) -> numpy.typing.NDArray[numpy.int64]:
        """
        Sorted ids (N,) int64 of the distinct unknown voxels visible.
        """
    def visible_unknown_voxels(self, pose: typing.Any) -> numpy.typing.NDArray[numpy.int32]:
        """
        Voxel coordinates (N, 3) int of the visible unknown voxels.
        """
    @property
    def backend_name(self) -> str:
        ...
    @property
    def voxel_ids(self) -> VoxelIds:
        """
        The id numbering.
        """
class GLVisibilityCounter(VisibilityCounter):
    """
    GL backend: renders the VoxelFaceMesh off screen (one context per counter) with ids as colours
    and counts distinct ids with a stamp array. One process renders on one core (llvmpipe): use
    ParallelCounter (processes) for both.
    """
    def __init__(self, snapshot: humanoid_nbv._core.grid.GridSnapshot, landmarks: list[humanoid_nbv._core.grid.Landmark], intrinsics: humanoid_nbv._core.core.CameraIntrinsics, options: RenderOptions = ..., backend: GLBackend | None = None) -> None:
        """
        Builds the face mesh of `snapshot` and starts a context of `backend` (default: default_gl_backend()). `intrinsics`: the sensor's, rescaled to `options`.
        """
    @property
    def backend(self) -> GLBackend:
        ...
    @property
    def face_count(self) -> int:
        ...
    @property
    def intrinsics(self) -> humanoid_nbv._core.core.CameraIntrinsics:
        """
        Render intrinsics (rescaled).
        """
    @property
    def last_submitted_faces(self) -> int:
        """
        Faces drawn by the last render after block culling.
        """
    @property
    def mesh_bytes(self) -> int:
        ...
    @property
    def renderer(self) -> str:
        """
        GL vendor / renderer / version.
        """
class RaycastVisibilityCounter(VisibilityCounter):
    """
    Exact reference: Amanatides–Woo through the snapshot at every pixel centre (ties at voxel edges
    and corners step x, then y, then z).
    """
    def __init__(self, snapshot: humanoid_nbv._core.grid.GridSnapshot, landmarks: list[humanoid_nbv._core.grid.Landmark], intrinsics: humanoid_nbv._core.core.CameraIntrinsics, options: RenderOptions = ...) -> None:
        ...
    @property
    def intrinsics(self) -> humanoid_nbv._core.core.CameraIntrinsics:
        ...
class InformationGainCounter(VisibilityCounter):
    """
    A visibility counter whose counts also hold one information-gain metric (counts.gain): N_uv and
    the landmark pixels from the inner backend, the metric from the exact reference engine or the
    fast one (docs/information_gain.md). Make it with make_gain_counter.
    """
    def gains(self, pose: typing.Any) -> dict:
        """
        Every metric at `pose` from one traversal: {name: value} for the eight metrics, plus VG's ray classes (vg_occupied, vg_occplane, vg_unobserved) and voxel_visits.
        """
    @property
    def metric(self) -> GainMetric:
        ...
def _counter_from_packed(data: bytes, backend: str) -> VisibilityCounter:
    """
    A counter from _pack_counter_inputs() bytes.
    """
def _pack_counter_inputs(snapshot: humanoid_nbv._core.grid.GridSnapshot, landmarks: list[humanoid_nbv._core.grid.Landmark], intrinsics: humanoid_nbv._core.core.CameraIntrinsics, options: RenderOptions) -> bytes:
    """
    Serialised inputs of a counter, for worker processes.
    """
def default_gl_backend() -> GLBackend:
    """
    The GL backend named by HNBV_GL ('osmesa' | 'egl'); unset: OSMesa if it starts, else EGL. RuntimeError if none starts.
    """
def disable_gl_backend(backend: GLBackend, why: str) -> None:
    """
    Switch a GL backend off in this process: its contexts then raise RuntimeError '<name> disabled: <why>' and the default skips it (render.isolate_gl does this after a failed probe).
    """
def enable_gl_backend(backend: GLBackend) -> None:
    """
    Undo disable_gl_backend (tests).
    """
def gain_metric_names() -> list[str]:
    """
    The eight metrics' names, in GainMetric order.
    """
def gl_backend_compiled(backend: GLBackend) -> bool:
    """
    Whether the backend was compiled into this build.
    """
def gl_backend_disabled_reason(backend: GLBackend) -> str:
    """
    Why the backend was switched off, '' when it is not.
    """
def gl_renderer(backend: GLBackend) -> str:
    """
    Start a 1×1 context of `backend` and return its 'vendor / renderer / version' string (RuntimeError saying why if it cannot start).
    """
def make_gain_counter(metric: typing.Any, backend: str, snapshot: humanoid_nbv._core.grid.GridSnapshot, landmarks: list[humanoid_nbv._core.grid.Landmark], intrinsics: humanoid_nbv._core.core.CameraIntrinsics, options: RenderOptions = ..., implementation: str = 'fast', gain_options: GainOptions = ...) -> InformationGainCounter:
    """
    An InformationGainCounter: metric (GainMetric or its name: 'occlusion_aware', 'oa', ...), backend as make_visibility_counter's (N_uv and landmarks), implementation 'fast' or 'reference'. ValueError for a bad name.
    """
def make_visibility_counter(backend: str, snapshot: humanoid_nbv._core.grid.GridSnapshot, landmarks: list[humanoid_nbv._core.grid.Landmark], intrinsics: humanoid_nbv._core.core.CameraIntrinsics, options: RenderOptions = ...) -> VisibilityCounter:
    """
    A counter of the named backend: 'gl' (default GL, falling back to the other), 'osmesa', 'egl', 'raycast'. ValueError for another name, RuntimeError when GL cannot start (saying what was tried).
    """
def visibility_backend_names() -> list[str]:
    """
    Backend names for make_visibility_counter.
    """
