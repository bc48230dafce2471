"""
Occupancy grid over the region of interest, planning snapshots, distance field.
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['DistanceField', 'GridSnapshot', 'VoxelState']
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
    def __init__(self, origin: numpy.typing.ArrayLike, resolution: float, states: typing.Any) -> None:
        """
        origin (3,) m, resolution r (m), states (nx, ny, nz) of 0 free / 1 unknown / 2 occupied (copied).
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
    def origin(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Min corner (3,), m.
        """
    @property
    def resolution(self) -> float:
        """
        Voxel edge, m.
        """
    @property
    def states(self) -> numpy.ndarray:
        """
        (nx, ny, nz) uint8 view of the states (zero-copy; writes change the snapshot).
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
