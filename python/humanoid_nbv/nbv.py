"""Next-best-view step: the evaluation function f_e (eq. 1-13), the NEWUOA search (§II-E),
comparison methods and landscapes (Fig. 2-3)."""

from ._core.nbv import *  # noqa: F403
