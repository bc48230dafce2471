"""The progress bar class of the package's long calls (modeling runs, studies)."""

from __future__ import annotations

from typing import Any


def tqdm_class() -> Any:
    """tqdm's notebook bar where ipywidgets is installed (tqdm.auto would warn "IProgress not
    found" without it), else the text bar."""
    try:
        import ipywidgets  # noqa: F401
        from tqdm.auto import tqdm
    except ImportError:
        from tqdm import tqdm
    return tqdm
