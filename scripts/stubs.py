"""Generate the committed type stubs of humanoid_nbv._core (python/humanoid_nbv/_core/*.pyi).

    python scripts/stubs.py            # rewrite the committed stubs from the built module
    python scripts/stubs.py --check    # exit 1 if they are out of date (tests/python/test_stubs.py)

The module must be importable (pip install . or PYTHONPATH=build/<preset>/python). Array types
are normalised so that the stubs do not depend on the pybind11 version that built the module
(Debian 12 and 13 ship different ones): every numpy array becomes numpy.typing.NDArray[...].
"""

from __future__ import annotations

import argparse
import difflib
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
COMMITTED = REPO / "python" / "humanoid_nbv" / "_core"

_EIGEN_OLD = re.compile(r"numpy\.ndarray\[(numpy\.\w+)\[[^\]]*\](?:, flags\.\w+)*\]")
_EIGEN_NEW = re.compile(
    r"typing\.Annotated\[numpy\.typing\.(?:NDArray|ArrayLike)\[(numpy\.\w+)\][^\]]*\]"
)
_NDARRAY = re.compile(r"numpy\.ndarray\[(numpy\.\w+)\]")


def normalise(text: str) -> str:
    text = _EIGEN_OLD.sub(r"numpy.typing.NDArray[\1]", text)
    text = _EIGEN_NEW.sub(r"numpy.typing.NDArray[\1]", text)
    text = _NDARRAY.sub(r"numpy.typing.NDArray[\1]", text)
    text = re.sub(
        r"^__pybind11_version__: .*\n",
        "__pybind11_version__: tuple[int, int, int]\n",
        text,
        flags=re.M,
    )
    if "numpy.typing." in text and "import numpy.typing\n" not in text:
        text = text.replace("import numpy\n", "import numpy\nimport numpy.typing\n", 1)
    return text


def generate(out_dir: Path) -> dict[str, str]:
    """Stub texts by file name ({'__init__.pyi': ..., 'core.pyi': ...})."""
    subprocess.run(
        [sys.executable, "-m", "pybind11_stubgen", "humanoid_nbv._core", "-o", str(out_dir)],
        check=True,
        capture_output=True,
        text=True,
    )
    root = out_dir / "humanoid_nbv" / "_core"
    return {p.name: normalise(p.read_text()) for p in sorted(root.glob("*.pyi"))}


def diff_against_committed() -> str:
    with tempfile.TemporaryDirectory() as tmp:
        fresh = generate(Path(tmp))
    committed = {p.name: p.read_text() for p in sorted(COMMITTED.glob("*.pyi"))}
    out = []
    for name in sorted(set(fresh) | set(committed)):
        a, b = committed.get(name, ""), fresh.get(name, "")
        if a != b:
            out += difflib.unified_diff(
                a.splitlines(True), b.splitlines(True), f"committed/{name}", f"generated/{name}"
            )
    return "".join(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only report differences")
    args = parser.parse_args()
    if args.check:
        diff = diff_against_committed()
        sys.stdout.write(diff or "stubs are up to date\n")
        return 1 if diff else 0
    with tempfile.TemporaryDirectory() as tmp:
        fresh = generate(Path(tmp))
    COMMITTED.mkdir(parents=True, exist_ok=True)
    for old in COMMITTED.glob("*.pyi"):
        if old.name not in fresh:
            old.unlink()
    for name, text in fresh.items():
        (COMMITTED / name).write_text(text)
    print(f"wrote {len(fresh)} stub files to {COMMITTED.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
