"""Humanoid robot model from URDF: floating base, kinematics, centre of mass, capsules; and the
robot file (TOML) that brings any humanoid: :func:`load_robot`.

A robot file says what neither the URDF nor the SRDF says (docs/robot_and_posture.md)::

    [robot]  # the table may also be the file's top level
    urdf = "talos_reduced.urdf"  # relative to this file, absolute, or package://pkg/...
    srdf = "talos.srdf"  # optional: group_state, disable_collisions
    reference_posture = "half_sitting"  # an SRDF group_state (optional)
    camera = "rgbd_optical_frame"
    camera_convention = "optical"  # or "body" (x forward, y left, z up; the default)
    left_sole = "left_sole_link"
    right_sole = "right_sole_link"
    sole_size = [0.2, 0.13]  # m (x, y); omitted: from the feet's collision geometry
    package_dirs = ["../share"]  # optional, for package:// names (relative to the file)
    self_collision_samples = 10000  # MoveIt-style never/always-in-contact test
    capsules_per_mesh = 8  # at most (1: one capsule a mesh); split while a capsule reaches
    capsule_tolerance = 0.01  # m or more beyond its piece of the mesh
    disable_collisions = [["a", "b"]]  # optional, besides the SRDF's
    [robot.joints]  # optional: reference values overriding the SRDF's
    head_2_joint = 0.3
    [[robot.capsules]]  # optional: explicit capsules (must enclose the meshes)
    link = "base_link"
    a = [0, 0, 0]
    b = [0, 0, 0.3]
    radius = 0.1

package:// paths in ``urdf``/``srdf`` are looked up in ``package_dirs``, ROS_PACKAGE_PATH and the
``share`` folder of packages installed with Python (example-robot-data).
"""

from __future__ import annotations

import importlib.resources
import math
import os
import site
import sys
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ._core.robot import *  # noqa: F403
from ._core.robot import Capsule, RobotFrames, RobotModel

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    import tomli as tomllib


def default_urdf_path() -> str:
    """Path of the shipped HRP-2-like URDF (humanoid_nbv/data/hrp2_like.urdf)."""
    return str(importlib.resources.files("humanoid_nbv") / "data" / "hrp2_like.urdf")


def default_robot_path() -> str:
    """Path of the shipped HRP-2-like robot file (humanoid_nbv/data/hrp2_like.toml)."""
    return str(importlib.resources.files("humanoid_nbv") / "data" / "hrp2_like.toml")


#: Keys of a robot file's [robot] table.
ROBOT_FILE_KEYS = (
    "urdf",
    "srdf",
    "reference_posture",
    "camera",
    "camera_convention",
    "left_sole",
    "right_sole",
    "sole_size",
    "package_dirs",
    "self_collision_samples",
    "capsules_per_mesh",
    "capsule_tolerance",
    "disable_collisions",
    "joints",
    "capsules",
)


class RobotFileError(ValueError):
    """A robot file that cannot be loaded; the message is one line naming file and field."""


def installed_share_dirs() -> list[Path]:
    """The share/ folders of description packages installed with Python (cmeel packages such
    as example-robot-data, and <prefix>/share), where package:// names are looked up."""
    out: list[Path] = []
    for sp in [*site.getsitepackages(), site.getusersitepackages(), *sys.path]:
        share = Path(sp) / "cmeel.prefix" / "share"
        if share.is_dir() and share not in out:
            out.append(share)
    share = Path(sys.prefix) / "share"
    if share.is_dir():
        out.append(share)
    return out


def _package_roots(extra: list[Path]) -> list[Path]:
    roots = list(extra)
    roots += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(":") if p]
    return roots + installed_share_dirs()


def _resolve(value: str, base: Path, roots: list[Path]) -> Path | None:
    if value.startswith("package://"):
        rest = value[len("package://") :].lstrip("/")
        for root in roots:
            if (root / rest).is_file():
                return root / rest
        return None
    if value.startswith("file://"):
        value = value[len("file://") :]
    p = Path(value)
    p = p if p.is_absolute() else base / p
    return p if p.is_file() else None


