"""
Humanoid robot model from URDF: floating base, forward kinematics, Jacobians,
centre of mass, collision capsules.

Configuration q (nq,) = (base x, y, z in m; base roll, pitch, yaw in rad with
R = Rz(yaw)·Ry(pitch)·Rx(roll); then the movable joints in the order of joint_names).
Jacobians (6, nq) are with respect to q: rows 0-2 the world-frame ∂position/∂q, rows 3-5 the
world-frame angular velocity per unit q̇.
"""
from __future__ import annotations
import humanoid_nbv._core.core
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Capsule', 'CollisionPairReason', 'Mimic', 'RobotFrames', 'RobotModel', 'bounding_box_capsule', 'capsule_excess', 'capsule_set_excess', 'capsule_volume', 'fit_capsule', 'fit_capsules', 'mesh_faces', 'mesh_vertices', 'resolve_mesh_filename']
class Capsule:
    """
    Points within `radius` (m) of segment [a, b] (link frame, m).
    """
    link: str
    def __init__(self, link: str, a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike, radius: float) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def a(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,), m, link frame
        """
    @a.setter
    def a(self, arg1: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def b(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,), m, link frame
        """
    @b.setter
    def b(self, arg1: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def link_index(self) -> int:
        """
        frame index (set by RobotModel)
        """
    @property
    def radius(self) -> float:
        """
        m
        """
    @radius.setter
    def radius(self, arg0: float) -> None:
        ...
class RobotFrames:
    """
    What a URDF does not say: the camera frame (x optical axis, y left, z up), the two sole frames
    (origin at the sole rectangle's centre on its contact plane, z up), the sole size (m), explicit
    capsules (empty: from the URDF's collision geometry), excluded self-collision link pairs and the
    reference (half-sitting) joint values (rad or m).
    """
    camera: str
    capsules: list[Capsule]
    excluded_pairs: list[tuple[str, str]]
    left_sole: str
    right_sole: str
    @staticmethod
    def hrp2() -> RobotFrames:
        """
        The settings of the shipped HRP-2-like URDF.
        """
    def __init__(self) -> None:
        ...
    @property
    def camera_convention(self) -> str:
        """
        'body' (x optical axis, y left, z up) or 'optical' (z optical axis, x right, y down)
        """
    @camera_convention.setter
    def camera_convention(self, arg0: str) -> None:
        ...
    @property
    def capsule_tolerance(self) -> float:
        """
        m: a mesh is split while a capsule reaches more than this beyond its piece
        """
    @capsule_tolerance.setter
    def capsule_tolerance(self, arg0: float) -> None:
        ...
    @property
    def max_capsules_per_mesh(self) -> int:
        """
        mesh capsules: at most this many per collision mesh (1: one fit_capsule)
        """
    @max_capsules_per_mesh.setter
    def max_capsules_per_mesh(self, arg0: int) -> None:
        ...
    @property
    def package_directories(self) -> list[str]:
        """
        extra folders holding package:// packages
        """
    @package_directories.setter
    def package_directories(self, arg0: list[str]) -> None:
        ...
    @property
    def reference_posture(self) -> dict[str, float]:
        """
        joint name → value
        """
    @reference_posture.setter
    def reference_posture(self, arg0: dict[str, float]) -> None:
        ...
    @property
    def self_collision_samples(self) -> int:
        """
        random configurations for the never/always-in-contact pair test (0: off)
        """
    @self_collision_samples.setter
    def self_collision_samples(self, arg0: int) -> None:
        ...
    @property
    def sole_length(self) -> float:
        """
        m, along the sole's x (0 with sole_width 0: from the foot's geometry)
        """
    @sole_length.setter
    def sole_length(self, arg0: float) -> None:
        ...
    @property
    def sole_width(self) -> float:
        """
        m, along the sole's y
        """
    @sole_width.setter
    def sole_width(self, arg0: float) -> None:
        ...
class CollisionPairReason:
    """
    Whether a pair of rigid bodies is checked for self-collision.
    """
    def __repr__(self) -> str:
        ...
    @property
    def contact_fraction(self) -> float:
        """
        fraction of the random samples in contact (-1: not sampled)
        """
    @property
    def link_a(self) -> str:
        ...
    @property
    def link_b(self) -> str:
        ...
    @property
    def reason(self) -> str:
        """
        checked, adjacent, disabled (SRDF), never or always (random samples)
        """
class Mimic:
    """
    A mimic joint: multiplier · q[master] + offset.
    """
    @property
    def master(self) -> str:
        ...
    @property
    def multiplier(self) -> float:
        ...
    @property
    def offset(self) -> float:
        ...
class RobotModel:
    """
    A humanoid loaded from URDF with a floating base (see the module docstring for q and the
    Jacobian convention). Frames are links, named or by index.
    """
    @staticmethod
    def from_urdf_file(path: str, frames: RobotFrames = ...) -> RobotModel:
        """
        Load a URDF file. ValueError (naming the file and the problem) if it is invalid, a frame is missing or the robot has no mass; RuntimeError if it cannot be read.
        """
    @staticmethod
    def from_urdf_string(xml: str, frames: RobotFrames = ..., source_name: str = '<URDF string>', base_directory: str = '.') -> RobotModel:
        """
        Load a URDF from text; relative collision-mesh filenames are resolved against `base_directory` (package:// names through ROS_PACKAGE_PATH).
        """
    @staticmethod
    def hrp2_default() -> RobotModel:
        """
        The shipped HRP-2-like humanoid (30 joints) with RobotFrames.hrp2().
        """
    def __repr__(self) -> str:
        ...
    def body_frame(self, frame: int | str) -> int:
        """
        Frame index of the rigid body a frame belongs to (nearest link at or above it with a movable parent joint, or the root).
        """
    def camera_pose(self, q: numpy.typing.ArrayLike) -> humanoid_nbv._core.core.CameraPose:
        """
        Achieved CameraPose of the camera frame at q.
        """
    def capsule_segments(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        World endpoints (N, 2, 3), m, of every capsule at q.
        """
    def center_of_mass(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Centre of mass (3,), world, m.
        """
    def center_of_mass_jacobian(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3, nq) Jacobian of the centre of mass.
        """
    def frame_index(self, frame: str) -> int:
        ...
    def frame_jacobian(self, q: numpy.typing.ArrayLike, frame: int | str) -> numpy.typing.NDArray[numpy.float64]:
        """
        (6, nq): rows 0-2 ∂origin/∂q (world), rows 3-5 world angular velocity per q̇.
        """
    def frame_pose(self, q: numpy.typing.ArrayLike, frame: int | str) -> numpy.typing.NDArray[numpy.float64]:
        """
        Frame-to-world transform (4, 4) at q (nq,).
        """
    def frame_support(self, frame: int | str) -> list[int]:
        """
        Indices of q that move the frame (the base's 6 and the joints on its chain), increasing.
        """
    def half_sitting(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Reference posture (nq,): base at x = y = 0, yaw 0, soles on z = 0.
        """
    def has_frame(self, frame: str) -> bool:
        ...
    def joint_index(self, joint: str) -> int:
        """
        Index of a joint in q.
        """
    def parent_frame(self, frame: int | str) -> int:
        """
        Parent frame index (-1 for the root); ValueError out of range.
        """
    def sole_corners(self, q: numpy.typing.ArrayLike, inset: float = 0.0) -> numpy.typing.NDArray[numpy.float64]:
        """
        World corners (8, 3) of the left then right sole rectangles, inset by `inset` m.
        """
    @property
    def camera_frame(self) -> int:
        ...
    @property
    def capsules(self) -> list[Capsule]:
        ...
    @property
    def frames(self) -> RobotFrames:
        ...
    @property
    def joint_names(self) -> list[str]:
        """
        q[6:] order
        """
    @property
    def left_sole_frame(self) -> int:
        ...
    @property
    def link_names(self) -> list[str]:
        """
        frame names, index order
        """
    @property
    def lower_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (nq,), -inf for free
        """
    @property
    def mimic_joints(self) -> dict[str, Mimic]:
        """
        mimic joint name → Mimic(master, multiplier, offset)
        """
    @property
    def name(self) -> str:
        ...
    @property
    def nq(self) -> int:
        """
        6 + number of movable joints
        """
    @property
    def num_joints(self) -> int:
        ...
    @property
    def right_sole_frame(self) -> int:
        ...
    @property
    def self_collision_pairs(self) -> list[tuple[int, int]]:
        """
        capsule index pairs checked for self-collision
        """
    @property
    def self_collision_report(self) -> list[CollisionPairReason]:
        """
        every pair of bodies with capsules and why it is (not) checked
        """
    @property
    def total_mass(self) -> float:
        """
        kg
        """
    @property
    def upper_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (nq,), inf for free
        """
def bounding_box_capsule(points: numpy.typing.ArrayLike) -> Capsule:
    """
    Capsule around the points' axis-aligned bounding box (for comparison).
    """
def capsule_excess(capsule: Capsule, points: numpy.typing.ArrayLike) -> float:
    """
    Largest distance (m) by which a point lies outside the capsule (<= 0: all enclosed).
    """
def capsule_set_excess(capsules: list[Capsule], points: numpy.typing.ArrayLike) -> float:
    """
    Largest distance (m) by which a point lies outside every capsule (<= 0: each point is in one).
    """
def capsule_volume(capsule: Capsule) -> float:
    """
    m³
    """
def fit_capsule(points: numpy.typing.ArrayLike) -> Capsule:
    """
    Tight capsule enclosing points (N, 3), m: least volume along the principal axes (capsule_fit.h). `link` is left empty.
    """
def fit_capsules(vertices: numpy.typing.ArrayLike, faces: list[list[int]], max_pieces: int = 8, tolerance: float = 0.01) -> list[Capsule]:
    """
    Capsules whose union encloses the surface (vertices (N, 3), faces: index lists) and the solid it bounds, split while a capsule reaches more than `tolerance` (m) beyond its piece, at most max_pieces (capsule_fit.h).
    """
def mesh_faces(path: str) -> list[list[int]]:
    """
    Faces of a mesh file, index lists into mesh_vertices(path) (same errors).
    """
def mesh_vertices(path: str) -> numpy.typing.NDArray[numpy.float64]:
    """
    Vertices (N, 3) of a mesh file (Collada, STL, OBJ, PLY, ... through Assimp; node transforms and units applied). ValueError if it cannot be parsed, RuntimeError if it cannot be opened.
    """
def resolve_mesh_filename(filename: str, base_directory: str, package_directories: list[str] = []) -> str:
    """
    The file a URDF mesh filename (package://, file://, relative) refers to; '' if none.
    """
