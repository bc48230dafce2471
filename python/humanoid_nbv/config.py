"""What determines a modeling run: RunConfig, parameter files, presets, building the pieces.

The option types are the C++ ones, each driven by its field table (cpp/humanoid_nbv/core/
options.h): their defaults are the C++ member initialisers, and there is no second list of
fields or defaults here. A parameter file (JSON or TOML) holds the sections of
:data:`SECTIONS`; a preset is a parameter file shipped in ``humanoid_nbv/data/presets``
(``humanoid-nbv model --preset house``). docs/configuration.md lists every field.

A new section is one C++ table and one entry of :data:`SECTIONS`.
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._core.grid import ObservableOptions
from ._core.modeling import ModelingOptions, ModelingSession
from ._core.nbv import NbvParameters
from ._core.posture import PostureOptions
from ._core.registration import RegistrationOptions
from ._core.sensor import StereoCamera
from .scene_sizing import auto_resolution, scene_warnings

#: Parameter-file section → the option type whose field table defines it. "scene" (known
#: obstacles) is not an option type: see RunConfig.obstacles.
SECTIONS: dict[str, type] = {
    "modeling": ModelingOptions,
    "nbv": NbvParameters,
    "posture": PostureOptions,
    "observable": ObservableOptions,
    "camera": StereoCamera,
    "registration": RegistrationOptions,
}
#: "robot" is a robot file's [robot] table (humanoid_nbv.robot.load_robot).
FILE_SECTIONS = (*SECTIONS, "scene", "robot")

PRESETS = Path(__file__).resolve().parent / "data" / "presets"

_LOG = logging.getLogger("humanoid_nbv.config")

#: Keys of a parameter file's [scene] section.
SCENE_KEYS = ("obstacles", "scale", "up_axis")


@dataclass
class RunConfig:
    """Everything that determines a run (the log's "config" section).

    The option sections hold only the fields that differ from the C++ defaults (any subset of
    each type's fields); :meth:`to_dict` gives every field.
    """

    scene: str = "house"
    robot_urdf: str | None = None  # a robot file (.toml) or URDF; None: the shipped HRP-2-like
    #: A [robot] table (robot.load_robot) from the file robot_source (paths relative to it).
    robot: dict[str, Any] = field(default_factory=dict)
    robot_source: str | None = None
    camera_frame: str | None = None
    left_sole: str | None = None
    right_sole: str | None = None
    seed: int = 1
    modeling: dict[str, Any] = field(default_factory=dict)
    nbv: dict[str, Any] = field(default_factory=dict)
    posture: dict[str, Any] = field(default_factory=dict)
    observable: dict[str, Any] = field(default_factory=dict)
    camera: dict[str, Any] = field(default_factory=dict)
    #: Odometry drift and landmark registration (issue 17; RegistrationOptions; off by default).
    registration: dict[str, Any] = field(default_factory=dict)
    #: Extra known obstacles: dicts with min (3,), max (3,) (m), occludes_view, name.
    obstacles: list[dict[str, Any]] = field(default_factory=list)
    #: A mesh file's scale (e.g. 0.001 for millimetres) and up axis (scene.UP_AXES); the
    #: built-in scenes take neither.
    scale: float = 1.0
    up_axis: str = "z"
    pictures: bool = True

    def options(self, section: str) -> Any:
        """The validated option object of one section (ValueError naming a bad field).
        modeling.resolution = "auto" becomes auto_resolution() of the scene."""
        values = dict(getattr(self, section))
        if section == "modeling":
            values["seed"] = int(self.seed)
            if values.get("resolution") == "auto":
                values["resolution"] = self.auto_resolution()
        return SECTIONS[section].from_dict(values)

    def auto_resolution(self) -> float:
        """The resolution of ``resolution = "auto"`` for this config's scene
        (:func:`auto_resolution` of its object bounds and the ROI margin)."""
        margin = self.modeling.get("roi_margin", ModelingOptions().roi_margin)
        key = (self.scene, float(self.scale), self.up_axis, float(margin))
        cached = getattr(self, "_auto", None)
        if cached is None or cached[0] != key:
            lo, hi = make_scene(
                self.scene, (), scale=self.scale, up_axis=self.up_axis
            ).object_bounds()
            cached = (key, auto_resolution(lo, hi, float(margin)))
            object.__setattr__(self, "_auto", cached)
        return cached[1]

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "scene": self.scene,
            "robot_urdf": self.robot_urdf,
            "robot": dict(self.robot),
            "robot_source": self.robot_source,
            "camera_frame": self.camera_frame,
            "left_sole": self.left_sole,
            "right_sole": self.right_sole,
            "seed": self.seed,
            "scale": float(self.scale),
            "up_axis": self.up_axis,
            "resolution_auto": self.modeling.get("resolution") == "auto",
        }
        for section in SECTIONS:
            out[section] = self.options(section).to_dict()
        out["obstacles"] = [dict(o) for o in self.obstacles]
        return out


# --------------------------------------------------------------------------------------------
# Parameter files and presets


def load_parameter_file(path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Read a JSON (.json) or TOML (.toml) parameter file.

    Sections (all optional): ``modeling``, ``nbv``, ``posture``, ``observable``, ``camera``,
    ``registration`` (the fields of ModelingOptions, NbvParameters, PostureOptions,
    ObservableOptions, StereoCamera and RegistrationOptions: docs/configuration.md), ``scene``
    (``obstacles``: a list of tables with ``min``, ``max`` (m), ``occludes_view`` (default
    false) and ``name``: known obstacles added to the scene), ``robot`` (a robot file's [robot]
    table, humanoid_nbv.robot.load_robot; its paths are relative to the parameter file).
    Unknown sections raise ValueError naming them; unknown keys do when the configuration is
    built.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"parameter file not found: {p}")
    text = p.read_text(encoding="utf-8")
    suffix = p.suffix.lower()
    if suffix not in (".toml", ".json"):
        raise ValueError(f"parameter file {p} must end in .json or .toml")
    try:
        if suffix == ".toml":
            import tomllib

            data = tomllib.loads(text)
        else:
            data = json.loads(text)
    except ValueError as error:  # json.JSONDecodeError and tomllib.TOMLDecodeError
        raise ValueError(f"cannot parse parameter file {p}: {error}".replace("\n", " ")) from None
    if not isinstance(data, dict):
        raise ValueError(f"parameter file {p} must hold a table/object of sections")
    for key, value in data.items():
        if key not in FILE_SECTIONS:
            raise ValueError(
                f"unknown section '{key}' in {p} (expected {', '.join(FILE_SECTIONS)})"
            )
        if not isinstance(value, dict):
            raise ValueError(f"section '{key}' in {p} must be a table/object")
    return {k: dict(data.get(k, {})) for k in FILE_SECTIONS}


def preset_names() -> list[str]:
    """The presets shipped with the package (data/presets/*.toml)."""
    return sorted(p.stem for p in PRESETS.glob("*.toml"))


def preset_path(name: str) -> Path:
    path = PRESETS / f"{name}.toml"
    if not path.is_file():
        raise ValueError(f"unknown preset '{name}' (presets: {', '.join(preset_names())})")
    return path


def load_preset(name: str) -> dict[str, dict[str, Any]]:
    """A shipped preset's sections, as load_parameter_file gives them."""
    return load_parameter_file(preset_path(name))


def merge_parameters(
    base: Mapping[str, Mapping[str, Any]], override: Mapping[str, Mapping[str, Any]]
) -> dict[str, dict[str, Any]]:
    """Section by section, the keys of `override` over those of `base` (a preset, then a file)."""
    out = {k: dict(v) for k, v in base.items()}
    for section, values in override.items():
        out.setdefault(section, {}).update(values)
    return out


def config_from_parameters(parameters: Mapping[str, Mapping[str, Any]], **fields: Any) -> RunConfig:
    """A RunConfig from parameter-file sections (and RunConfig fields by keyword)."""
    scene = dict(parameters.get("scene", {}))
    unknown = set(scene) - set(SCENE_KEYS)
    if unknown:
        raise ValueError(
            f"unknown key(s) in section 'scene': {', '.join(sorted(unknown))} "
            f"(expected {', '.join(SCENE_KEYS)})"
        )
    sections = {s: dict(parameters.get(s, {})) for s in SECTIONS}
    fields.setdefault("robot", dict(parameters.get("robot", {})))
    for key in ("scale", "up_axis"):
        if key in scene and fields.get(key) is None:
            fields[key] = scene[key]
    fields = {k: v for k, v in fields.items() if not (k in ("scale", "up_axis") and v is None)}
    return RunConfig(**sections, obstacles=list(scene.get("obstacles", [])), **fields)


# --------------------------------------------------------------------------------------------
# Building the pieces from a configuration (every error is a ValueError/OSError with one line)


def _obstacle(d: Mapping[str, Any]):
    from .core import ObstacleBox

    unknown = set(d) - {"min", "max", "occludes_view", "name"}
    if unknown or "min" not in d or "max" not in d:
        raise ValueError(
            f"an obstacle needs min and max (m), optionally occludes_view and name; got {dict(d)}"
        )
    return ObstacleBox(
        d["min"], d["max"], bool(d.get("occludes_view", False)), str(d.get("name", "obstacle"))
    )


def is_mesh_file(spec: str) -> bool:
    """Whether a scene spec names a mesh file (not a built-in scene)."""
    from .scene import builtin_scene_names

    return spec not in builtin_scene_names() and (
        any(sep in spec for sep in ("/", os.sep)) or bool(Path(spec).suffix)
    )


def make_scene(spec: str, obstacles=(), *, scale: float = 1.0, up_axis: str = "z"):
    """A built-in scene by name, or a Scene from a mesh file (OBJ/PLY/STL) scaled by `scale`,
    turned so that its `up_axis` is +z and placed on the ground, with extra obstacles (dicts,
    see RunConfig.obstacles)."""
    from .scene import Scene, builtin_scene, builtin_scene_names, scene_from_mesh

    extra = [_obstacle(o) for o in obstacles]
    if spec in builtin_scene_names():
        if float(scale) != 1.0 or up_axis != "z":
            raise ValueError(
                f"scale and up_axis apply to mesh files; the built-in scene '{spec}' takes "
                f"neither (got scale {scale}, up_axis {up_axis!r})"
            )
        base = builtin_scene(spec)
    elif is_mesh_file(spec):
        base = scene_from_mesh(spec, place_on_ground=True, scale=float(scale), up_axis=up_axis)
    else:
        base = None
    if base is not None:
        if not extra:
            return base
        return Scene(base.name, base.object, list(base.obstacles) + extra)
    raise ValueError(
        f"unknown scene '{spec}': give a built-in name ({', '.join(builtin_scene_names())}) "
        "or a mesh file path (.obj, .ply, .stl)"
    )


def make_robot(config: RunConfig):
    """The robot of a configuration: a [robot] table, a robot file (.toml) or a URDF given as
    robot_urdf (with optional frame names), or the shipped HRP-2-like robot."""
    from .robot import RobotFrames, RobotModel, load_robot

    frame_flags = config.camera_frame or config.left_sole or config.right_sole
    if config.robot:
        if config.robot_urdf is not None:
            raise ValueError("give the robot either as --robot or as a [robot] section, not both")
        if frame_flags:
            raise ValueError("--camera-frame/--left-sole/--right-sole go with a URDF, not [robot]")
        return load_robot(config.robot_source or ".", config.robot)
    if config.robot_urdf is None:
        if frame_flags:
            raise ValueError("--camera-frame/--left-sole/--right-sole need --robot URDF")
        return RobotModel.hrp2_default()
    path = Path(config.robot_urdf)
    if not path.is_file():
        raise FileNotFoundError(f"robot file not found: {path}")
    if path.suffix.lower() == ".toml":
        if frame_flags:
            raise ValueError(
                "--camera-frame/--left-sole/--right-sole go with a URDF; a robot file names "
                "its frames itself"
            )
        return load_robot(path)
    frames = RobotFrames()
    if config.camera_frame:
        frames.camera = config.camera_frame
    if config.left_sole:
        frames.left_sole = config.left_sole
    if config.right_sole:
        frames.right_sole = config.right_sole
    try:
        return RobotModel.from_urdf_file(str(path), frames)
    except RuntimeError as error:
        raise ValueError(str(error)) from None


def make_camera(values: Mapping[str, Any]) -> StereoCamera:
    """The stereo camera of a "camera" section (StereoCamera fields; defaults: HRP-2's head)."""
    return StereoCamera.from_dict(dict(values))


def build_session(config: RunConfig) -> ModelingSession:
    """The ModelingSession of a configuration (ValueError/OSError on bad input). Logs the
    resolution that "auto" chose and the scene_warnings() (logger humanoid_nbv.config)."""
    scene = make_scene(config.scene, config.obstacles, scale=config.scale, up_axis=config.up_axis)
    robot = make_robot(config)
    modeling = config.options("modeling")
    if config.modeling.get("resolution") == "auto":
        lo, hi = scene.object_bounds()
        _LOG.info(
            "resolution auto: %g m (the object's largest extent %.3g m spans %.0f voxels)",
            modeling.resolution,
            max(float(h - a) for a, h in zip(lo, hi)),
            max(float(h - a) for a, h in zip(lo, hi)) / modeling.resolution,
        )
    for warning in scene_warnings(scene, modeling.resolution, is_mesh_file(config.scene)):
        _LOG.warning("scene %s: %s", config.scene, warning)
    return ModelingSession(
        scene,
        robot,
        config.options("camera"),
        config.options("nbv"),
        config.options("posture"),
        modeling,
        config.options("registration"),
    )