def _parse_srdf(path: Path, fail) -> tuple[dict[str, dict[str, str]], list[tuple[str, str]]]:
    """(group_state name → {joint: value text}, disable_collisions pairs) of an SRDF."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as error:
        fail("srdf", f"cannot parse {path}: {error}")
    states: dict[str, dict[str, str]] = {}
    for gs in root.iter("group_state"):
        name = gs.get("name")
        if name:
            states.setdefault(name, {}).update(
                {j.get("name"): j.get("value", "") for j in gs.iter("joint") if j.get("name")}
            )
    pairs = [
        (d.get("link1"), d.get("link2"))
        for d in root.iter("disable_collisions")
        if d.get("link1") and d.get("link2")
    ]
    return states, pairs


def _urdf_joints(path: Path, fail) -> tuple[set[str], set[str], set[str]]:
    """(independent movable joints, mimic joints, links) of a URDF, read with ElementTree."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as error:
        fail("urdf", f"cannot parse {path}: {error}")
    movable, mimic = set(), set()
    for j in root.iter("joint"):
        if j.get("type") in ("revolute", "continuous", "prismatic"):
            (mimic if j.find("mimic") is not None else movable).add(j.get("name"))
    links = {link.get("name") for link in root.iter("link")}
    return movable, mimic, links


def robot_table(data: Mapping[str, Any]) -> dict[str, Any]:
    """The [robot] table of a parsed robot file (or the file's top level)."""
    if "robot" in data:
        extra = set(data) - {"robot"}
        if extra:
            raise ValueError(f"unknown top-level keys {sorted(extra)} beside [robot]")
        return dict(data["robot"])
    return dict(data)


