"""
humanoid_nbv compiled engine (one submodule per pipeline stage)
"""
from __future__ import annotations
from . import core
from . import scene
from . import sensor
from . import grid
from . import render
from . import nbv
from . import robot
from . import posture
from . import registration
from . import modeling
__all__: list[str] = ['core', 'grid', 'modeling', 'nbv', 'posture', 'registration', 'render', 'robot', 'scene', 'sensor']
__pybind11_version__: tuple[int, int, int]
__version__: str = '0.1.0'
