"""Whole-body posture generator (Ipopt): the head camera reaches a desired camera pose."""

from ._core.posture import *  # noqa: F403