def load_robot(path: str | os.PathLike, table: Mapping[str, Any] | None = None) -> RobotModel:
    """The RobotModel of a robot file (TOML, see the module docstring), or of `table` (a
    [robot] table read elsewhere, e.g. from a parameter file; relative paths then resolve
    against `path`'s folder). A bare URDF file (.urdf) is loaded with the default frames.
    Raises RobotFileError (a ValueError) with one line naming the file and the field for any
    problem: a missing file or frame, an unknown reference posture or joint, a mesh that cannot
    be read, an explicit capsule that does not enclose its link's geometry. Nothing is
    half-loaded: the model is built whole or not at all."""
    path = Path(path)
    source = str(path)

    def fail(fieldname: str, message: str):
        raise RobotFileError(f"robot file {source}: field '{fieldname}': {message}")

    if table is None:
        if not path.is_file():
            raise RobotFileError(f"robot file {source}: not found")
        if path.suffix.lower() == ".urdf":
            try:
                return RobotModel.from_urdf_file(str(path), RobotFrames())
            except (RuntimeError, ValueError) as error:
                raise RobotFileError(str(error).replace("\n", " ")) from None
        try:
            with open(path, "rb") as f:
                table = robot_table(tomllib.load(f))
        except (tomllib.TOMLDecodeError, ValueError) as error:
            raise RobotFileError(f"robot file {source}: {error}") from None
        base = path.parent
    else:
        table = dict(table)
        base = path.parent if path.suffix else path
    unknown = sorted(set(table) - set(ROBOT_FILE_KEYS))
    if unknown:
        fail(unknown[0], f"unknown key (expected {', '.join(ROBOT_FILE_KEYS)})")

    def get(key: str, kind, default=None, required: bool = False):
        if key not in table:
            if required:
                fail(key, "missing")
            return default
        v = table[key]
        if not isinstance(v, kind) or isinstance(v, bool) and kind is not bool:
            fail(key, f"expected {getattr(kind, '__name__', kind)}, got {v!r}")
        return v

    dirs = [base / d for d in get("package_dirs", list, [])]
    roots = _package_roots(dirs)
    urdf_value = get("urdf", str, required=True)
    urdf = _resolve(urdf_value, base, roots)
    if urdf is None:
        fail("urdf", f"file '{urdf_value}' not found")
    movable, mimic, links = _urdf_joints(urdf, fail)

    frames = RobotFrames()
    frames.package_directories = [str(d) for d in dirs]
    frames.camera = get("camera", str, required=True)
    frames.camera_convention = get("camera_convention", str, "body")
    if frames.camera_convention not in ("body", "optical"):
        fail("camera_convention", f"must be 'body' or 'optical', got '{frames.camera_convention}'")
    frames.left_sole = get("left_sole", str, required=True)
    frames.right_sole = get("right_sole", str, required=True)
    for key in ("camera", "left_sole", "right_sole"):
        if table[key] not in links:
            fail(key, f"'{table[key]}' is not a link of {urdf}")
    size = get("sole_size", list)
    if size is None:
        frames.sole_length = frames.sole_width = 0.0  # derived from the feet's geometry
    else:
        if len(size) != 2 or not all(
            isinstance(v, (int, float)) and math.isfinite(v) and v > 0 for v in size
        ):
            fail("sole_size", f"expected [length, width] > 0 in m, got {size!r}")
        frames.sole_length, frames.sole_width = float(size[0]), float(size[1])
    samples = get("self_collision_samples", int, 10000)
    if samples < 0:
        fail("self_collision_samples", f"must be >= 0, got {samples}")
    frames.self_collision_samples = samples
    pieces = get("capsules_per_mesh", int, frames.max_capsules_per_mesh)
    if pieces < 1:
        fail("capsules_per_mesh", f"must be >= 1, got {pieces}")
    frames.max_capsules_per_mesh = pieces
    tol = get("capsule_tolerance", (int, float), frames.capsule_tolerance)
    if not (math.isfinite(tol) and tol > 0.0):
        fail("capsule_tolerance", f"must be > 0 m, got {tol}")
    frames.capsule_tolerance = float(tol)

    pairs: list[tuple[str, str]] = []
    reference: dict[str, float] = {}
    srdf_value = get("srdf", str)
    states: dict[str, dict[str, str]] = {}
    if srdf_value is not None:
        srdf = _resolve(srdf_value, base, roots)
        if srdf is None:
            fail("srdf", f"file '{srdf_value}' not found")
        states, pairs = _parse_srdf(srdf, fail)
    posture_name = get("reference_posture", str)
    if posture_name is not None:
        if posture_name not in states:
            where = f"the SRDF's group_states ({', '.join(sorted(states)) or 'none'})"
            fail("reference_posture", f"'{posture_name}' is not one of {where}")
        for joint, text in states[posture_name].items():
            if joint not in movable:  # the root joint, fixed joints, mimic joints
                continue
            try:
                reference[joint] = float(text)
            except ValueError:
                fail("reference_posture", f"joint '{joint}' has a non-numeric value '{text}'")
    for joint, value in get("joints", dict, {}).items():
        if joint not in movable:
            why = "a mimic joint (give its master)" if joint in mimic else "not a movable joint"
            fail(f"joints.{joint}", f"{why} of {urdf}")
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            fail(f"joints.{joint}", f"expected a finite number, got {value!r}")
        reference[joint] = float(value)
    frames.reference_posture = reference
    for pair in get("disable_collisions", list, []):
        if not (
            isinstance(pair, list) and len(pair) == 2 and all(isinstance(x, str) for x in pair)
        ):
            fail("disable_collisions", f"expected [link, link] pairs, got {pair!r}")
        pairs.append((pair[0], pair[1]))
    known = [(a, b) for a, b in pairs if a in links and b in links]
    frames.excluded_pairs = known
    capsules = []
    for k, c in enumerate(get("capsules", list, [])):
        name = f"capsules[{k}]"
        if not isinstance(c, dict) or set(c) != {"link", "a", "b", "radius"}:
            fail(name, "expected a table with link, a, b, radius")
        if c["link"] not in links:
            fail(name, f"link '{c['link']}' is not a link of {urdf}")
        try:
            capsules.append(Capsule(c["link"], c["a"], c["b"], float(c["radius"])))
        except (TypeError, ValueError) as error:
            fail(name, str(error))
    frames.capsules = capsules
    try:
        return RobotModel.from_urdf_file(str(urdf), frames)
    except (RuntimeError, ValueError) as error:
        message = str(error).replace("\n", " ")
        fieldname = "urdf"
        if "collision mesh" in message:
            fieldname = "urdf (collision mesh)"
        if "do not enclose" in message:
            fieldname = "capsules"
        if "sole size" in message:
            fieldname = "sole_size"
        if "reference posture" in message:
            fieldname = "reference_posture"
        fail(fieldname, message)
    raise AssertionError("unreachable")  # pragma: no cover
