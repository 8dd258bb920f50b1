"""Atomic file output: the new content or the old one, never a partial file or a stray temporary."""

from __future__ import annotations

import json
import os
import stat

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hsrwalk.io import atomic_write, atomic_write_json, atomic_write_text


@settings(max_examples=25, deadline=None)
@given(st.text())
def test_write_text_round_trips_and_leaves_no_temporary(tmp_path_factory, text):
    """Any text is written whole (UTF-8), and the directory holds only the target afterwards."""
    d = tmp_path_factory.mktemp("io")
    path = d / "out.txt"
    assert atomic_write_text(path, text) == path
    assert path.read_bytes() == text.encode("utf-8")
    assert os.listdir(d) == ["out.txt"]


@pytest.mark.parametrize("exc", [RuntimeError("disk on fire"), KeyboardInterrupt()])
def test_failed_write_keeps_the_old_content(tmp_path, exc):
    """A writer that fails midway (an error or Ctrl-C) leaves the old file intact and no temporary,
    and the failure propagates."""
    path = tmp_path / "results.csv"
    path.write_text("old\n")

    def writer(tmp):
        tmp.write_text("new, but only half")
        raise exc

    with pytest.raises(type(exc)):
        atomic_write(path, writer)
    assert path.read_text() == "old\n"
    assert os.listdir(tmp_path) == ["results.csv"]


def test_temporary_is_a_hidden_sibling(tmp_path):
    """The writer is given a hidden file in the target's directory (so that the rename is atomic),
    never the target itself."""
    seen = []

    def writer(tmp):
        seen.append(tmp)
        assert not (tmp_path / "a.json").exists()
        tmp.write_text("{}")

    atomic_write(tmp_path / "a.json", writer)
    (tmp,) = seen
    assert tmp.parent == tmp_path and tmp.name.startswith(".a.json.") and tmp != tmp_path / "a.json"


def test_creates_parents_and_honours_the_umask(tmp_path):
    """Missing parent directories are made; the file's mode is 0o666 less the umask, as open() gives."""
    old = os.umask(0o027)
    try:
        path = atomic_write_text(tmp_path / "x" / "y" / "f.txt", "hi")
    finally:
        os.umask(old)
    assert path.read_text() == "hi"
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_write_json_is_indented_with_a_final_newline(tmp_path):
    """JSON is written with two-space indent, key order kept, and a final newline."""
    obj = {"b": 1, "a": [1.5, None, "x"]}
    path = atomic_write_json(tmp_path / "m.json", obj)
    text = path.read_text()
    assert text == json.dumps(obj, indent=2) + "\n"
    assert json.loads(text) == obj
