"""Run directory layout: final walk names, and finding a condition's recordings by the same name."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.errors import RunDirError
from hsrwalk.experiment.layout import find_recordings, walk_dir_name, walk_dir_prefix
from hsrwalk.spec.walk import CONDITIONS


def test_walk_dir_name_in_tenths_of_a_millimetre():
    """The step is written in 0.1 mm, four digits; the replicate in two."""
    assert walk_dir_name("cpg", 0.085, 0) == "cpg-S0850-r00"
    assert walk_dir_name("cpg-feedback", 0.0055, 12) == "cpg-feedback-S0055-r12"


@given(
    st.sampled_from(CONDITIONS),
    st.sampled_from(CONDITIONS),
    st.floats(0.0, 0.2),
    st.integers(0, 99),
)
def test_prefix_names_exactly_its_condition(a, b, step, r):
    """A walk directory starts with a condition's prefix exactly when it is that condition's
    (``cpg`` is not a prefix of ``cpg-feedback``'s walks)."""
    assert walk_dir_name(b, step, r).startswith(walk_dir_prefix(a)) == (a == b)


def test_find_recordings_by_condition(tmp_path):
    """All recordings, sorted, or only one condition's final walks; none is an error by name."""
    for name in ("cpg-S0850-r00", "cpg-feedback-S0850-r00", "constant-S0550-r00"):
        (tmp_path / "walks" / "nominal" / name).mkdir(parents=True)
        (tmp_path / "walks" / "nominal" / name / "run.rrd").write_bytes(b"")
    (tmp_path / "run.rrd").write_bytes(b"")
    assert len(find_recordings(tmp_path)) == 4
    (cpg,) = find_recordings(tmp_path, "cpg")
    assert cpg.parent.name == "cpg-S0850-r00"
    with pytest.raises(RunDirError, match=r"no recordings \(\.rrd\) for condition 'nope'$"):
        find_recordings(tmp_path, "nope")
    with pytest.raises(RunDirError, match=r"not a directory$"):
        find_recordings(tmp_path / "missing")
