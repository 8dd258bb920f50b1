"""Traces: written atomically as zstd parquet and read back exactly."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from hsrwalk.record.trace import read_trace, write_trace


@settings(max_examples=20, deadline=None)
@given(hnp.arrays(np.float64, st.integers(0, 50)))
def test_round_trip_is_exact(tmp_path_factory, x):
    """Every float comes back bit for bit (infinities and signed zeros included; a NaN as a NaN,
    its sign and payload not kept by parquet), ints and bools exactly, columns and their order
    unchanged; only the trace is left in the directory."""
    d = tmp_path_factory.mktemp("trace")
    trace = pd.DataFrame(
        {"t": np.arange(len(x)) * 0.005, "zmp_x": x, "n": np.arange(len(x)), "fell": x > 0}
    )
    path = write_trace(trace, d / "trace.parquet")
    back = read_trace(path)
    assert list(back.columns) == list(trace.columns)
    assert list(back.dtypes) == list(trace.dtypes)
    got = back["zmp_x"].to_numpy()
    nan = np.isnan(x)
    assert np.array_equal(np.isnan(got), nan)
    assert got[~nan].tobytes() == x[~nan].tobytes()
    pd.testing.assert_frame_equal(back, trace, check_exact=True)
    assert os.listdir(d) == ["trace.parquet"]


def test_written_with_zstd(tmp_path):
    """The columns are zstd-compressed."""
    path = write_trace(pd.DataFrame({"t": np.linspace(0, 1, 201)}), tmp_path / "t.parquet")
    meta = pq.ParquetFile(path).metadata
    assert meta.row_group(0).column(0).compression == "ZSTD"
