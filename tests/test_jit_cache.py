"""numba's cache keyed by the package's source (hsrwalk.jit_cache): any edit of any module gives a
fresh cache directory, so a cached kernel never runs an old version of the kernels it calls."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from hsrwalk import jit_cache


def _tree(root: Path) -> Path:
    (root / "sub").mkdir(parents=True)
    (root / "a.py").write_text("x = 1\n")
    (root / "sub" / "b.py").write_text("y = 2\n")
    return root


def test_the_hash_follows_every_module_and_nothing_else(tmp_path):
    """Same tree, same hash; editing a module in a sub-package or renaming one changes it; numba's
    own cache files and non-Python files do not."""
    root = _tree(tmp_path / "pkg")
    first = jit_cache.source_hash(root)
    (root / "__pycache__").mkdir()
    (root / "__pycache__" / "a.f-1.py311.nbi").write_bytes(b"index")
    (root / "notes.txt").write_text("not code")
    assert jit_cache.source_hash(root) == first
    (root / "sub" / "b.py").write_text("y = 3\n")
    edited = jit_cache.source_hash(root)
    assert edited != first
    (root / "sub" / "b.py").rename(root / "sub" / "c.py")
    assert jit_cache.source_hash(root) not in (first, edited)


def test_the_directory_is_under_the_user_cache(tmp_path, monkeypatch):
    """$XDG_CACHE_HOME/hsrwalk/numba/<hash>."""
    root = _tree(tmp_path / "pkg")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    expected = tmp_path / "cache" / "hsrwalk" / "numba" / jit_cache.source_hash(root)
    assert jit_cache.cache_dir(root) == expected


def test_a_user_set_cache_dir_is_kept(monkeypatch, tmp_path):
    """NUMBA_CACHE_DIR set by the user is left as it is."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    jit_cache.use_source_keyed_cache()
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path)


def test_numba_uses_the_directory_after_import():
    """Importing hsrwalk leaves numba's configured cache directory equal to the environment's (the
    package's source-keyed one unless the user chose another)."""
    config = pytest.importorskip("numba.core.config")
    assert os.environ["NUMBA_CACHE_DIR"] == config.CACHE_DIR


def test_an_unwritable_cache_home_leaves_numba_alone(monkeypatch, tmp_path):
    """Where the cache directory cannot be made (a file where the cache home should be), the
    environment is left without NUMBA_CACHE_DIR: numba falls back to its own places."""
    blocker = tmp_path / "cache"
    blocker.write_text("a file, not a directory")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    jit_cache.use_source_keyed_cache()
    assert "NUMBA_CACHE_DIR" not in os.environ
