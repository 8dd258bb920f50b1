"""Where numba keeps the compiled kernels: one directory per version of the package's source.

Numba checks a cached function against its own file only, not against the files of the functions it
calls (numba's documentation, "Cache invalidation"). So after an edit to ``robot/kinematics/kernels.py`` the
cached ``sim/body.track_sample`` would go on running the old kernels, silently: a walk that is not
the code's. Keying the cache directory by a hash of every module of the package makes any edit start
a fresh cache. Set ``NUMBA_CACHE_DIR`` to choose the directory yourself (then this is not applied).
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

#: The package's source tree.
PACKAGE = Path(__file__).resolve().parent


def source_hash(root: Path = PACKAGE) -> str:
    """The SHA-256 (16 hex digits) of every ``.py`` file under ``root``: names and contents."""
    digest = hashlib.sha256()
    files = []
    for folder, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        files += [Path(folder, n) for n in names if n.endswith(".py")]
    for path in sorted(files):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_dir(root: Path = PACKAGE) -> Path:
    """``$XDG_CACHE_HOME/hsrwalk/numba/<source hash>`` (``~/.cache`` by default)."""
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "hsrwalk" / "numba" / source_hash(root)


def use_source_keyed_cache() -> None:
    """Point numba's cache at :func:`cache_dir`, unless ``NUMBA_CACHE_DIR`` is set or the directory
    cannot be made; worker processes inherit it through the environment."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    path = cache_dir()
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:  # a read-only home: numba's own places (beside the sources, or none)
        return
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    config = sys.modules.get("numba.core.config")
    if config is not None:  # numba imported first: its config has already read the environment
        config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]  # type: ignore[attr-defined]
