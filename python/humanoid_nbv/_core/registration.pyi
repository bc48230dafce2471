"""
Odometry drift and landmark registration (issue 17, docs/design.md §10): the believed pose drifts from the true one; landmarks seen again register each view (RANSAC + Umeyama) before it is carved.
"""
from __future__ import annotations
import humanoid_nbv._core.core
import humanoid_nbv._core.grid
import humanoid_nbv._core.sensor
import numpy
import numpy.typing
import typing
__all__: list[str] = ['FeatureLandmark', 'LandmarkTrack', 'ModelQuality', 'RegistrationOptions', 'RegistrationRecord', 'RegistrationState', 'RigidFit', 'drift_increment', 'head_noise', 'model_quality', 'ransac_rigid', 'transform_cloud']
class RegistrationOptions:
    """
    Odometry drift and landmark registration (issue 17): the believed pose drifts from the true one with the distance walked and the turn between views; landmarks seen again register each view. Off by default.
    
    RegistrationOptions(**fields): every field by keyword (validated); fields: drift, drift_position_per_metre, drift_position_per_radian, drift_yaw_per_metre, drift_yaw_per_radian, head_position_sigma, head_angle_sigma, register_views, disparity_sigma, pixel_sigma, false_match_fraction, ransac_iterations, inlier_threshold, min_inliers, min_inlier_landmarks, landmarks, feature_detector, max_features, epipolar_tolerance, match_ratio, landmark_feature_radius, features_per_landmark, texture_seed, texture_cell. to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every field; see docs/configuration.md (section [registration]).
    """
    __hash__: typing.ClassVar[None] = None
    section: typing.ClassVar[str] = 'registration'
    @staticmethod
    def fields() -> list:
        """
        The field table: name, kind, unit, range, choices, default, doc (table order).
        """
    @staticmethod
    def from_dict(values: dict) -> RegistrationOptions:
        """
        From a dict of fields (missing keys: defaults), validated.
        """
    @staticmethod
    def from_toml(text: str) -> RegistrationOptions:
        """
        From TOML text (its [section] table, or top-level keys).
        """
    def __copy__(self) -> RegistrationOptions:
        ...
    def __deepcopy__(self, memo: typing.Any) -> RegistrationOptions:
        ...
    def __eq__(self, arg0: RegistrationOptions) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Defaults, with any field given by keyword (validated).
        """
    def __ne__(self, arg0: RegistrationOptions) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> RegistrationOptions:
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
    def active(self) -> bool:
        """
        drift or register_views on: the session runs the stage
        """
    @property
    def disparity_sigma(self) -> float:
        """
        Landmark re-detection: disparity error (σ); depth error Z²/(f·b)·σ. Unit: px. Range: ≥ 0. Default: 0.1.
        """
    @disparity_sigma.setter
    def disparity_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def drift(self) -> bool:
        """
        Simulate odometry drift: the sensor captures from the true pose, the map integrates at the believed pose (or the registered one). Default: False.
        """
    @drift.setter
    def drift(self, arg1: typing.Any) -> None:
        ...
    @property
    def drift_position_per_metre(self) -> float:
        """
        Position error (σ, per horizontal axis of the heading frame) per metre walked. Unit: m/m. Range: ≥ 0. Default: 0.03.
        """
    @drift_position_per_metre.setter
    def drift_position_per_metre(self, arg1: typing.Any) -> None:
        ...
    @property
    def drift_position_per_radian(self) -> float:
        """
        Position error (σ) per radian turned. Unit: m/rad. Range: ≥ 0. Default: 0.01.
        """
    @drift_position_per_radian.setter
    def drift_position_per_radian(self, arg1: typing.Any) -> None:
        ...
    @property
    def drift_yaw_per_metre(self) -> float:
        """
        Yaw error (σ) per metre walked. Unit: rad/m. Range: ≥ 0. Default: 0.01.
        """
    @drift_yaw_per_metre.setter
    def drift_yaw_per_metre(self, arg1: typing.Any) -> None:
        ...
    @property
    def drift_yaw_per_radian(self) -> float:
        """
        Yaw error (σ) per radian turned. Unit: rad/rad. Range: ≥ 0. Default: 0.03.
        """
    @drift_yaw_per_radian.setter
    def drift_yaw_per_radian(self, arg1: typing.Any) -> None:
        ...
    @property
    def epipolar_tolerance(self) -> float:
        """
        Feature path: row difference allowed between a left and a right feature (the renders are a rectified pair). Unit: px. Range: ≥ 0. Default: 1.5.
        """
    @epipolar_tolerance.setter
    def epipolar_tolerance(self, arg1: typing.Any) -> None:
        ...
    @property
    def false_match_fraction(self) -> float:
        """
        Share of detections matched to a wrong landmark. Range: in [0, 1]. Default: 0.1.
        """
    @false_match_fraction.setter
    def false_match_fraction(self, arg1: typing.Any) -> None:
        ...
    @property
    def feature_detector(self) -> str:
        """
        Feature path: OpenCV's detector and descriptor (ORB: Hamming distance; SIFT: Euclidean). Default: 'orb'.
        """
    @feature_detector.setter
    def feature_detector(self, arg1: typing.Any) -> None:
        ...
    @property
    def features_per_landmark(self) -> int:
        """
        Feature path: features kept per landmark at most (the nearest to its point). Range: in [1, 1000]. Default: 8.
        """
    @features_per_landmark.setter
    def features_per_landmark(self, arg1: typing.Any) -> None:
        ...
    @property
    def head_angle_sigma(self) -> float:
        """
        Head pose noise of each view, per Euler angle, not accumulated. Unit: rad. Range: ≥ 0. Default: 0.003.
        """
    @head_angle_sigma.setter
    def head_angle_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def head_position_sigma(self) -> float:
        """
        Head pose noise of each view (camera against body), per axis, not accumulated. Unit: m. Range: ≥ 0. Default: 0.002.
        """
    @head_position_sigma.setter
    def head_position_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def inlier_threshold(self) -> float:
        """
        A match is an inlier when its landmark lies within this of the fitted pose's measurement. Unit: m. Range: > 0. Default: 0.1.
        """
    @inlier_threshold.setter
    def inlier_threshold(self, arg1: typing.Any) -> None:
        ...
    @property
    def landmark_feature_radius(self) -> float:
        """
        Feature path: a feature of the view that picks a landmark is kept for it when its map point lies within this distance of the landmark's point. Unit: m. Range: > 0. Default: 0.15.
        """
    @landmark_feature_radius.setter
    def landmark_feature_radius(self, arg1: typing.Any) -> None:
        ...
    @property
    def landmarks(self) -> str:
        """
        Landmark measurements: the synthetic re-detection (fast), or features (ORB / SIFT) found in textured stereo renders of the object, triangulated and matched by descriptor to the features kept at the map's landmarks. Default: 'synthetic'.
        """
    @landmarks.setter
    def landmarks(self, arg1: typing.Any) -> None:
        ...
    @property
    def match_ratio(self) -> float:
        """
        Feature path: Lowe's ratio test (best distance < ratio · second best), left/right and against the map's features. Range: in [0.01, 1]. Default: 0.8.
        """
    @match_ratio.setter
    def match_ratio(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_features(self) -> int:
        """
        Feature path: features detected per image at most. Range: in [1, 100000]. Default: 1000.
        """
    @max_features.setter
    def max_features(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_inlier_landmarks(self) -> int:
        """
        Distinct landmarks the inliers must lie on for a registration to succeed (inliers on one or two landmarks barely constrain the rotation). Range: in [1, 100000]. Default: 3.
        """
    @min_inlier_landmarks.setter
    def min_inlier_landmarks(self, arg1: typing.Any) -> None:
        ...
    @property
    def min_inliers(self) -> int:
        """
        Inliers needed for a registration to succeed (minimum sample: 3). Range: in [3, 100000]. Default: 6.
        """
    @min_inliers.setter
    def min_inliers(self, arg1: typing.Any) -> None:
        ...
    @property
    def pixel_sigma(self) -> float:
        """
        Landmark re-detection: image position error (σ); lateral error Z/f·σ. Unit: px. Range: ≥ 0. Default: 0.3.
        """
    @pixel_sigma.setter
    def pixel_sigma(self, arg1: typing.Any) -> None:
        ...
    @property
    def ransac_iterations(self) -> int:
        """
        RANSAC samples of 3 matches. Range: in [1, 100000]. Default: 200.
        """
    @ransac_iterations.setter
    def ransac_iterations(self, arg1: typing.Any) -> None:
        ...
    @property
    def register_views(self) -> bool:
        """
        Register each view to the landmarks seen before (RANSAC + Umeyama) and carve at the registered pose; a failed registration keeps the believed pose. Default: False.
        """
    @register_views.setter
    def register_views(self, arg1: typing.Any) -> None:
        ...
    @property
    def texture_cell(self) -> float:
        """
        Feature path: edge of the procedural texture's coarse cubes (fine ones: 0.4 of it). Unit: m. Range: in [0.001, 10]. Default: 0.03.
        """
    @texture_cell.setter
    def texture_cell(self, arg1: typing.Any) -> None:
        ...
    @property
    def texture_seed(self) -> int:
        """
        Feature path: seed of the object's procedural texture. Range: in [0, 2147483647]. Default: 1.
        """
    @texture_seed.setter
    def texture_seed(self, arg1: typing.Any) -> None:
        ...
class RigidFit:
    """
    Result of ransac_rigid: dst ≈ transform · src.
    """
    @property
    def inlier(self) -> list[bool]:
        """
        per match
        """
    @property
    def inliers(self) -> int:
        ...
    @property
    def matches(self) -> int:
        ...
    @property
    def reason(self) -> str:
        """
        why it failed ('' on success)
        """
    @property
    def rms(self) -> float:
        """
        m, over the inliers
        """
    @property
    def success(self) -> bool:
        ...
    @property
    def transform(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4, 4) rigid transform (identity when no fit)
        """
