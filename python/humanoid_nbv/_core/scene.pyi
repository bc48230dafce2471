"""
Scenes: the object's triangle mesh, obstacle boxes, built-in reference scenes.
"""
from __future__ import annotations
import humanoid_nbv._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Scene', 'TriangleMesh', 'builtin_scene', 'builtin_scene_names']
class TriangleMesh:
    """
    Triangle mesh in the world frame (metres): vertices (N, 3) float64 and faces (M, 3) int32
    vertex indices. A face (a, b, c) has the normal (b − a) × (c − a) (counter-clockwise seen
    from outside for the built-in shapes). Validated on construction: NaN/infinite coordinates,
    out-of-range indices and degenerate (zero-area) faces raise ValueError.
    """
    @staticmethod
    def box(min: numpy.typing.ArrayLike, max: numpy.typing.ArrayLike) -> TriangleMesh:
        """
        Closed box (12 faces, outward normals).
        """
    @staticmethod
    def cylinder(base_center: numpy.typing.ArrayLike, radius: float, height: float, segments: int = 24) -> TriangleMesh:
        """
        Closed cylinder along +z from base_center.
        """
    @staticmethod
    def merge(meshes: list[TriangleMesh]) -> TriangleMesh:
        """
        One mesh holding all faces (indices shifted).
        """
    @staticmethod
    def sphere(center: numpy.typing.ArrayLike, radius: float, subdivisions: int = 2) -> TriangleMesh:
        """
        Icosphere with 20·4^subdivisions faces.
        """
    def __init__(self, vertices: numpy.typing.ArrayLike, faces: numpy.typing.ArrayLike) -> None:
        """
        vertices (N, 3) m, faces (M, 3) integer indices (both copied), validated.
        """
    def __repr__(self) -> str:
        ...
    def area(self) -> float:
        """
        Total area, m².
        """
    def bounds(self) -> tuple:
        """
        (min (3,), max (3,)) corners of the axis-aligned bounds, m.
        """
    def face_normals(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Unit face normals (M, 3).
        """
    def transformed(self, transform: numpy.typing.ArrayLike) -> TriangleMesh:
        """
        The mesh mapped by a 4×4 homogeneous transform (rigid).
        """
    def translated(self, offset: numpy.typing.ArrayLike) -> TriangleMesh:
        """
        The mesh moved by offset (3,), m.
        """
    def validate(self) -> None:
        """
        Raises ValueError naming the first problem.
        """
    @property
    def faces(self) -> numpy.ndarray:
        """
        (M, 3) int32 vertex indices, read-only view (zero-copy).
        """
    @property
    def num_faces(self) -> int:
        ...
    @property
    def num_vertices(self) -> int:
        ...
    @property
    def vertices(self) -> numpy.ndarray:
        """
        (N, 3) float64, m, read-only view (zero-copy).
        """
class Scene:
    """
    A scene: the object mesh to model (world frame, m), the implicit ground plane z = 0 and known
    obstacle boxes (humanoid_nbv.core.ObstacleBox).
    """
    def __init__(self, name: str, object: TriangleMesh, obstacles: list[humanoid_nbv._core.core.ObstacleBox] = []) -> None:
        """
        Validated: the object must be a non-empty valid mesh.
        """
    def __repr__(self) -> str:
        ...
    def object_bounds(self) -> tuple:
        """
        (min (3,), max (3,)) of the object, m.
        """
    @property
    def name(self) -> str:
        ...
    @property
    def object(self) -> TriangleMesh:
        """
        The object mesh.
        """
    @property
    def obstacles(self) -> list[humanoid_nbv._core.core.ObstacleBox]:
        """
        List of ObstacleBox (copies).
        """
def builtin_scene(name: str) -> Scene:
    """
    A built-in reference scene by name (see builtin_scene_names()); all centred on the origin in x, y
    and standing on z = 0, faces 3 cm off the 0.1/0.05 m voxel lattices:
    - 'house': 8.06 × 6.06 m footprint, 4.03 m walls 0.2 m thick, pitched roof up to 6.03 m, a door
      1.2 × 2.2 m in the front wall (y = −3.03, x ∈ [−0.6, 0.6]), windows 1 × 1 m (sill 1.2 m) in every
      wall, an interior wall at x ∈ [0.93, 1.13] from the front wall to y = 1.
    - 'house_obstacle': the house plus a non-occluding low wall x ∈ [4.6, 6.2], y ∈ [−3.5, 3.5],
      z ∈ [0, 0.7] on the east (+x) side that keeps the robot's feet away from the east façade.
    - 'sculpture': 3 m high, a base, four pillars, four arches, a column and a sphere.
    - 'small': an L-shaped 0.8 × 0.6 × 1.03 m object for fast tests.
    Unknown names raise ValueError listing the valid ones.
    """
def builtin_scene_names() -> list[str]:
    """
    Names accepted by builtin_scene().
    """
