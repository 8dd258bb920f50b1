"""Across machines: a fresh rerun of the shipped replicate set lands inside the shipped intervals."""

from __future__ import annotations

import json

import pytest

from hsrwalk.experiment.reference import REFERENCE, SETUP, reference_intervals


@pytest.fixture(scope="module")
def shipped() -> dict:
    return json.loads(REFERENCE.read_text())


def test_reference_is_current(shipped):
    """The shipped file was made from the walks the code names."""
    assert shipped["setup"] == SETUP


def test_rerun_lies_inside_the_shipped_intervals(shipped):
    """Each condition's recomputed mean f lies inside its shipped 95 % interval (on the machine
    that made the file it is the same to the bit; elsewhere within the interval)."""
    again = reference_intervals()
    for c, ref in shipped["conditions"].items():
        got = again["conditions"][c]["mean_f_N"]
        assert ref["ci_low"] <= got <= ref["ci_high"], (c, got, ref["ci_low"], ref["ci_high"])
        assert ref["ci_high"] - ref["ci_low"] < 0.2 * ref["mean_f_N"]  # a decisive interval