class LandmarkTrack:
    """
    A landmark's precise position in the map and, for the simulation, in the true world (registration/landmark_tracks.h).
    """
    def __init__(self, id: int, map_point: numpy.typing.ArrayLike, true_point: numpy.typing.ArrayLike, true_normal: numpy.typing.ArrayLike, min_pixels: float) -> None:
        ...
    @property
    def id(self) -> int:
        ...
    @property
    def map_point(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) map frame, m
        """
    @property
    def min_pixels(self) -> float:
        """
        pmin_i
        """
    @property
    def true_normal(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) unit, true world frame
        """
    @property
    def true_point(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) true world frame, m
        """
class FeatureLandmark:
    """
    A feature kept at a landmark (the feature path): its map point, true point (simulation) and descriptor (registration/view_registration.h).
    """
    def __init__(self, track: int, map_point: numpy.typing.ArrayLike, true_point: numpy.typing.ArrayLike, descriptor: bytes) -> None:
        ...
    @property
    def descriptor(self) -> bytes:
        """
        32 (ORB) or 128 (SIFT) bytes
        """
    @property
    def map_point(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) map frame, m
        """
    @property
    def track(self) -> int:
        """
        index of its landmark's track
        """
    @property
    def true_point(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (3,) true world frame, m
        """
class RegistrationState:
    """
    What the registration stage carries between views.
    """
    def __init__(self) -> None:
        ...
    @property
    def features(self) -> list[FeatureLandmark]:
        """
        FeatureLandmark list (the feature path; empty otherwise)
        """
    @features.setter
    def features(self, arg1: list[FeatureLandmark]) -> None:
        ...
    @property
    def last_believed(self) -> humanoid_nbv._core.core.CameraPose | None:
        """
        the last view's believed (or registered) camera pose; None before view 0
        """
    @last_believed.setter
    def last_believed(self, arg1: humanoid_nbv._core.core.CameraPose | None) -> None:
        ...
    @property
    def odometry_error(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (4, 4) E: true world → map (registration/odometry.h)
        """
    @odometry_error.setter
    def odometry_error(self, arg1: typing.Any) -> None:
        ...
    @property
    def tracks(self) -> list[LandmarkTrack]:
        """
        LandmarkTrack per landmark
        """
    @tracks.setter
    def tracks(self, arg1: list[LandmarkTrack]) -> None:
        ...
class RegistrationRecord:
    """
    One view's drift and registration (the run log's 'registration').
    """
    def __init__(self) -> None:
        ...
    @property
    def active(self) -> bool:
        ...
    @property
    def angle_error(self) -> float:
        """
        rad, corrected vs true
        """
    @property
    def attempted(self) -> bool:
        ...
    @property
    def believed_angle_error(self) -> float:
        """
        rad
        """
    @property
    def believed_pose(self) -> humanoid_nbv._core.core.CameraPose:
        """
        the robot's belief before registration (FK of q in its map)
        """
    @property
    def believed_position_error(self) -> float:
        """
        m
        """
    @property
    def candidates(self) -> int:
        """
        landmark tracks before it
        """
    @property
    def corrected_pose(self) -> humanoid_nbv._core.core.CameraPose:
        """
        the pose the view was carved at (registered, or believed)
        """
    @property
    def false_inliers(self) -> int:
        ...
    @property
    def false_matches(self) -> int:
        ...
    @property
    def inlier_landmarks(self) -> int:
        """
        distinct landmark tracks among the inliers
        """
    @property
    def inliers(self) -> int:
        ...
    @property
    def keypoints(self) -> int:
        """
        feature path: features detected in the left image
        """
    @property
    def map_features(self) -> int:
        """
        feature path: features kept at the map's landmarks before this view
        """
    @property
    def matches(self) -> int:
        ...
    @property
    def occupied_far_from_surface(self) -> int:
        ...
    @property
    def occupied_off_surface(self) -> int:
        ...
    @property
    def position_error(self) -> float:
        """
        m, corrected vs true
        """
    @property
    def reason(self) -> str:
        ...
    @property
    def residual(self) -> float:
        """
        m, RMS over the inliers
        """
    @property
    def stereo_features(self) -> int:
        """
        feature path: features matched left/right and triangulated
        """
    @property
    def success(self) -> bool:
        ...
    @property
    def surface_occupied(self) -> int:
        ...
    @property
    def true_pose(self) -> humanoid_nbv._core.core.CameraPose:
        """
        the pose the sensor captured from
        """
    @property
    def turned(self) -> float:
        """
        rad since the last view
        """
    @property
    def walked(self) -> float:
        """
        m since the last view
        """
class ModelQuality:
    """
    A map against the ground truth.
    """
    @property
    def occupied_far_from_surface(self) -> int:
        """
        ... nor any of their 26 neighbours
        """
    @property
    def occupied_off_surface(self) -> int:
        """
        occupied voxels the true mesh does not intersect
        """
    @property
    def occupied_voxels(self) -> int:
        ...
    @property
    def surface_occupied(self) -> int:
        ...
    @property
    def surface_voxels(self) -> int:
        ...
def drift_increment(options: RegistrationOptions, from_pose: humanoid_nbv._core.core.CameraPose, to_pose: humanoid_nbv._core.core.CameraPose, pivot: numpy.typing.ArrayLike, seed: int) -> numpy.typing.NDArray[numpy.float64]:
    """
    (4, 4) world-frame increment W of the odometry error for a move between two believed camera poses, rotating about the vertical through pivot (3,) (registration/odometry.h).
    """
def head_noise(options: RegistrationOptions, seed: int) -> numpy.typing.NDArray[numpy.float64]:
    """
    (4, 4) head pose noise H of one view (camera frame).
    """
def model_quality(truth: humanoid_nbv._core.grid.SurfaceGroundTruth, snapshot: humanoid_nbv._core.grid.GridSnapshot) -> ModelQuality:
    """
    Surface voxels occupied and occupied voxels off the true surface (registration/model_quality.h).
    """
def ransac_rigid(src: typing.Any, dst: typing.Any, iterations: int = 200, inlier_threshold: float = 0.1, min_inliers: int = 6, seed: int = 0) -> RigidFit:
    """
    RANSAC around Eigen's umeyama: the rigid transform mapping src (N, 3) onto dst (N, 3) (m), minimum sample 3, inliers within inlier_threshold (m) (registration/rigid_ransac.h).
    """
def transform_cloud(cloud: humanoid_nbv._core.sensor.PointCloud, transform: typing.Any) -> humanoid_nbv._core.sensor.PointCloud:
    """
    The cloud (points, normals, free-ray ends, origin, view rotation) moved by a (4, 4) rigid transform.
    """
